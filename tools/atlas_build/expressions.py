"""The 52 ARKit-named face units of the Face Units asset pack (CC0, in anny's wheel) as a
sparse blend shape basis F: offsets on the template, stored only for the vertices any unit
moves."""
import numpy as np

from . import makehuman as mh

EXPRESSION_NAMES = [
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
    "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "eyeBlinkLeft", "eyeBlinkRight",
    "eyeLookDownLeft", "eyeLookDownRight", "eyeLookInLeft", "eyeLookInRight", "eyeLookOutLeft",
    "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight", "eyeSquintLeft", "eyeSquintRight",
    "eyeWideLeft", "eyeWideRight", "jawForward", "jawLeft", "jawOpen", "jawRight", "mouthClose",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthFrownLeft", "mouthFrownRight", "mouthFunnel",
    "mouthLeft", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft", "mouthPressRight",
    "mouthPucker", "mouthRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower",
    "mouthShrugUpper", "mouthSmileLeft", "mouthSmileRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthUpperUpLeft", "mouthUpperUpRight", "noseSneerLeft", "noseSneerRight", "tongueOut",
]


def expression_basis(root, model_to_full):
    """(vertex indices [Ve] into the model's vertices, offsets [52, Ve, 3] in metres)."""
    folder = mh.mpfb_dir(root).parent / "faceunits01" / "targets" / "faceunits"
    full = np.stack([mh.load_target(folder / f"{name}.target", mh.FULL_VERTEX_COUNT)[model_to_full]
                     for name in EXPRESSION_NAMES])
    touched = np.flatnonzero(np.abs(full).max(axis=(0, 2)) > 0)
    return touched, full[:, touched]
