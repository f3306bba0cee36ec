"""MediaPipe's own pose, hand and face results on the perception fixture images: the reference the
TypeScript pipelines (`src/fit/perception/`) are tested against (`tests/node/perception_pose.test.ts`,
`tests/node/perception_hands_face.test.ts`).

Runs in a venv with mediapipe 0.10.14 (not tools/.venv: mediapipe pins its own numpy and protobuf):

    python3.11 -m venv /tmp/venv-mp
    /tmp/venv-mp/bin/pip install -r tools/perception/requirements-mediapipe.txt
    /tmp/venv-mp/bin/python tools/perception/mediapipe_reference.py --models DIR

DIR holds the npm packages' networks: from @mediapipe/pose@0.5.1675469404,
pose_landmark_{lite,full,heavy}.tflite as the package has them and pose_detection.tflite as unpacked
from its pose_solution_packed_assets.data; from @mediapipe/holistic@0.5.1675471629,
face_detection_short_range, face_landmark, palm_detection_full and hand_landmark_full (.tflite) as
unpacked from its holistic_solution_packed_assets.data (the conversion step in tools/perception/
unpacks both). The wheel's own pose_landmark_full.tflite is byte-identical to the npm package's, but
it lacks the lite/heavy models that the Pose graph also names, and its pose detector, palm, hand and
face models are other builds than the npm packages'; so MediaPipe reads its models from a scratch
resource folder holding DIR's files, and runs the very networks we ship (converted to ONNX). The
wheel itself is left as installed; the JSON records each model's sha256.

Per image the JSON holds, in normalised image coordinates (x right, y down, [0,1] over the image):

- `detections`: every person the pose detector keeps after its weighted NMS (box, 4 alignment
  keypoints, score), in MediaPipe's order (highest score first);
- `detection`, `roi`: the detection the Pose graph picks and the rotated ROI it crops from it;
- `landmarks` `[33][5]` x, y, z (relative depth, scaled as x), visibility, presence;
  `worldLandmarks` `[33][3]` metres, hip-centred; and the segmentation mask at image resolution,
  subsampled every `maskStride` pixels (`mask` `[ceil(H/s)][ceil(W/s)]`, row-major, rounded to 1e-3);
- `faces`: MediaPipe's face mesh (without attention), each with its detection, ROI and `[468][3]`
  landmarks; `hands`: MediaPipe's hands (`model_complexity` 1), each with its palm detection, ROI,
  `[21][3]` landmarks and world landmarks (metres) and handedness (label, score);
- `holistic`: MediaPipe's holistic (`model_complexity` 1, no face refinement): `faceLandmarks`
  `[468][3]` found from the pose, and `leftHandLandmarks`/`rightHandLandmarks` `[21][3]` (from the
  pose and hand_recrop.tflite; not implemented in TypeScript yet), each null where not found;
- `selfieMask`: MediaPipe's selfie segmentation (general model) at image resolution, subsampled as
  `mask` (from @mediapipe/selfie_segmentation@0.1.1675465747's selfie_segmentation.tflite in DIR).
"""

import argparse
import hashlib
import json
import os
import shutil
import sys
import tempfile

import mediapipe as mp
import numpy as np
from mediapipe.framework import calculator_pb2
from mediapipe.python import solution_base
from mediapipe.python.solution_base import SolutionBase
from google.protobuf import text_format
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
IMAGES = os.path.join(ROOT, "tests/fixtures/perception/images")
OUT = os.path.join(ROOT, "tests/fixtures/perception/reference")
MASK_STRIDE = 8

# The Pose solution's graph (pose_landmark_cpu.binarypb) with its detection and ROI streams observed as
# well as the landmarks: the solution class itself hides them.
POSE_OUTPUTS = [
    "pose_landmarks",
    "pose_world_landmarks",
    "segmentation_mask",
    "pose_detection",
    "pose_rect_from_detection",
]

# The pose detector's subgraph alone, to see every detection (the Pose graph keeps only the first).
DETECTION_GRAPH = """
input_stream: "image"
output_stream: "detections"
node { calculator: "PoseDetectionCpu" input_stream: "IMAGE:image" output_stream: "DETECTIONS:detections" }
"""


MODELS = (
    ("pose_detection.tflite", "pose_detection"),
    ("pose_landmark_lite.tflite", "pose_landmark"),
    ("pose_landmark_full.tflite", "pose_landmark"),
    ("pose_landmark_heavy.tflite", "pose_landmark"),
    ("face_detection_short_range.tflite", "face_detection"),
    ("face_landmark.tflite", "face_landmark"),
    ("palm_detection_full.tflite", "palm_detection"),
    ("hand_landmark_full.tflite", "hand_landmark"),
    ("selfie_segmentation.tflite", "selfie_segmentation"),
)
# Read by the graphs from the resource folder; the wheel's copies are the ones they expect (holistic's
# hand_recrop.tflite is byte-identical to the npm holistic package's).
WHEEL_RESOURCES = (("handedness.txt", "hand_landmark"), ("hand_recrop.tflite", "holistic_landmark"))


