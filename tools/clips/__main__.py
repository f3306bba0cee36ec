"""``tools/.venv/bin/python -m tools.clips``: retargets a few CMU mocap clips onto the default model's
joints (``tools/atlas_learn/retarget.py``, the training's method), clamps them to the joint limits,
resamples them to 30 fps and writes ``public/clips/<id>.bin`` (``codec.py``), ``public/clips/manifest.json``
and the decoding fixture ``tests/fixtures/clips/decoded.json``. Deterministic. Prints each clip's size and
quantisation error. The presets (``presets.py``) are written by ``python -m tools.clips.presets``.
"""
import hashlib
import json
import re
from pathlib import Path

import numpy as np

from tools.atlas_build.rotations import euler_xyz_to_matrix, matrix_to_euler_xyz
from tools.atlas_learn import cmu, dqs, limits, retarget
from tools.atlas_ref.io import load_model

from . import codec

REPO = Path(__file__).resolve().parents[2]
MODEL_DIR = REPO / "public" / "models" / "default"
CMU_DIR = REPO.parent / "shared" / "data" / "cmu-mocap"
OUT_DIR = REPO / "public" / "clips"
FIXTURE = REPO / "tests" / "fixtures" / "clips" / "decoded.json"
SOURCE_FPS = 120
STRIDE = 4  # 120 fps → 30 fps
MAX_SECONDS = 12.0
# (CMU clip, title, what happens: from the database's own descriptions)
CLIPS = [
    ("02_01", "Walk", "walk"),
    ("02_03", "Run", "run/jog"),
    ("02_04", "Jump and balance", "jump, balance"),
    ("02_05", "Punch", "punch/strike"),
    ("02_06", "Bend over and scoop up", "bend over, scoop up, rise, lift arm"),
    ("03_01", "Walk on uneven terrain", "walk on uneven terrain"),
]
# ASF ``:units length 0.45``: one length unit is 1/0.45 inch.
ASF_METRES = 0.0254 / 0.45


SKELETON_TENSORS = ("skeleton.parents", "skeleton.restOffsets", "skeleton.restRotations", "jointLimits.lower",
                    "jointLimits.upper")


def skeleton_digest(model):
    """sha256 of the tensors the clips depend on (rest skeleton, joint limits): a model rebuilt with
    another skeleton or other limits needs the clips made again."""
    digest = hashlib.sha256()
    for name in SKELETON_TENSORS:
        digest.update(name.encode())
        digest.update(np.ascontiguousarray(model.t[name], dtype=np.float64).tobytes())
    return digest.hexdigest()


def root_translation(motion, model_hip_height):
    """[F,3] metres: the CMU root's path from its first frame, scaled by the model's hip height over the
    subject's (the root's height above CMU's floor, y = 0, in the first frame), so that steps match the
    model's legs."""
    t = motion["root.translation"] * ASF_METRES
    scale = model_hip_height / t[0, 1]
    return (t - t[0]) * scale


def face_forward(theta, translation):
    """Turns a clip about the vertical so that its first frame faces +Z (the viewer's camera): the root's
    rotations and the root's path, in place. Returns the turn, degrees."""
    root = euler_xyz_to_matrix(theta[:, 0])
    forward = root[0, :, 2]
    yaw = np.arctan2(forward[0], forward[2])
    c, s = np.cos(-yaw), np.sin(-yaw)
    turn = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    theta[:, 0] = matrix_to_euler_xyz(turn @ root)
    translation[:] = translation @ turn.T
    return float(np.degrees(yaw))


