"""The hand pose space (paper §3.4): PCA in 6D over a documented set of hand poses.

No hand mocap is at hand (the CMU clips carry at most two finger angles), so the set is built from
twelve named key poses (KEY_POSES: per finger a curl in [0, 1] of its flexion range and a spread in
[−1, 1] of its abduction range; the thumb's spread is its opposition), every pairwise blend of them at
1/4, 1/2 and 3/4, and noisy copies (curl and spread jittered per finger, fixed seed), all clamped to the
joint limits. Angles come from the anatomical motions of tools/atlas_learn/limits.py, so a curl bends
every finger towards its palm whatever its joint frames are. The space is the left hand's; the right
hand uses the mirrored pose θ_R = (θx, −θy, −θz) joint by joint.
"""
import numpy as np

from . import limits as lim
from .nn import pose_features

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
# name: (curl per finger, spread per finger); thumb spread = opposition
KEY_POSES = {
    "open": ((0, 0, 0, 0, 0), (0, 0, 0, 0, 0)),
    "relaxed": ((0.2, 0.2, 0.25, 0.3, 0.35), (0.1, 0.1, 0, -0.1, -0.2)),
    "fist": ((0.7, 0.95, 0.95, 0.95, 0.95), (0.6, 0, 0, 0, 0)),
    "point": ((0.7, 0.0, 0.95, 0.95, 0.95), (0.6, 0, 0, 0, 0)),
    "peace": ((0.7, 0.0, 0.0, 0.95, 0.95), (0.6, 0.7, -0.7, 0, 0)),
    "thumbs-up": ((0.0, 0.95, 0.95, 0.95, 0.95), (-0.5, 0, 0, 0, 0)),
    "pinch": ((0.5, 0.55, 0.2, 0.2, 0.2), (0.8, 0, 0, 0, 0)),
    "ok": ((0.55, 0.6, 0.05, 0.05, 0.05), (0.8, 0.2, 0, -0.3, -0.6)),
    "spread": ((0, 0, 0, 0, 0), (-1, 1, 0.2, -0.6, -1)),
    "claw": ((0.4, 0.6, 0.6, 0.6, 0.6), (0.3, 0.5, 0, -0.5, -0.8)),
    "grip": ((0.4, 0.6, 0.62, 0.65, 0.7), (0.9, 0, 0, 0, 0)),
    "flat": ((0.05, 0, 0, 0, 0), (0.3, -0.5, 0, 0.5, 0.8)),
}
BLENDS = (0.25, 0.5, 0.75)
NOISE_COPIES = 4
NOISE = 0.08


def hand_joints(names, side="L"):
    """The 19 hand joints of one side: thumb finger1-1..3, metacarpal1..4, finger2..5 -1..-3."""
    order = [f"finger1-{k}" for k in (1, 2, 3)] + [f"metacarpal{m}" for m in range(1, 5)]
    order += [f"finger{f}-{k}" for f in range(2, 6) for k in (1, 2, 3)]
    return [names.index(f"{n}.{side}") for n in order]


def _set_motion(theta, j, motion, degrees, axes):
    order, signs = axes[j]
    kinds = [m[0] for m in lim.TABLE[axes["names"][j]]]
    i = kinds.index(motion)
    theta[j, order[i]] += signs[i] * np.radians(degrees)


def pose_of(curl, spread, names, axes):
    """[J,3] Euler pose of the left hand (other joints 0) from per-finger curl and spread."""
    theta = np.zeros((len(names), 3))
    for f, (c, s) in enumerate(zip(curl, spread)):
        finger = f + 1
        for k in (1, 2, 3):
            j = names.index(f"finger{finger}-{k}.L")
            hi = lim.TABLE[names[j]][0][2]
            _set_motion(theta, j, "palm", c * hi * (0.9 if k == 1 and finger > 1 else 1.0), axes)
        j1 = names.index(f"finger{finger}-1.L")
        _, lo, hi = lim.TABLE[names[j1]][1]
        _set_motion(theta, j1, "thumb", s * (hi if s >= 0 else -lo), axes)
        if finger >= 4:
            j = names.index(f"metacarpal{finger - 1}.L")
            _set_motion(theta, j, "palm", 0.5 * c * lim.TABLE[names[j]][0][2], axes)
    return theta


def hand_pose_set(names, world, parents, lower, upper, seed):
    """[N,J,3] the documented hand pose set (left hand; other joints 0), clamped to the limits."""
    axes = {"names": names}
    joints = hand_joints(names)
    for j in joints:
        axes[j] = lim.axis_signs(j, lim.TABLE[names[j]], world, names, parents)
    keys = [tuple(np.array(v, float) for v in KEY_POSES[k]) for k in KEY_POSES]
    params = list(keys)
    for a in range(len(keys)):
        for b in range(a + 1, len(keys)):
            for t in BLENDS:
                params.append(((1 - t) * keys[a][0] + t * keys[b][0], (1 - t) * keys[a][1] + t * keys[b][1]))
    rng = np.random.default_rng(seed)
    noisy = [(np.clip(c + rng.normal(0, NOISE, 5), 0, 1), np.clip(s + rng.normal(0, NOISE, 5), -1, 1))
             for c, s in params for _ in range(NOISE_COPIES)]
    poses = np.stack([pose_of(c, s, names, axes) for c, s in params + noisy])
    return np.clip(poses, lower, upper)


def hand_pca(poses, joints, components):
    """Mean [6n], components [K,6n] (unit rows), std [K] of the hands' 6D features, and the explained
    variance ratio of the K components."""
    x = pose_features(poses[:, joints]).reshape(len(poses), -1)
    mean = x.mean(axis=0)
    _, s, vt = np.linalg.svd(x - mean, full_matrices=False)
    var = s**2 / (len(x) - 1)
    return mean, vt[:components], np.sqrt(var[:components]), float(var[:components].sum() / var.sum())
