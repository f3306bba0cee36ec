"""Small numpy building blocks for training: Adam, pose features, seeded initialisation."""
import numpy as np

from tools.atlas_build.rotations import euler_xyz_to_matrix

IDENTITY_6D = np.array([1.0, 0, 0, 0, 1.0, 0])
# The mirror of a pose feature: with θ' the mirror pose (θ'_a = (θx, −θy, −θz) of the twin m(a)),
# f_a(θ') = MIRROR_SIGNS ⊙ f_{m(a)}(θ) (R' = M R M with M = diag(−1, 1, 1) flips the signs of R10, R20, R01).
MIRROR_SIGNS = np.array([1.0, -1.0, -1.0, -1.0, 1.0, 1.0])


def pose_features(poses):
    """[...,J,3] XYZ Euler -> [...,J,6] R_6d(θ) − R_6d(0): R's first two columns (R00, R10, R20, R01,
    R11, R21) minus the identity's, as the rig's ``poseFeatures`` (docs/kinematics.md)."""
    r = euler_xyz_to_matrix(poses)
    return np.concatenate([r[..., :, 0], r[..., :, 1]], axis=-1) - IDENTITY_6D


def matrices_from_6d(f):
    """[...,6] features (R_6d − R_6d(0)) -> [...,3,3] rotations by Gram-Schmidt (Zhou et al.)."""
    f = f + IDENTITY_6D
    a, b = f[..., :3], f[..., 3:]
    x = a / np.linalg.norm(a, axis=-1, keepdims=True)
    y = b - np.sum(x * b, axis=-1, keepdims=True) * x
    y /= np.linalg.norm(y, axis=-1, keepdims=True)
    return np.stack([x, y, np.cross(x, y)], axis=-1)


class Adam:
    """Adam over a dict of float64 arrays (updated in place)."""

    def __init__(self, params, lr, betas=(0.9, 0.999), eps=1e-8):
        self.params, self.lr, self.betas, self.eps = params, lr, betas, eps
        self.m = {k: np.zeros_like(v) for k, v in params.items()}
        self.v = {k: np.zeros_like(v) for k, v in params.items()}
        self.t = 0

    def step(self, grads, lr=None):
        """One update with ``grads`` (same keys as the params; missing keys are left alone)."""
        self.t += 1
        b1, b2 = self.betas
        lr = self.lr if lr is None else lr
        for k, g in grads.items():
            self.m[k] = b1 * self.m[k] + (1 - b1) * g
            self.v[k] = b2 * self.v[k] + (1 - b2) * g * g
            mh = self.m[k] / (1 - b1**self.t)
            vh = self.v[k] / (1 - b2**self.t)
            self.params[k] -= lr * mh / (np.sqrt(vh) + self.eps)


def glorot(rng, rows, cols, gain=1.0):
    """[rows, cols] N(0, gain² · 2/(rows+cols))."""
    return rng.normal(0.0, gain * np.sqrt(2.0 / (rows + cols)), (rows, cols))
