"""Per-DoF anatomical joint limits in the model's Euler convention ([J,3] lower/upper radians).

The table below states each joint's range of motion anatomically (degrees from the model's rest
A-pose, after the usual clinical ranges of motion, split evenly where the model has several joints for
one anatomical joint: a twist joint beside each limb joint takes half of its twist; any one of the 5
spine joints may take a third of the trunk's range and any one of the 3 neck joints and the head half
of the neck's, because motion concentrates in a few segments: the box limits bound each joint, not
their sum). Each motion is named by the way it moves the bone's tip: ``twist`` about the bone, or a swing
towards a direction (``fwd`` +Z, ``up`` +Y, ``out`` +X on the left side, ``palm`` the left palm's
normal, ``thumb`` towards the thumb side, ``parent`` back towards the parent bone). ``axis_signs``
finds, for every joint, which of its three Euler axes (the parent frame's x, y, z, about which
R(θ) = Rx Ry Rz turns) produces each motion and with which sign; right-side limits are the mirror
images of the left ones (θ_R = (θx, −θy, −θz)).
"""
import numpy as np

ROOT_LIMIT = np.pi  # the root's rotation is the body's global orientation: not limited
SPINE = [("fwd", -12, 30), ("out", -12, 12), ("twist", -15, 15)]
NECK = [("fwd", -30, 25), ("out", -22, 22), ("twist", -40, 40)]
TWIST_BONE = [("twist", -45, 45), ("fwd", -2, 2), ("out", -2, 2)]
FINGER = {1: [("palm", -20, 90), ("thumb", -20, 20), ("twist", -5, 5)],
          2: [("palm", -5, 100), ("thumb", -2, 2), ("twist", -3, 3)],
          3: [("palm", -5, 80), ("thumb", -2, 2), ("twist", -3, 3)]}
THUMB = {1: [("palm", -20, 45), ("thumb", -40, 30), ("twist", -20, 20)],
         2: [("palm", -10, 55), ("thumb", -10, 10), ("twist", -10, 10)],
         3: [("palm", -15, 80), ("thumb", -3, 3), ("twist", -3, 3)]}
METACARPAL = [("palm", -5, 15), ("thumb", -5, 5), ("twist", -5, 5)]
TABLE = {
    **{f"spine0{i}": SPINE for i in range(1, 6)},
    **{n: NECK for n in ("neck01", "neck02", "neck03", "head")},
    "jaw": [("parent", -2, 30), ("out", -5, 5), ("twist", -3, 3)],
    "eye.L": [("out", -35, 35), ("up", -30, 30), ("twist", -2, 2)],
    "clavicle.L": [("up", -10, 30), ("fwd", -15, 15), ("twist", -15, 15)],
    "shoulder01.L": [("up", -10, 15), ("fwd", -15, 15), ("twist", -15, 15)],
    # fwd capped at 120 (clinically 170): this Euler axis is nearly vertical in the A-pose, so beyond ~125°
    # the arm sweeps across the chest into it (tools/atlas_check/limits.py; docs/kinematics.md, "Limits").
    "upperarm01.L": [("fwd", -60, 120), ("out", -60, 140), ("twist", -45, 45)],
    "upperarm02.L": TWIST_BONE,
    "lowerarm01.L": [("parent", -45, 110), ("out", -5, 5), ("twist", -5, 5)],
    "lowerarm02.L": [("twist", -80, 80), ("fwd", -2, 2), ("out", -2, 2)],
    "wrist.L": [("palm", -70, 80), ("thumb", -35, 20), ("twist", -5, 5)],
    "pelvis.L": [("fwd", -5, 5), ("up", -5, 5), ("twist", -5, 5)],
    "upperleg01.L": [("fwd", -20, 120), ("out", -25, 45), ("twist", -25, 25)],
    "upperleg02.L": [("twist", -25, 25), ("fwd", -2, 2), ("out", -2, 2)],
    "lowerleg01.L": [("back", -16, 140), ("out", -6, 6), ("twist", -10, 10)],
    "lowerleg02.L": [("twist", -10, 10), ("fwd", -2, 2), ("out", -2, 2)],
    "foot.L": [("up", -50, 25), ("out", -20, 20), ("twist", -20, 35)],
    "toes.L": [("down", -70, 40), ("out", -5, 5), ("twist", -5, 5)],
}
for _k in range(1, 4):
    TABLE[f"finger1-{_k}.L"] = THUMB[_k]
    for _f in range(2, 6):
        TABLE[f"finger{_f}-{_k}.L"] = FINGER[_k]
