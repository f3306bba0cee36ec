"""Fitting held-out bodies for the model card: our decoupled model and a vertex-centric
SMPL-style baseline built from the same samples, both fitted by Levenberg-Marquardt on
vertex-to-vertex distance with pose (rotations of the non-finger joints that have children)
and translation free. Each model is a pair of functions of its coefficient vector p:
rest vertices x̃(p) (linear, with a constant Jacobian) and skinning transforms G(p).

A fit minimises the objective the photo fitter uses (paper §3.4), with vertices for data:

    E(p) = (1/n) Σ_v |x_v(p) − y_v|² / (1 mm)² + λ_s |β^s|² + λ_k |β^k|² + λ_θ Σ (θ / σ_θ)²

β^s, β^k in units of their standard deviation over the training bodies (the bases are scaled
so); θ the fitted joints' XYZ Euler angles, each in units of σ_θ, its root mean square over
the training bodies' rest poses (a Gaussian pose prior of the population fitted; 1 rad when
none is given); translation is free. λ = 0 is the plain least-squares fit.
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .kinematics import Rig, local_matrices, rest_world, world_matrices
from .rotations import euler_xyz_to_matrix, matrix_to_rotvec

ITERATIONS = 8
STEP = 1e-6
RIDGE = 1e-8
# The data term's unit: (1/n) Σ |r|² is in mm², so a weight λ prices one σ² of a latent like
# 1 mm² of mean squared vertex distance.
DATA_UNIT = 1e-3
# Some rotation axes never move in the training rest poses (σ_θ = 0); they still get a finite
# prior, one degree wide.
POSE_SIGMA_FLOOR = np.radians(1.0)


@dataclass(frozen=True)
class Prior:
    """L2 prior weights λ_s (surface), λ_k (skeleton), λ_θ (pose) of the objective above, and
    σ_θ [posed joints, 3] in radians (None: 1 rad)."""

    surface: float = 0.0
    skeleton: float = 0.0
    pose: float = 0.0
    pose_sigma: np.ndarray | None = None

    def pose_weights(self, joints):
        """[3 * joints] λ_θ / σ_θ² of each rotation coefficient."""
        sigma = np.ones(3 * joints) if self.pose_sigma is None else np.ravel(self.pose_sigma)
        return self.pose / sigma**2


def rest_pose_sigma(theta, posed_joints):
    """σ_θ [posed joints, 3]: root mean square of the training bodies' rest-pose rotations θ
    [N,J,3] (the build's skeletal fits), at least POSE_SIGMA_FLOOR."""
    return np.maximum(np.sqrt(np.mean(theta[:, posed_joints] ** 2, axis=0)), POSE_SIGMA_FLOOR)


@dataclass
class Linear:
    """x̃(p) = mean + basis · p[:k]; ``basis`` [k, V, 3]."""

    mean: np.ndarray
    basis: np.ndarray


def pose_joints(names, parents):
    """Joints whose rotation is fitted: those with children, fingers excluded."""
    has_child = np.zeros(len(parents), dtype=bool)
    has_child[parents[parents >= 0]] = True
    fingers = np.array([n.startswith(("finger", "metacarpal")) for n in names])
    return np.flatnonzero(has_child & ~fingers)


class OursModel:
    """Our model with ``shape`` surface and ``skeleton`` skeleton components (0 = unused)."""

    def __init__(self, model, rig, shape, skeleton, posed_joints):
        t = model.t
        self.rig, self.posed_joints = rig, posed_joints
        self.linear = Linear(t["template.vertices"], t["shape.basis"][:shape])
        self.skeleton_basis = t["skeleton.basis"][:skeleton]
        self.rest_inv = np.linalg.inv(rest_world(rig))
        self.counts = (shape, skeleton)

    def size(self):
        return sum(self.counts) + 3 * len(self.posed_joints) + 3

    def prior_weights(self, prior):
        """[P] λ of each coefficient: surface, skeleton, rotations, translation (free)."""
        shape, skel = self.counts
        return np.concatenate([np.full(shape, prior.surface), np.full(skel, prior.skeleton),
                               prior.pose_weights(len(self.posed_joints)), np.zeros(3)])

    def split(self, p):
        """(β^s, β^k, θ [posed joints, 3]) of one coefficient vector."""
        shape, skel = self.counts
        return p[:shape], p[shape : shape + skel], p[shape + skel : -3].reshape(-1, 3)

    def world(self, p):
        """[B,J,4,4] T_j for a batch of coefficient vectors [B,P]."""
        shape, skel = self.counts
        ell = p[:, shape : shape + skel] @ self.skeleton_basis if skel else np.zeros((len(p), self.rig.attr_is_scale.size))
        theta = np.zeros((len(p), self.rig.joint_count, 3))
        theta[:, self.posed_joints] = p[:, shape + skel : -3].reshape(len(p), -1, 3)
        return world_matrices(self.rig.parents, local_matrices(self.rig, ell, theta, p[:, -3:]))

    def transforms(self, p):
        """[B,J,3,4] G for a batch of coefficient vectors [B,P]."""
        return (self.world(p) @ self.rest_inv)[..., :3, :]


class BaselineModel:
    """Vertex-centric baseline (the SMPL recipe): PCA over the raw A-pose meshes, joints
    regressed from its vertices, axis-aligned joint frames, the same tree and skin weights."""

    def __init__(self, mean, basis, regressor, parents, components, posed_joints):
        self.linear = Linear(mean, basis[:components])
        self.regressor, self.parents, self.posed_joints = regressor, parents, posed_joints
        self.counts = (components,)

    def size(self):
        return self.counts[0] + 3 * len(self.posed_joints) + 3

    def prior_weights(self, prior):
        """[P] λ of each coefficient: its raw-mesh components count as surface (they are scaled
        to σ like ours), then rotations, translation (free)."""
        return np.concatenate([np.full(self.counts[0], prior.surface), prior.pose_weights(len(self.posed_joints)),
                               np.zeros(3)])

    def transforms(self, p):
        k = self.counts[0]
        rest = self.linear.mean + np.tensordot(p[:, :k], self.linear.basis, axes=1)
        joints = np.einsum("jv,bvc->bjc", self.regressor, rest)
        theta = np.zeros(joints.shape)
        theta[:, self.posed_joints] = p[:, k:-3].reshape(len(p), -1, 3)
        local = np.zeros(joints.shape[:2] + (4, 4))
        local[..., :3, :3] = euler_xyz_to_matrix(theta)
        rel = joints - np.where(self.parents[None, :, None] >= 0, joints[:, np.maximum(self.parents, 0)], 0.0)
        local[..., :3, 3] = rel
        local[:, 0, :3, 3] += p[:, -3:]
        local[..., 3, 3] = 1.0
        world = world_matrices(self.parents, local)
        g = world.copy()
        g[..., :3, 3] -= np.einsum("bjac,bjc->bja", world[..., :3, :3], joints)
        return g[..., :3, :]


def joint_regressor(rest_meshes, joints, radius=0.04):
    """[J, V] least-squares regressor from each joint's nearby vertices (within ``radius`` of
    the joint on the mean mesh, at least 20) to its position, over the training meshes."""
    mean_mesh, mean_joints = rest_meshes.mean(0), joints.mean(0)
    reg = np.zeros((joints.shape[1], rest_meshes.shape[1]))
    for j in range(joints.shape[1]):
        d = np.linalg.norm(mean_mesh - mean_joints[j], axis=1)
        near = np.flatnonzero(d < max(radius, np.sort(d)[19]))
        a = rest_meshes[:, near].transpose(0, 2, 1).reshape(-1, len(near))
        b = joints[:, j].reshape(-1)
        reg[j, near] = np.linalg.solve(a.T @ a + 1e-8 * np.eye(len(near)), a.T @ b)
    return reg


def _posed(model, w_fit, p, fit_vertices):
    """Posed fit vertices [n,3], blended transforms [n,3,4] and rest vertices [n,3] at p."""
    lin = model.linear
    k = lin.basis.shape[0]
    g = model.transforms(p[None])[0]
    rest = lin.mean[fit_vertices] + np.tensordot(p[:k], lin.basis[:, fit_vertices], axes=1)
    a = (w_fit @ g.reshape(len(g), 12)).reshape(-1, 3, 4)
    return np.einsum("vab,vb->va", a[..., :3], rest) + a[..., 3], a, rest


def _jacobian(model, w_fit, p, a, rest, fit_vertices):
    lin = model.linear
    k, size = lin.basis.shape[0], model.size()
    probes = np.repeat(p[None], size + 1, axis=0)
    probes[1:] += STEP * np.eye(size)
    g = model.transforms(probes)
    dg = (g[1:] - g[0]) / STEP
    da = (w_fit @ dg.transpose(1, 0, 2, 3).reshape(dg.shape[1], -1)).reshape(len(fit_vertices), size, 3, 4)
    jac = np.einsum("vpab,vb->vap", da[..., :3], rest) + da[..., 3].transpose(0, 2, 1)
    jac[..., :k] += np.einsum("vab,kvb->vak", a[..., :3], lin.basis[:, fit_vertices])
    return jac.reshape(-1, size)


def fit(model, skin_w, target, fit_vertices, prior=Prior()):
    """Levenberg-Marquardt fit of a model to one posed mesh ``target`` [V,3] on
    ``fit_vertices``, minimising E(p) of the module docstring under ``prior``; ``skin_w`` is the
    dense [V, J] weight matrix. Returns the coefficient vector and the fitted vertices [V,3]."""
    w_fit = sp.csr_matrix(skin_w[fit_vertices])
    goal = target[fit_vertices]
    p = np.zeros(model.size())
    # E scaled by n mm²: the data term stays Σ|r|² in m², as in the unregularised fit.
    lam = len(fit_vertices) * DATA_UNIT**2 * model.prior_weights(prior)
    objective = lambda x, q: np.sum((x - goal) ** 2) + np.sum(lam * q**2)
    x, a, rest = _posed(model, w_fit, p, fit_vertices)
    cost, damping = objective(x, p), 1e-3
    for _ in range(ITERATIONS):
        jac = _jacobian(model, w_fit, p, a, rest, fit_vertices)
        h, grad = jac.T @ jac + np.diag(lam), jac.T @ (x - goal).reshape(-1) + lam * p
        for _attempt in range(8):
            step = -np.linalg.solve(h + damping * np.diag(np.diag(h)) + RIDGE * np.eye(len(p)), grad)
            x_new, a_new, rest_new = _posed(model, w_fit, p + step, fit_vertices)
            new_cost = objective(x_new, p + step)
            if new_cost < cost:
                p, x, a, rest, cost = p + step, x_new, a_new, rest_new, new_cost
                damping = max(damping / 3, 1e-7)
                break
            damping *= 4
    return p, evaluate(model, skin_w, p)


def evaluate(model, skin_w, p):
    """Posed vertices [V,3] of one coefficient vector."""
    lin = model.linear
    k = lin.basis.shape[0]
    g = model.transforms(p[None])[0]
    rest = lin.mean + np.tensordot(p[:k], lin.basis, axes=1)
    a = (sp.csr_matrix(skin_w) @ g.reshape(len(g), 12)).reshape(-1, 3, 4)
    return np.einsum("vab,vb->va", a[..., :3], rest) + a[..., 3]


def latent_extremes(model, p, joint_names):
    """What a fit of ``OursModel`` used: largest |β^s| and |β^k| (σ), and largest joint rotation
    and largest hip (upperleg01) rotation, as angles in degrees."""
    surface, skeleton, theta = model.split(p)
    angle = np.degrees(np.linalg.norm(matrix_to_rotvec(euler_xyz_to_matrix(theta)), axis=-1))
    hips = [i for i, j in enumerate(model.posed_joints) if joint_names[j].startswith("upperleg01")]
    peak = lambda x: float(np.abs(x).max()) if len(x) else 0.0
    return {"surface": peak(surface), "skeleton": peak(skeleton), "rotation": peak(angle), "hip": peak(angle[hips])}


def joint_error_mm(model, p, joints, weights):
    """Weighted mean distance (mm) of the fitted joints from ``joints`` [J,3] (a body's rig joints)."""
    d = np.linalg.norm(model.world(p[None])[0, :, :3, 3] - joints, axis=1)
    return float(np.sum(weights * d) / np.sum(weights) * 1e3)