def use_models(models, scratch):
    """Points MediaPipe's resource loader at a scratch tree holding the npm models (see the module's doc).
    SolutionBase resets the resource folder to the wheel on every construction, hence the patch."""
    for name, folder in MODELS:
        src = os.path.join(models, name)
        if not os.path.exists(src):
            sys.exit(f"{src} is missing: --models must hold the @mediapipe/pose@0.5.1675469404 networks")
        dst = os.path.join(scratch, "mediapipe", "modules", folder)
        os.makedirs(dst, exist_ok=True)
        shutil.copy(src, os.path.join(dst, name))
    for name, folder in WHEEL_RESOURCES:
        src = os.path.join(os.path.dirname(mp.__file__), "modules", folder, name)
        dst = os.path.join(scratch, "mediapipe", "modules", folder)
        os.makedirs(dst, exist_ok=True)
        shutil.copy(src, os.path.join(dst, name))
    set_dir = solution_base.resource_util.set_resource_dir
    set_dir(scratch)
    solution_base.resource_util.set_resource_dir = lambda _root: set_dir(scratch)


def detection_json(d):
    """A mediapipe Detection as {score, box: [xmin, ymin, width, height], keypoints: [[x, y]…]}."""
    loc = d.location_data
    b = loc.relative_bounding_box
    return {
        "score": float(d.score[0]),
        "box": [b.xmin, b.ymin, b.width, b.height],
        "keypoints": [[k.x, k.y] for k in loc.relative_keypoints],
    }


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def rect_json(r):
    return {"xCenter": r.x_center, "yCenter": r.y_center, "width": r.width, "height": r.height, "rotation": r.rotation}


def faces(rgb):
    """Face mesh (face_landmark_front_cpu: short-range face detection, face_landmark.tflite, 468 points)."""
    graph = SolutionBase(
        binary_graph_path="mediapipe/modules/face_landmark/face_landmark_front_cpu.binarypb",
        side_inputs={"num_faces": 2, "with_attention": False, "use_prev_landmarks": False},
        outputs=["multi_face_landmarks", "face_detections", "face_rects_from_detections"],
    )
    try:
        r = graph.process({"image": rgb})
    finally:
        graph.close()
    if not r.multi_face_landmarks:
        return []
    return [
        {
            "detection": detection_json(d),
            "roi": rect_json(roi),
            "landmarks": [[p.x, p.y, p.z] for p in lm.landmark],
        }
        for d, roi, lm in zip(r.face_detections, r.face_rects_from_detections, r.multi_face_landmarks)
    ]


def hands(rgb):
    """Hands (hand_landmark_tracking_cpu, model_complexity 1: palm_detection_full, hand_landmark_full)."""
    graph = SolutionBase(
        binary_graph_path="mediapipe/modules/hand_landmark/hand_landmark_tracking_cpu.binarypb",
        side_inputs={"num_hands": 2, "model_complexity": 1, "use_prev_landmarks": False},
        outputs=[
            "multi_hand_landmarks",
            "multi_hand_world_landmarks",
            "multi_handedness",
            "palm_detections",
            "hand_rects_from_palm_detections",
        ],
    )
    try:
        r = graph.process({"image": rgb})
    finally:
        graph.close()
    if not r.multi_hand_landmarks:
        return []
    out = []
    for d, roi, lm, world, side in zip(
        r.palm_detections,
        r.hand_rects_from_palm_detections,
        r.multi_hand_landmarks,
        r.multi_hand_world_landmarks,
        r.multi_handedness,
    ):
        c = side.classification[0]
        out.append(
            {
                "detection": detection_json(d),
                "roi": rect_json(roi),
                "landmarks": [[p.x, p.y, p.z] for p in lm.landmark],
                "worldLandmarks": [[p.x, p.y, p.z] for p in world.landmark],
                "handedness": {"label": c.label, "score": c.score},
            }
        )
    return out


