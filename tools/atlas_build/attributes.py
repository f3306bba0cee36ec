"""The 76 skeletal attributes ℓ = σ ⊕ t (paper §3.2, supplement §B).

A scale σ multiplies its joint's local space, and so its subtree and the skin it drives, by
2^σ. A bone length t moves its joint by t metres along a fixed unit direction t_e given in
the parent's frame (added to the rest offset t̄); one that ends below a twist joint spreads the t
metres over both halves of its segment (``length_entries``). The list names 16 part scales — body,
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


# MakeHuman's twist joints: a length whose end joint hangs from one acts on the whole segment
# (parent of the twist joint -> twist joint -> end joint), not on the distal half alone.
TWIST_JOINTS = ("upperarm02", "lowerarm02", "upperleg02", "lowerleg02")


def length_entries(table, names, parents, frames, t_bar):
    """The bone lengths as a CSR list of entries (docs/model-format.md): start [A+1] (attribute a owns
    entries start[a] .. start[a+1]-1; scales none), joints [E] (the joint whose rest offset t̄ the entry
    moves) and directions [E,3] (its displacement per metre of the attribute, in that joint's parent frame).

    A length whose end joint hangs from a twist joint has two entries, the twist joint and the end joint,
    each along its own offset with share s = |t̄| / (|t̄_twist| + |t̄_end|): the shares sum to 1, so the
    segment's path grows by ℓ and the twist joint keeps its fraction of it (the skin between the two
    halves stretches evenly). Every other length has one unit entry along t̄ or its world axis."""
    index = {n: i for i, n in enumerate(names)}
    start, joints, dirs = [0], [], []
    for _, kind, joint, axis in table:
        if kind == "boneLength":
            j = index[joint]
            p = parents[j]
            if axis is None and names[p].split(".")[0] in TWIST_JOINTS:
                path = np.linalg.norm(t_bar[p]) + np.linalg.norm(t_bar[j])
                for k in (p, j):
                    joints.append(k)
                    dirs.append(t_bar[k] / path)  # = s_k · unit(t̄_k)
            else:
                d = t_bar[j] if axis is None else frames[p].T @ axis
                joints.append(j)
                dirs.append(d / np.linalg.norm(d))
        start.append(len(joints))
    return np.array(start, dtype=np.int64), np.array(joints, dtype=np.int64), np.array(dirs).reshape(-1, 3)


def attribute_mirror(table):
    """[A] index of each attribute's left/right twin (itself on the midline)."""
    index = {row[0]: i for i, row in enumerate(table)}
    return np.array([index[mirror_name(row[0])] for row in table])
