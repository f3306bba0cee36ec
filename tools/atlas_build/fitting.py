"""Fit skeletal attributes and a rest-pose correction to each sampled body's rig joints
(paper §4.1: "optimizing registrations with only skeletal parameters and poses").

Unknowns per body: ℓ [A], a rotation of every joint that has children, and the root shift
τ [3]. Gauss-Newton on Σ_j w_j |p_j - p*_j|² + SCALE_RIDGE Σ σ² + RIDGE (Σ (t / L)² + Σ |ω|²) with
the analytic Jacobian of the joint positions: a rotation ω about joint a moves its subtree
by ω × (p_j - p_a); a scale σ_a by ln2 (p_j - p_a); a bone length by Σ_e W_parent(j_e) d_e
over its entries (each moving joint j_e's subtree);
τ by the identity. The weak ridge measures lengths relative to their rest bone length L,
so a uniform change of size is explained by one scale rather than by 60 lengths, and it
keeps what the joints cannot see (e.g. a twist about a bone) at zero. Scales cost more:
MakeHuman's spine and clavicle joints move with soft tissue, and a cheap scale would chase
them (body scale down, head and hands up, lengths compensating) instead of meaning size. Rotations are updated
as matrices and turned into XYZ Euler angles at the end.
"""
import numpy as np

from .kinematics import local_matrices, local_matrices_from_rotations, world_matrices
from .rotations import matrix_to_euler_xyz, matrix_to_rotvec, rotvec_to_matrix

RIDGE = 1e-5
SCALE_RIDGE = 1e-2
ITERATIONS = 5
CHUNK = 512


def active_joints(parents):
    """Joints whose rotation moves another joint (i.e. that have children)."""
    active = np.zeros(len(parents), dtype=bool)
    active[parents[parents >= 0]] = True
    return active


def subtree_mask(parents):
    """[J,J] mask[a, j] = joint j is a or one of its descendants."""
    mask = np.eye(len(parents), dtype=bool)
    for j in range(len(parents)):
        p = parents[j]
        while p >= 0:
            mask[p, j] = True
            p = parents[p]
    return mask


def _jacobian(rig, world, active, below):
    """[N, J*3, P] derivative of the joint positions, P = A + 3*active + 3."""
    n, joints = world.shape[:2]
    pos = world[..., :3, 3]
    cols = []
    for a, j in enumerate(rig.attr_joint):
        if rig.attr_is_scale[a]:
            cols.append(np.log(2.0) * (pos - pos[:, j : j + 1]) * below[j][None, :, None])
            continue
        col = np.zeros_like(pos)
        for e in range(rig.length_start[a], rig.length_start[a + 1]):
            k = rig.length_joints[e]
            col += (world[:, rig.parents[k], :3, :3] @ rig.length_dirs[e])[:, None] * below[k][None, :, None]
        cols.append(col)
    for a in np.flatnonzero(active):
        rel = (pos - pos[:, a : a + 1]) * below[a][None, :, None]
        for k in range(3):
            cols.append(np.cross(np.eye(3)[k], rel))
    for k in range(3):
        cols.append(np.broadcast_to(np.eye(3)[k], pos.shape))
    return np.stack(cols, axis=-1).reshape(n, joints * 3, -1)


def _parent_rotations(world, parents, active):
    """[N, active, 3, 3] scale-free world rotation of each active joint's parent."""
    out = []
    for a in np.flatnonzero(active):
        p = parents[a]
        if p < 0:
            out.append(np.broadcast_to(np.eye(3), (len(world), 3, 3)))
        else:
            out.append(world[:, p, :3, :3] / np.linalg.norm(world[:, p, :3, 0], axis=-1)[:, None, None])
    return np.stack(out, axis=1)


def _rotate_locals(rp, pose, active, omega):
    """Apply world-axis rotation increments ω [N, active, 3] to the local pose matrices."""
    for col, a in enumerate(np.flatnonzero(active)):
        r = rp[:, col]
        pose[:, a] = np.swapaxes(r, -1, -2) @ rotvec_to_matrix(omega[:, col]) @ r @ pose[:, a]
    return pose


def ridge_weights(rig, active):
    """[P] ridge weight per unknown (ℓ, rotations, τ)."""
    bone = np.linalg.norm(rig.t_bar[rig.attr_joint], axis=1)
    attrs = np.where(rig.attr_is_scale, SCALE_RIDGE, RIDGE / np.maximum(bone, 1e-3) ** 2)
    return np.concatenate([attrs, np.full(3 * active.sum(), RIDGE), np.zeros(3)])


def residual_weights(names):
    """[J] weight of each joint in the fit: MakeHuman places the twist joints at the mean of
    two skin vertices, so they follow soft tissue rather than bone and are not fitted."""
    twist = ("upperarm02", "lowerarm02", "upperleg02", "lowerleg02")
    return np.array([0.0 if n.split(".")[0] in twist else 1.0 for n in names])


def _fit_chunk(rig, targets, weights, active, below):
    n, joints = targets.shape[:2]
    attrs = rig.attr_is_scale.size
    ell, tau = np.zeros((n, attrs)), np.zeros((n, 3))
    pose = np.broadcast_to(np.eye(3), (n, joints, 3, 3)).copy()
    ridge = ridge_weights(rig, active)
    row_w = np.repeat(weights, 3)
    for _ in range(ITERATIONS):
        world = world_matrices(rig.parents, local_matrices_from_rotations(rig, ell, pose, tau))
        rp = _parent_rotations(world, rig.parents, active)
        rotation = (rp @ matrix_to_rotvec(pose[:, active])[..., None])[..., 0].reshape(n, -1)
        u = np.concatenate([ell, rotation, tau], axis=1)
        jac = _jacobian(rig, world, active, below) * row_w[None, :, None]
        r = (world[..., :3, 3] - targets).reshape(n, -1) * row_w
        jt = np.swapaxes(jac, 1, 2)
        h = jt @ jac + np.diag(ridge)
        step = -np.linalg.solve(h, (jt @ r[..., None])[..., 0][..., None] + (ridge * u)[..., None])[..., 0]
        ell = ell + step[:, :attrs]
        tau = tau + step[:, -3:]
        pose = _rotate_locals(rp, pose, active, step[:, attrs:-3].reshape(n, -1, 3))
    return ell, matrix_to_euler_xyz(pose), tau


def fit_skeleton(rig, targets, weights):
    """Per body ℓ [N,A], θ [N,J,3] (XYZ Euler), τ [N,3] and joint residual [N,J] (metres)
    for rig joint targets [N,J,3] and per-joint residual weights [J]."""
    active, below = active_joints(rig.parents), subtree_mask(rig.parents)
    parts = [_fit_chunk(rig, targets[i : i + CHUNK], weights, active, below) for i in range(0, len(targets), CHUNK)]
    ell, theta, tau = (np.concatenate(x) for x in zip(*parts))
    pos = world_matrices(rig.parents, local_matrices(rig, ell, theta, tau))[..., :3, 3]
    return ell, theta, tau, np.linalg.norm(pos - targets, axis=-1)
