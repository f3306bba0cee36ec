"""Measurement 1: how much of the surface basis lies in the span of the skeleton's own vertex fields.

A skeletal attribute a changes the rest-pose mesh by the field D_a = ∂x/∂ℓ_a (x = the skinned rest mesh
of the mean body, θ = 0), found here by central differences of the reference's stages. The surface basis
stores S_n = sqrt(λ_n) u_n (docs/model-format.md: rows scaled so that β^s ~ N(0, 1)), so Σ_n |S_n|² is
its total variance and Σ_n |Q Qᵀ S_n|² the part a skeleton edit could produce instead (Q: an orthonormal
basis of span{D_a}). A random field lands in that span by rank / dim on average: the control.
"""
import numpy as np

from tools.atlas_ref import forward as fw

# Central differences: lengths act linearly (O(ε²) is exact up to rounding), scales through 2^σ
# (truncation ~ε² = 1e-8 relative), far below the figure's 0.1 % resolution.
FIELD_STEP = 1e-4
# Singular values below this fraction of the largest are rank deficiency (e.g. two attributes that move
# the same joint the same way), not directions: keeping them would only add noise to Q.
RANK_TOLERANCE = 1e-9


def rest_mesh(model, attributes):
    """[V,3] the mean body's rest-pose (θ = 0) mesh with attribute edits δℓ [A]: X̄ skinned by G(ℓ)."""
    joints = len(model.parents)
    skeleton = np.zeros(model.meta["skeletonComponents"])
    world, rest = fw.joint_transforms(model, skeleton, attributes, np.zeros((joints, 3)), np.zeros(3))
    g = fw.skinning_transforms(world, rest)
    return fw.linear_blend_skinning(model.t["template.vertices"], model.t["skin.indices"], model.t["skin.weights"], g)


def displacement_fields(model, step=FIELD_STEP):
    """[A, V·3] ∂x/∂ℓ_a at ℓ = 0 (metres per attribute unit: metre for lengths, log2 unit for scales)."""
    count = len(model.meta["skeletalAttributes"])
    fields = []
    for a in range(count):
        delta = np.zeros(count)
        delta[a] = step
        fields.append(((rest_mesh(model, delta) - rest_mesh(model, -delta)) / (2 * step)).reshape(-1))
    return np.asarray(fields)


def orthonormal_span(fields, tolerance=RANK_TOLERANCE):
    """[N, r] orthonormal columns spanning the rows of ``fields`` [A, N] (r = numerical rank)."""
    u, s, _ = np.linalg.svd(np.asarray(fields).T, full_matrices=False)
    return u[:, s > tolerance * s[0]]


def span_fraction(basis, q):
    """Variance-weighted fraction of ``basis`` [S, N] (rows as stored, scaled by their standard deviation)
    in the span of the orthonormal columns ``q`` [N, r]. Returns (total fraction, [S] per-row fractions)."""
    basis = np.asarray(basis, dtype=np.float64).reshape(len(basis), -1)
    inside = ((basis @ q) ** 2).sum(axis=1)
    norms = (basis ** 2).sum(axis=1)
    return float(inside.sum() / norms.sum()), inside / np.where(norms > 0, norms, 1.0)


def random_control(q, count=128, seed=0):
    """Fraction of ``count`` iid Gaussian fields in the span of ``q``, and the expectation rank / dim."""
    fields = np.random.default_rng(seed).standard_normal((count, q.shape[0]))
    return span_fraction(fields, q)[0], q.shape[1] / q.shape[0]


def measure_span(model):
    """Figures of measurement 1 on ``model``: total and per-component fractions of the surface basis in the
    attributes' span, the rank of that span, the random control, and the per-attribute fraction of each
    D_a that the surface basis can reproduce (how much of a skeleton edit a surface slider imitates)."""
    fields = displacement_fields(model)
    q = orthonormal_span(fields)
    basis = model.t["shape.basis"]
    total, per_component = span_fraction(basis, q)
    random, expected = random_control(q)
    surface = orthonormal_span(basis.reshape(len(basis), -1))
    _, reproduced = span_fraction(fields, surface)
    names = [a["name"] for a in model.meta["skeletalAttributes"]]
    return {
        "fraction": total,
        "perComponent": per_component.tolist(),
        "rank": int(q.shape[1]),
        "dimension": int(q.shape[0]),
        "randomFraction": random,
        "randomExpected": expected,
        "attributeReproducedBySurface": dict(zip(names, reproduced.tolist())),
    }
