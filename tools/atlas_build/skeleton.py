"""The model's skeleton: which MakeHuman bones are kept, their skeleton-aligned rest frames,
and the 76 skeletal attributes (supplement §B).

Every kept joint is a bone of ``rig.default.json`` except ``toes.L/R``, which stands for the
14 toe bones of each foot (its head is the mean of their five proximal heads).
"""
from dataclasses import dataclass

import numpy as np

from . import makehuman as mh
from .rotations import blender_bone_matrix, matrix_to_euler_xyz

_FINGERS = [  # (model name, MakeHuman chain below the wrist)
    ("thumb", ["finger1-1", "finger1-2", "finger1-3"]),
    ("index", ["metacarpal1", "finger2-1", "finger2-2", "finger2-3"]),
    ("middle", ["metacarpal2", "finger3-1", "finger3-2", "finger3-3"]),
    ("ring", ["metacarpal3", "finger4-1", "finger4-2", "finger4-3"]),
    ("pinky", ["metacarpal4", "finger5-1", "finger5-2", "finger5-3"]),
]
_ARM = ["clavicle", "shoulder01", "upperarm01", "upperarm02", "lowerarm01", "lowerarm02", "wrist"]
_LEG = ["pelvis", "upperleg01", "upperleg02", "lowerleg01", "lowerleg02", "foot", "toes"]
_TOE_CHAINS = [[f"toe{k}-{s}" for s in range(1, 4 if k > 1 else 3)] for k in range(1, 6)]
# Blender's axes are Z up with the body facing -Y; ours are Y up facing +Z: p_ours = C^T p_blender.
BLENDER_FROM_OURS = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])


def joint_table():
    """[(name, parent name or None)] of the 79 kept joints, parents before children."""
    table = [("root", None), ("spine05", "root")]
    for lower, upper in zip(["spine05", "spine04", "spine03", "spine02"], ["spine04", "spine03", "spine02", "spine01"]):
        table.append((upper, lower))
    table += [("neck01", "spine01"), ("neck02", "neck01"), ("neck03", "neck02"), ("head", "neck03"),
              ("jaw", "head"), ("eye.L", "head"), ("eye.R", "head")]
    for side in "LR":
        parent = "spine01"
        for bone in _ARM:
            table.append((f"{bone}.{side}", parent))
            parent = f"{bone}.{side}"
        for _, chain in _FINGERS:
            parent = f"wrist.{side}"
            for bone in chain:
                table.append((f"{bone}.{side}", parent))
                parent = f"{bone}.{side}"
    for side in "LR":
        parent = "root"
        for bone in _LEG:
            table.append((f"{bone}.{side}", parent))
            parent = f"{bone}.{side}"
    return table


def mirror_name(name):
    return name[:-2] + {".L": ".R", ".R": ".L"}[name[-2:]] if name[-2:] in (".L", ".R") else name


def source_bone(name, rig_bone):
    """MakeHuman bone that owns a kept joint's skin weights, or the toes joint for toe bones."""
    base, dot, side = rig_bone.partition(".")
    if base.startswith("toe") and dot:
        return f"toes.{side}"
    return name


@dataclass(frozen=True)
class RigPoints:
    """Sparse regressors from the full hm08 vertex array to each kept joint's head and tail."""

    head: list
    tail: list
    roll: np.ndarray


def rig_points(rig, vertex_groups, names):
    heads, tails, rolls = [], [], []
    for name in names:
        if name.startswith("toes."):
            side = name[-1]
            firsts = [rig[f"{c[0]}.{side}"] for c in _TOE_CHAINS]
            heads.append(np.concatenate([mh.point_regressor(b["head"], vertex_groups) for b in firsts]))
            tails.append(np.concatenate([mh.point_regressor(b["tail"], vertex_groups) for b in firsts]))
            rolls.append(rig[f"toe3-1.{side}"]["roll"])
        else:
            # The root pivots at the pelvis (MakeHuman puts its head on a buttock vertex).
            head = rig["spine05" if name == "root" else name]["head"]
            heads.append(mh.point_regressor(head, vertex_groups))
            tails.append(mh.point_regressor(rig[name]["tail"], vertex_groups))
            rolls.append(rig[name]["roll"])
    return RigPoints(heads, tails, np.asarray(rolls))


def regress(points, vertices):
    """[..., J, 3] mean positions of each regressor's vertices in ``vertices`` [..., V, 3]."""
    return np.stack([vertices[..., idx, :].mean(axis=-2) for idx in points], axis=-2)


def world_frames(heads, tails, rolls):
    """[J,3,3] rest frames (columns = local axes in our world), Blender's head/tail/roll rule;
    joint 0 is the root."""
    c = BLENDER_FROM_OURS
    # The root's frame is the world's, so its rotation reads in world axes.
    return np.stack([np.eye(3)] + [c.T @ blender_bone_matrix(c @ h, c @ t, r)
                                   for h, t, r in zip(heads[1:], tails[1:], rolls[1:])])


def symmetrize(names, heads, frames):
    """Make the left/right halves exact mirror images: average each pair's mirrored positions
    and take the left frame's mirror M R M (M = diag(-1,1,1)) for the right; midline joints
    get x = 0 and the frame nearest to a mirror-invariant one."""
    m = np.diag([-1.0, 1.0, 1.0])
    index = {n: i for i, n in enumerate(names)}
    heads, frames = heads.copy(), frames.copy()
    for i, name in enumerate(names):
        j = index[mirror_name(name)]
        if name.endswith(".L"):
            p = 0.5 * (heads[i] + m @ heads[j])
            heads[i], heads[j] = p, m @ p
            frames[j] = m @ frames[i] @ m
        elif i == j:
            heads[i, 0] = 0.0
            u, _, vt = np.linalg.svd(0.5 * (frames[i] + m @ frames[i] @ m))
            frames[i] = u @ vt
    return heads, frames


def rest_pose(parents, heads, frames):
    """Rest rotations θ̄ [J,3] (XYZ Euler) and offsets t̄ [J,3] of supplement §C: joint j's
    frame relative to its parent's, and its head in the parent's frame (root: world)."""
    theta_bar = np.zeros((len(parents), 3))
    t_bar = np.zeros((len(parents), 3))
    for j, p in enumerate(parents):
        if p < 0:
            theta_bar[j] = matrix_to_euler_xyz(frames[j])
            t_bar[j] = heads[j]
        else:
            theta_bar[j] = matrix_to_euler_xyz(frames[p].T @ frames[j])
            t_bar[j] = frames[p].T @ (heads[j] - heads[p])
    return theta_bar, t_bar