def holistic(rgb):
    """Holistic (model_complexity 1, no face refinement): the face (and hands) found from the pose."""
    graph = SolutionBase(
        binary_graph_path="mediapipe/modules/holistic_landmark/holistic_landmark_cpu.binarypb",
        side_inputs={
            "model_complexity": 1,
            "smooth_landmarks": False,
            "enable_segmentation": False,
            "smooth_segmentation": False,
            "refine_face_landmarks": False,
            "use_prev_landmarks": False,
        },
        outputs=["face_landmarks", "left_hand_landmarks", "right_hand_landmarks"],
    )
    try:
        r = graph.process({"image": rgb})
    finally:
        graph.close()
    points = lambda lm: None if lm is None else [[p.x, p.y, p.z] for p in lm.landmark]  # noqa: E731
    return {
        "faceLandmarks": points(r.face_landmarks),
        "leftHandLandmarks": points(r.left_hand_landmarks),
        "rightHandLandmarks": points(r.right_hand_landmarks),
    }


def selfie(rgb):
    """Selfie segmentation (general model, model_selection 0) at image resolution, subsampled."""
    graph = SolutionBase(
        binary_graph_path="mediapipe/modules/selfie_segmentation/selfie_segmentation_cpu.binarypb",
        side_inputs={"model_selection": 0},
        outputs=["segmentation_mask"],
    )
    try:
        r = graph.process({"image": rgb})
    finally:
        graph.close()
    return np.round(np.asarray(r.segmentation_mask)[::MASK_STRIDE, ::MASK_STRIDE], 3).tolist()


def reference(path, detector):
    """Runs the Pose graph (model_complexity 1 = pose_landmark_full, static images) on one image."""
    rgb = np.asarray(Image.open(path).convert("RGB"))
    h, w = rgb.shape[:2]
    all_dets = detector.process({"image": rgb}).detections or []
    pose = SolutionBase(
        binary_graph_path="mediapipe/modules/pose_landmark/pose_landmark_cpu.binarypb",
        side_inputs={
            "model_complexity": 1,
            "smooth_landmarks": False,
            "enable_segmentation": True,
            "smooth_segmentation": False,
            "use_prev_landmarks": False,
        },
        outputs=POSE_OUTPUTS,
    )
    try:
        r = pose.process({"image": rgb})
    finally:
        pose.close()
    out = {
        "image": os.path.basename(path),
        "sha256": sha256(path),
        "width": w,
        "height": h,
        "detections": [detection_json(d) for d in all_dets],
        "faces": faces(rgb),
        "hands": hands(rgb),
        "holistic": holistic(rgb),
        "selfieMask": selfie(rgb),
    }
    if r.pose_landmarks is None:
        out["landmarks"] = None
        return out
    out["detection"] = detection_json(r.pose_detection)
    out["roi"] = rect_json(r.pose_rect_from_detection)
    out["landmarks"] = [[p.x, p.y, p.z, p.visibility, p.presence] for p in r.pose_landmarks.landmark]
    out["worldLandmarks"] = [[p.x, p.y, p.z] for p in r.pose_world_landmarks.landmark]
    mask = np.asarray(r.segmentation_mask)[::MASK_STRIDE, ::MASK_STRIDE]
    out["maskStride"] = MASK_STRIDE
    out["mask"] = np.round(mask, 3).tolist()
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--models", required=True, help="folder of the npm package's pose .tflite files")
    args = parser.parse_args()
    scratch = tempfile.mkdtemp(prefix="mediapipe-resources-")
    use_models(args.models, scratch)
    config = text_format.Parse(DETECTION_GRAPH, calculator_pb2.CalculatorGraphConfig())
    detector = SolutionBase(graph_config=config, outputs=["detections"])
    os.makedirs(OUT, exist_ok=True)
    meta = {"mediapipe": mp.__version__, "modelSha256": {}}
    for name in (
        "pose_detection.tflite",
        "pose_landmark_full.tflite",
        "face_detection_short_range.tflite",
        "face_landmark.tflite",
        "palm_detection_full.tflite",
        "hand_landmark_full.tflite",
        "selfie_segmentation.tflite",
    ):
        meta["modelSha256"][name] = sha256(os.path.join(args.models, name))
    for name in sorted(os.listdir(IMAGES)):
        if not name.endswith(".png"):
            continue
        res = reference(os.path.join(IMAGES, name), detector)
        res["generator"] = meta
        with open(os.path.join(OUT, name[: -len(".png")] + ".json"), "w") as f:
            json.dump(res, f, separators=(",", ":"))
            f.write("\n")
        found = "no person" if res["landmarks"] is None else f"{len(res['detections'])} person(s)"
        hol = res["holistic"]
        print(
            f"{name}: {res['width']}x{res['height']}, {found}, {len(res['faces'])} face(s), {len(res['hands'])} hand(s);"
            f" holistic face {hol['faceLandmarks'] is not None}, hands"
            f" {hol['leftHandLandmarks'] is not None}/{hol['rightHandLandmarks'] is not None}"
        )
    detector.close()
    shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
