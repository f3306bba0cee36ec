"""Batched forward kinematics and skinning for the build (the same equations as
``tools/atlas_ref/forward.py``, vectorised over bodies; tests check they agree)."""
from dataclasses import dataclass

import numpy as np

from .rotations import euler_xyz_to_matrix


@dataclass(frozen=True)
class Rig:
    """Template skeleton and attribute definitions.

    parents [J]; theta_bar, t_bar [J,3] (supplement §C); attr_joint [A]; attr_is_scale [A]
    bool; attr_dir [A,3] unit t_e in the parent frame (zero for scales)."""

    parents: np.ndarray
    theta_bar: np.ndarray
    t_bar: np.ndarray
    attr_joint: np.ndarray
    attr_is_scale: np.ndarray
    attr_dir: np.ndarray

    @property
    def joint_count(self):
        return len(self.parents)


def local_matrices(rig, ell, theta, tau):
    """[N,J,4,4] local matrices for attributes ℓ [N,A], Euler pose θ [N,J,3], root shift τ [N,3]."""
    return local_matrices_from_rotations(rig, ell, euler_xyz_to_matrix(theta), tau)


def local_matrices_from_rotations(rig, ell, pose, tau):
    """As ``local_matrices`` with the pose given as rotation matrices R(θ) [N,J,3,3]."""
    n, joints = len(ell), rig.joint_count
    scale_of_joint = np.zeros((rig.attr_is_scale.size, joints))
    scale_of_joint[np.flatnonzero(rig.attr_is_scale), rig.attr_joint[rig.attr_is_scale]] = 1.0
    log_scale = ell @ scale_of_joint
    lengths = np.where(rig.attr_is_scale, 0.0, ell)
    move = np.zeros((n, joints, 3))
    for a in np.flatnonzero(~rig.attr_is_scale):
        move[:, rig.attr_joint[a]] += lengths[:, a, None] * rig.attr_dir[a]
    offset = rig.t_bar[None] + move
    offset[:, 0] += tau
    rot = pose @ euler_xyz_to_matrix(rig.theta_bar)[None]
    local = np.zeros((n, joints, 4, 4))
    local[..., :3, :3] = (2.0 ** log_scale)[..., None, None] * rot
    local[..., :3, 3] = offset
    local[..., 3, 3] = 1.0
    return local


def world_matrices(parents, local):
    world = np.empty_like(local)
    for j, p in enumerate(parents):
        world[:, j] = local[:, j] if p < 0 else world[:, p] @ local[:, j]
    return world


def rest_world(rig):
    """[J,4,4] T_j(θ̄, t̄, 0, 0, 0)."""
    n = 1
    zero = (np.zeros((n, rig.attr_is_scale.size)), np.zeros((n, rig.joint_count, 3)), np.zeros((n, 3)))
    return world_matrices(rig.parents, local_matrices(rig, *zero))[0]


def skinning_transforms(rig, ell, theta, tau):
    """[N,J,4,4] G_j = T_j(ℓ, θ) T_j(0)^-1."""
    world = world_matrices(rig.parents, local_matrices(rig, ell, theta, tau))
    return world @ np.linalg.inv(rest_world(rig))[None]


def blended(indices, weights, g):
    """[N,V,4,4] per-vertex Σ_k w_k G_{j_k} for a batch of skinning transforms g [N,J,4,4]."""
    return np.einsum("vk,nvkab->nvab", weights, g[:, indices.astype(np.int64)])


def skin(indices, weights, g, vertices):
    """LBS of rest vertices [N,V,3] (or [V,3]) by g [N,J,4,4] -> [N,V,3]."""
    a = blended(indices, weights, g)
    v = np.broadcast_to(vertices, a.shape[:2] + (3,))
    return np.einsum("nvab,nvb->nva", a[..., :3, :3], v) + a[..., :3, 3]


def unskin(indices, weights, g, posed):
    """Inverse LBS: rest vertices x̃ with skin(x̃) = posed, solving each vertex's 3x3 system."""
    a = blended(indices, weights, g)
    return np.linalg.solve(a[..., :3, :3], (posed - a[..., :3, 3])[..., None])[..., 0]