for _m in range(1, 5):
    TABLE[f"metacarpal{_m}.L"] = METACARPAL
_WORLD = {"fwd": [0, 0, 1], "back": [0, 0, -1], "up": [0, 1, 0], "down": [0, -1, 0], "out": [1, 0, 0]}


def palm_normal(world, names):
    """Unit normal of the left palm (pointing out of the palm) at the rest pose."""
    p = world[:, :3, 3]
    wrist = p[names.index("wrist.L")]
    n = np.cross(p[names.index("finger2-1.L")] - wrist, p[names.index("finger5-1.L")] - wrist)
    return -n / np.linalg.norm(n)


def _direction(kind, j, world, names, parents):
    if kind in _WORLD:
        return np.array(_WORLD[kind], float)
    if kind == "palm":
        return palm_normal(world, names)
    if kind == "thumb":
        p = world[:, :3, 3]
        return p[names.index("finger1-2.L")] - p[names.index("finger5-1.L")]
    if kind == "parent":
        return -world[parents[j], :3, 1]
    raise ValueError(kind)


def axis_signs(j, motions, world, names, parents):
    """For joint j: [3] Euler axis of each motion and [3] the sign that makes the motion positive."""
    axes = world[parents[j], :3, :3].T if parents[j] >= 0 else np.eye(3)
    bone = world[j, :3, 1]
    twist = [m[0] for m in motions].index("twist")
    order, signs = [None] * 3, [1.0] * 3
    order[twist] = int(np.argmax(np.abs(axes @ bone)))
    signs[twist] = float(np.sign(axes[order[twist]] @ bone))
    free = [k for k in range(3) if k != order[twist]]
    swings = [i for i in range(3) if i != twist]
    moves = np.array([np.cross(axes[k], bone) for k in free])
    score = np.zeros((2, 2))
    dirs = []
    for a, i in enumerate(swings):
        d = _direction(motions[i][0], j, world, names, parents)
        d = d - (d @ bone) * bone
        dirs.append(d / max(np.linalg.norm(d), 1e-9))
        score[a] = np.abs(moves @ dirs[a]) / np.linalg.norm(moves, axis=1)
    pick = (0, 1) if score[0, 0] + score[1, 1] >= score[0, 1] + score[1, 0] else (1, 0)
    for a, i in enumerate(swings):
        order[i] = free[pick[a]]
        signs[i] = float(np.sign(moves[pick[a]] @ dirs[a]) or 1.0)
    return order, signs


def joint_limits(world, names, parents, mirror):
    """[J,3] lower and [J,3] upper limits (radians, XYZ Euler) from TABLE; ``world`` is the rest
    skeleton [J,4,4]. The root is unlimited (±π); right joints mirror their left twins."""
    lower = np.full((len(names), 3), -ROOT_LIMIT)
    upper = np.full((len(names), 3), ROOT_LIMIT)
    for j, name in enumerate(names):
        if name == "root" or name.endswith(".R"):
            continue
        motions = TABLE[name]
        order, signs = axis_signs(j, motions, world, names, parents)
        for (_, lo, hi), k, s in zip(motions, order, signs):
            lo, hi = np.radians(lo), np.radians(hi)
            lower[j, k], upper[j, k] = (lo, hi) if s > 0 else (-hi, -lo)
    for j, name in enumerate(names):
        if name.endswith(".R"):
            t = mirror[j]
            lower[j] = [lower[t, 0], -upper[t, 1], -upper[t, 2]]
            upper[j] = [upper[t, 0], -lower[t, 1], -lower[t, 2]]
    return lower, upper


def inside(theta, lower, upper, tol=1e-6):
    """[...,J] bool: every Euler angle of the joint within its limits."""
    return np.all((theta >= lower - tol) & (theta <= upper + tol), axis=-1)
