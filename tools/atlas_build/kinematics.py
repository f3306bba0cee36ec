"""Batched forward kinematics and skinning for the build (the same equations as
``tools/atlas_ref/forward.py``, vectorised over bodies; tests check they agree)."""
from dataclasses import dataclass

import numpy as np

from .rotations import euler_xyz_to_matrix


@dataclass(frozen=True)
class Rig:
    """Template skeleton and attribute definitions.

    parents [J]; theta_bar, t_bar [J,3] (supplement §C); attr_joint [A]; attr_is_scale [A]
    bool; the bone lengths' entries (``attributes.length*`` of docs/model-format.md): length_start
    [A+1] (attribute a owns entries length_start[a] .. length_start[a+1]-1, none for scales),
    length_joints [E] and length_dirs [E,3] (t̄_j += ℓ_a d_e, d_e in joint j's parent frame)."""

    parents: np.ndarray
    theta_bar: np.ndarray
    t_bar: np.ndarray
    attr_joint: np.ndarray
    attr_is_scale: np.ndarray
    length_start: np.ndarray
    length_joints: np.ndarray
    length_dirs: np.ndarray

    @property
    def joint_count(self):
        return len(self.parents)

    @property
    def length_attribute(self):
        """[E] the attribute of each length entry."""
        return np.repeat(np.arange(self.attr_is_scale.size), np.diff(self.length_start))

    def length_offsets(self):
        """[A,J,3] ∂t̄_j/∂ℓ_a: every entry's direction at its joint, summed."""
        out = np.zeros((self.attr_is_scale.size, self.joint_count, 3))
        np.add.at(out, (self.length_attribute, self.length_joints), self.length_dirs)
        return out


def rig_from_model(model):
    """The build's Rig of a loaded model (``tools.atlas_ref.io.Model``: ``meta`` and tensors ``t``)."""
    t = model.t
    return Rig(
        parents=t["skeleton.parents"].astype(np.int64),
        theta_bar=t["skeleton.restRotations"],
        t_bar=t["skeleton.restOffsets"],
        attr_joint=t["attributes.joint"].astype(np.int64),
        attr_is_scale=np.array([a["kind"] == "scale" for a in model.meta["skeletalAttributes"]]),
        length_start=t["attributes.lengthStart"].astype(np.int64),
        length_joints=t["attributes.lengthJoints"].astype(np.int64),
        length_dirs=t["attributes.lengthDirections"],
    )


def local_matrices(rig, ell, theta, tau):
    """[N,J,4,4] local matrices for attributes ℓ [N,A], Euler pose θ [N,J,3], root shift τ [N,3]."""
    return local_matrices_from_rotations(rig, ell, euler_xyz_to_matrix(theta), tau)


def local_matrices_from_rotations(rig, ell, pose, tau):
    """As ``local_matrices`` with the pose given as rotation matrices R(θ) [N,J,3,3]."""
    n, joints = len(ell), rig.joint_count
    scale_of_joint = np.zeros((rig.attr_is_scale.size, joints))
    scale_of_joint[np.flatnonzero(rig.attr_is_scale), rig.attr_joint[rig.attr_is_scale]] = 1.0
    log_scale = ell @ scale_of_joint
    offset = rig.t_bar[None] + np.einsum("na,ajk->njk", ell, rig.length_offsets())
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
