"""The npm packages the models come from and the models the fitter ships."""

from dataclasses import dataclass

# The sha512 of each tarball as the npm registry records it (`npm view SPEC dist.integrity`), checked
# before anything is read from it.
PACKAGES = {
    "@mediapipe/pose@0.5.1675469404": (
        "sha512-DFZsNWTsSphRIZppnUCuunzBiHP2FdJXR9ehc7mMi4KG+oPaOH0Em3d6kr7Py+TSyTXC1doH88KcF28k2sBxsQ=="
    ),
    "@mediapipe/holistic@0.5.1675471629": (
        "sha512-qY+cxtDeSOvVtevrLgnodiwXYaAtPi7dHZtNv/bUCGEjFicAOYtMmrZSqMmbPkTB2+4jLnPF1vgshkAqQRSYAw=="
    ),
    "@mediapipe/selfie_segmentation@0.1.1675465747": (
        "sha512-IxYxNhwE5VwOm52L1yoFWYLP7q9Pd+NJjzOC5tlepfvEGaY3o9hslhUrx9BgseqdfZtKSDtd/4NfCSMjNzQalA=="
    ),
}

POSE = "@mediapipe/pose@0.5.1675469404"
HOLISTIC = "@mediapipe/holistic@0.5.1675471629"
SELFIE = "@mediapipe/selfie_segmentation@0.1.1675465747"


@dataclass(frozen=True)
class ModelSpec:
    """One shipped model.

    name: the file's stem in public/models/perception/.
    package: the npm spec it comes from.
    path: where it lies in the package: a tarball member (`package/x.tflite`), or
        `package/BUNDLE.data:/third_party/...` for a file inside an Emscripten packed-assets bundle.
    input_range: (lo, hi) the float range MediaPipe's ImageToTensorCalculator maps the pixels to for
        this model (its graph's output_tensor_float_range); the comparison images use it.
    fix: the TFLite rewrite tf2onnx needs first: "densify" (sparse weights), "transpose_conv"
        (MediaPipe's custom op), or None.
    images: which crop of the comparison renders it sees (images.py BOXES).
    """

    name: str
    package: str
    path: str
    input_range: tuple
    fix: str | None
    images: str


MODELS = (
    ModelSpec(
        "pose_detection",
        POSE,
        "package/pose_solution_packed_assets.data:/third_party/mediapipe/modules/pose_detection/pose_detection.tflite",
        (-1.0, 1.0),
        "densify",
        "body",
    ),
    ModelSpec("pose_landmark_full", POSE, "package/pose_landmark_full.tflite", (0.0, 1.0), None, "body"),
    ModelSpec(
        "palm_detection_full",
        HOLISTIC,
        "package/holistic_solution_packed_assets.data:/third_party/mediapipe/modules/palm_detection/palm_detection_full.tflite",
        (0.0, 1.0),
        None,
        "palm",
    ),
    ModelSpec(
        "hand_landmark_full",
        HOLISTIC,
        "package/holistic_solution_packed_assets.data:/third_party/mediapipe/modules/hand_landmark/hand_landmark_full.tflite",
        (0.0, 1.0),
        None,
        "hand",
    ),
    ModelSpec(
        "face_detection_short_range",
        HOLISTIC,
        "package/holistic_solution_packed_assets.data:/third_party/mediapipe/modules/face_detection/face_detection_short_range.tflite",
        (-1.0, 1.0),
        None,
        "upper",
    ),
    ModelSpec(
        "face_landmark",
        HOLISTIC,
        "package/holistic_solution_packed_assets.data:/third_party/mediapipe/modules/face_landmark/face_landmark.tflite",
        (0.0, 1.0),
        None,
        "face",
    ),
    ModelSpec(
        "selfie_segmentation",
        SELFIE,
        "package/selfie_segmentation.tflite",
        (0.0, 1.0),
        "transpose_conv",
        "body",
    ),
)

# The checked, not shipped, model: tf2onnx exits 0 on it but leaves TFLite custom ops in the graph.
UNCONVERTIBLE = (
    ModelSpec(
        "face_landmark_with_attention",
        HOLISTIC,
        "package/holistic_solution_packed_assets.data:/third_party/mediapipe/modules/face_landmark/face_landmark_with_attention.tflite",
        (0.0, 1.0),
        None,
        "face",
    ),
)

OPSET = 17