def main():
    model = load_model(MODEL_DIR)
    names, parents = model.joint_names, model.parents
    world = dqs.rest_world(model)
    hinges = retarget.hinge_axes(world, names, parents, limits)
    rest_rot = euler_xyz_to_matrix(model.t["skeleton.restRotations"])
    lower, upper = model.t["jointLimits.lower"].astype(np.float64), model.t["jointLimits.upper"].astype(np.float64)
    # The root's height above the soles at rest (the template's lowest vertex).
    hip_height = float(world[0, 1, 3] - model.t["template.vertices"][:, 1].min())
    OUT_DIR.mkdir(parents=True, exist_ok=True)
    manifest = {"format": "atlas-web-clips", "version": 1, "fps": SOURCE_FPS // STRIDE,
                "angleStep": codec.ANGLE_STEP, "translationStep": codec.TRANSLATION_STEP,
                "layout": "little-endian int16: [F,C] angle codes (channels [joint, axis]), then [F,3] "
                          "translation codes; angle = code·angleStep rad, translation = code·translationStep m",
                "model": model.meta["name"], "skeletonSha256": skeleton_digest(model), "joints": list(names),
                "clips": []}
    fixture = {"clips": []}
    for clip, title, action in CLIPS:
        subject = clip.split("_")[0]
        skeleton = cmu.read_asf(CMU_DIR / "subjects" / subject / f"{subject}.asf")
        motion = cmu.read_amc(CMU_DIR / "subjects" / subject / f"{clip}.amc", skeleton, STRIDE)
        theta = retarget.retarget(skeleton, motion, names, parents, world[:, :3, :3], rest_rot, hinges)
        translation = root_translation(motion, hip_height)
        keep = min(len(theta), int(MAX_SECONDS * SOURCE_FPS / STRIDE))
        theta, translation = theta[:keep].copy(), translation[:keep].copy()
        turned = face_forward(theta, translation)
        clamped = float(np.mean((theta[:, 1:] < lower[1:]) | (theta[:, 1:] > upper[1:])))
        theta = np.clip(theta, lower, upper)
        data, channels = codec.encode(theta, translation)
        decoded, moved = codec.decode(data, len(theta), channels, len(names))
        angle_error = float(np.degrees(np.abs(decoded - theta).max()))
        translation_error = float(np.abs(moved - translation).max())
        (OUT_DIR / f"{clip}.bin").write_bytes(data)
        entry = {"id": clip, "title": title, "action": action, "file": f"{clip}.bin", "frames": len(theta),
                 "seconds": round(len(theta) / (SOURCE_FPS / STRIDE), 3),
                 "channels": channels.tolist(), "bytes": len(data), "sha256": hashlib.sha256(data).hexdigest(),
                 "clampedShare": round(clamped, 5), "maxAngleErrorDegrees": angle_error,
                 "maxTranslationErrorMetres": translation_error,
                 "turnedDegrees": round(turned, 2),
                 "source": f"CMU mocap subject {subject}, {clip}.amc (120 fps), every {STRIDE}th frame"}
        manifest["clips"].append(entry)
        frames = [len(theta) // 2, len(theta) - 1]
        j, k = channels[:, 0], channels[:, 1]
        fixture["clips"].append({"id": clip, "frames": frames,
                                 "decoded": [decoded[f, j, k].tolist() for f in frames],
                                 "translation": [moved[f].tolist() for f in frames],
                                 "original": [theta[f, j, k].tolist() for f in frames]})
        print(f"{clip} {title:24s} {len(theta):4d} frames {len(channels):3d} channels {len(data):7d} bytes "
              f"max error {angle_error:.5f}° {translation_error * 1000:.3f} mm, clamped {clamped:.2%}, "
              f"turned {turned:.1f}°, travels {np.linalg.norm(translation[-1, [0, 2]]):.2f} m")
    text = json.dumps(manifest, indent=1)
    # One line per clip's channel list: the manifest stays readable.
    text = re.sub(r"\[\s*(-?\d+),\s*(-?\d+)\s*\]", r"[\1, \2]", text)
    text = re.sub(r"\[\s*((?:\[\d+, \d\],?\s*)+)\]", lambda m: "[" + re.sub(r"\s+", " ", m.group(1)).strip() + "]", text)
    (OUT_DIR / "manifest.json").write_text(text + "\n")
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    FIXTURE.write_text(json.dumps(fixture) + "\n")
    print(f"{sum(c['bytes'] for c in manifest['clips'])} bytes in {len(CLIPS)} clips")


if __name__ == "__main__":
    main()
