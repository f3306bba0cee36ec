"""The 76 skeletal attributes ℓ = σ ⊕ t (paper §3.2, supplement §B).

A scale σ multiplies its joint's local space, and so its subtree and the skin it drives, by
2^σ. A bone length t moves its joint by t metres along a fixed unit direction t_e given in
the parent's frame (added to the rest offset t̄). The list names 16 part scales — body,
head, each hand, each foot, each finger of each hand — so 60 bone lengths complete the 76.
"""
import numpy as np

from .skeleton import mirror_name

_FINGER_LENGTHS = {  # finger -> [(attribute suffix, joint moved)]
    "thumb": [("carpal", "finger1-1"), ("metacarpal", "finger1-2"), ("proximal", "finger1-3")],
    "index": [("metacarpal", "finger2-1"), ("proximal", "finger2-2"), ("middle", "finger2-3")],
    "middle": [("metacarpal", "finger3-1"), ("proximal", "finger3-2"), ("middle", "finger3-3")],
    "ring": [("metacarpal", "finger4-1"), ("proximal", "finger4-2"), ("middle", "finger4-3")],
    "pinky": [("metacarpal", "finger5-1"), ("proximal", "finger5-2"), ("middle", "finger5-3")],
}
_FINGER_SCALE_JOINT = {"thumb": "finger1-1", "index": "finger2-1", "middle": "finger3-1",
                       "ring": "finger4-1", "pinky": "finger5-1"}
# Directions given as a world axis (mapped into the parent frame, x mirrored on the right)
# instead of along the bone: the hip joint's position in the pelvis.
_LATERAL = np.array([1.0, 0, 0])
_HIP_AXES = {"width": _LATERAL, "height": np.array([0, 1.0, 0]), "depth": np.array([0, 0, 1.0])}
_MIRROR_X = np.array([-1.0, 1, 1])


def attribute_table():
    """[(name, kind, joint, world axis or None)]: kind is "scale" or "boneLength"; a bone
    length without an axis points along its joint's rest offset t̄."""
    rows = [("scale.body", "scale", "root", None), ("scale.head", "scale", "head", None)]
    for side in "LR":
        rows.append((f"scale.hand.{side}", "scale", f"wrist.{side}", None))
    for side in "LR":
        rows.append((f"scale.foot.{side}", "scale", f"foot.{side}", None))
    for side in "LR":
        for finger, joint in _FINGER_SCALE_JOINT.items():
            rows.append((f"scale.{finger}.{side}", "scale", f"{joint}.{side}", None))
    center = [("spine.lower", "spine04"), ("spine.middle", "spine03"), ("spine.upper", "spine02"),
              ("spine.chest", "spine01"), ("neck.offset", "neck01"), ("neck.lower", "neck02"),
              ("neck.middle", "neck03"), ("neck.upper", "head")]
    rows += [(f"length.{n}", "boneLength", j, None) for n, j in center]
    for side in "LR":
        mirror = _MIRROR_X if side == "R" else 1.0
        # The sternoclavicular joint moves sideways with chest width, not along its offset.
        rows.append((f"length.clavicle.offset.{side}", "boneLength", f"clavicle.{side}", _LATERAL * mirror))
        for n, j in [("clavicle", "shoulder01"), ("shoulder.width", "upperarm01"),
                     ("upperarm", "lowerarm01"), ("lowerarm", "wrist")]:
            rows.append((f"length.{n}.{side}", "boneLength", f"{j}.{side}", None))
        for n, axis in _HIP_AXES.items():
            axis = axis * mirror
            rows.append((f"length.hip.{n}.{side}", "boneLength", f"upperleg01.{side}", axis))
        for n, j in [("upperleg", "lowerleg01"), ("lowerleg", "foot"), ("foot", "toes")]:
            rows.append((f"length.{n}.{side}", "boneLength", f"{j}.{side}", None))
    for side in "LR":
        for finger, bones in _FINGER_LENGTHS.items():
            for suffix, joint in bones:
                rows.append((f"length.{finger}.{suffix}.{side}", "boneLength", f"{joint}.{side}", None))
    return rows


def bone_directions(table, names, parents, frames, t_bar):
    """[A,3] unit direction t_e of each attribute in its joint's parent frame (0 for scales)."""
    index = {n: i for i, n in enumerate(names)}
    dirs = np.zeros((len(table), 3))
    for a, (_, kind, joint, axis) in enumerate(table):
        if kind != "boneLength":
            continue
        j = index[joint]
        d = t_bar[j] if axis is None else frames[parents[j]].T @ axis
        dirs[a] = d / np.linalg.norm(d)
    return dirs


def attribute_mirror(table):
    """[A] index of each attribute's left/right twin (itself on the midline)."""
    index = {row[0]: i for i, row in enumerate(table)}
    return np.array([index[mirror_name(row[0])] for row in table])
