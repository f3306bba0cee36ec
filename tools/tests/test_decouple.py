"""The surface-off-the-skeleton projection of the build (tools/atlas_build/decouple.py), on the committed
model's skeleton (no wheel, no rebuild). Bounds are ~10x the largest difference measured."""
import numpy as np
import pytest

from tools.atlas_build import decouple as dc
from tools.atlas_build.kinematics import rig_from_model
from tools.atlas_check.span import displacement_fields

BODY = 13380


@pytest.fixture(scope="module")
def rig(model):
    return rig_from_model(model)


@pytest.fixture(scope="module")
def fields(model, rig):
    t = model.t
    return dc.template_fields(rig, t["skin.indices"], t["skin.weights"], t["template.vertices"]).reshape(76, -1)


def orthogonal_part(z, fields, weights):
    """Rows z [N, V·3] less their weighted least-squares fit by the rows of ``fields``: their part
    M-orthogonal to the fields, found without SkeletonSpan."""
    root = np.sqrt(np.repeat(weights, 3))
    c = np.linalg.lstsq((fields * root).T, (z * root).T, rcond=None)[0]
    return z - c.T @ fields


def test_fields_agree_with_the_reference(model, fields):
    # atlas_check differentiates the reference forward model (tools/atlas_ref), the build its own kinematics.
    reference = displacement_fields(model)
    # Measured 1.8e-12 relative to the largest field entry (the scales' central differences).
    assert np.abs(fields - reference).max() < 2e-11 * np.abs(reference).max()


@pytest.mark.parametrize("metric", ["euclidean", "area"])
def test_projection_loses_exactly_the_skeleton_part(model, fields, metric):
    rng = np.random.default_rng(0)
    template = model.t["template.vertices"]
    weights = dc.vertex_areas(model.t["mesh.faces"], template) if metric == "area" else np.ones(len(template))
    span = dc.SkeletonSpan.of(fields, weights)
    assert span.q.shape[1] == 76
    c = rng.normal(0.0, 0.01, (3, 76))
    skeletal = c @ fields
    soft = orthogonal_part(rng.normal(0.0, 0.005, (3, fields.shape[1])), fields, weights)
    kept = span.remove(skeletal + soft)
    # Measured 1.5e-15 m (euclidean) and 4.6e-15 m (area) against parts up to 0.07 m (skeletal) and 0.02 m.
    assert np.abs(kept - soft).max() < 5e-14
    # Measured 9.0e-15 and 6.6e-15 against coefficients of ~0.01 (the 76 fields are independent).
    assert np.abs(span.coefficients(skeletal + soft) - c).max() < 1e-13
    inside, total = span.energy(skeletal + soft)
    m = np.repeat(weights / weights.mean(), 3)
    # Measured 2.0e-15 (area) and 0 relative.
    assert inside == pytest.approx((skeletal ** 2 * m).sum(), rel=1e-14)
    assert total == pytest.approx(((skeletal + soft) ** 2 * m).sum(), rel=1e-14)


def test_soft_tissue_only_keeps_the_mean_and_nothing_in_the_span(model, fields):
    rng = np.random.default_rng(1)
    template = model.t["template.vertices"].reshape(-1)
    span = dc.SkeletonSpan.of(fields)
    skeletal = rng.normal(0.0, 0.01, (40, 76)) @ fields
    soft = orthogonal_part(rng.normal(0.0, 0.003, (40, len(template))), fields, np.ones(len(template) // 3))
    rows = template + skeletal + soft
    mean = rows.mean(0)
    out, removed = dc.soft_tissue_only(rows.copy(), span)
    # Measured 6.7e-16 m: the mean is kept.
    assert np.abs(out.mean(0) - mean).max() < 7e-15
    # Measured 2.0e-15 m: each row is the mean plus exactly its soft part about the mean.
    assert np.abs(out - (mean + soft - soft.mean(0))).max() < 2e-14
    expected = ((skeletal - skeletal.mean(0)) ** 2).sum() / ((rows - mean) ** 2).sum()
    # Measured 8.0e-16 relative.
    assert removed == pytest.approx(expected, rel=1e-14)


def test_extent_mask_picks_the_heights_of_crown_and_soles():
    rng = np.random.default_rng(2)
    vertices = np.column_stack([rng.uniform(-0.3, 0.3, 500), np.linspace(0.0, 1.7, 500), rng.uniform(-0.1, 0.1, 500)])
    vertices = np.vstack([vertices, [[0.0, 1.75, 0.0]]])  # an eye above the crown: not a body vertex
    mask = dc.extent_mask(vertices, 500, band=0.01)
    rows = np.flatnonzero((vertices[:500, 1] > 1.69) | (vertices[:500, 1] < 0.01))
    assert np.flatnonzero(mask[:, 1]).tolist() == rows.tolist()
    assert not mask[:, [0, 2]].any()


def test_fixed_coordinates_and_fields_are_removed_together(model, fields):
    rng = np.random.default_rng(4)
    fixed = dc.extent_mask(model.t["template.vertices"], BODY).reshape(-1)
    span = dc.SkeletonSpan.of(fields, fixed=fixed)
    assert span.rank == 76 + fixed.sum()
    skeletal = rng.normal(0.0, 0.01, (2, 76)) @ fields
    # Soft tissue of the complement: nothing on the fixed coordinates, orthogonal to the fields off them.
    off = np.where(fixed, 0.0, fields)
    soft = np.where(fixed, 0.0, orthogonal_part(rng.normal(0.0, 0.005, (2, fields.shape[1])), off, np.ones(BODY + 144)))
    heights = np.where(fixed, rng.normal(0.0, 0.005, (2, fields.shape[1])), 0.0)
    kept = span.remove(skeletal + soft + heights)
    # Measured 5.0e-16 m against parts up to 0.07 m.
    assert np.abs(kept - soft).max() < 5e-15
    assert np.abs(kept[:, fixed]).max() == 0.0
    inside, total = span.energy(skeletal + soft + heights)
    # Measured 4.5e-16 relative.
    assert total - inside == pytest.approx((soft ** 2).sum(), rel=5e-15)


def test_vertex_areas_split_each_quad_over_its_corners():
    # Two unit-square quads side by side (2 x 1), and a triangle.
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], dtype=float)
    quads = dc.vertex_areas(np.array([[0, 1, 4, 3], [1, 2, 5, 4]]), v)
    assert quads.tolist() == [0.25, 0.5, 0.25, 0.25, 0.5, 0.25]
    assert dc.vertex_areas(np.array([[0, 2, 5]]), v).tolist() == pytest.approx([1 / 3, 0, 1 / 3, 0, 0, 1 / 3])


def test_reconstruction_error_of_a_known_offset():
    rng = np.random.default_rng(3)
    template = rng.normal(size=(BODY + 4, 3))
    basis = np.zeros((2, BODY + 4, 3))
    basis[0, :, 0], basis[1, :, 1] = 1.0, 2.0
    rest = template + 0.3 * basis[0] - 0.7 * basis[1]
    rest[:, 2] += 0.004  # outside the basis: the whole error
    rest[BODY:, 2] += 1.0   # eyes are not counted
    assert dc.reconstruction_error(template, basis, rest[None], BODY) == pytest.approx(0.004, rel=1e-9)


def grid_quads(n):
    """[(n-1)², 4] quads of an n × n vertex grid."""
    i = np.arange(n - 1)
    a = (i[:, None] * n + i[None, :]).ravel()
    return np.stack([a, a + 1, a + n + 1, a + n], axis=1)


def test_edge_laplacian_of_a_grid():
    lap = dc.edge_laplacian(grid_quads(3), 9).toarray()
    # Centre vertex: 4 edge neighbours (diagonals are not edges); corners: 2.
    assert lap[4].tolist() == [0, -1, 0, -1, 4, -1, 0, -1, 0]
    assert lap[0].tolist() == [2, -1, 0, -1, 0, 0, 0, 0, 0]
    assert np.allclose(lap.sum(1), 0.0)


def test_smoothed_removal_is_the_least_rough_correction_off_the_span():
    # Independent of the implementation: solve min δᵀ(I + μL)δ subject to Uᵀ(r − δ) = 0 by its KKT system.
    rng = np.random.default_rng(7)
    n, mu = 8, 5.0
    count = n * n
    lap = dc.edge_laplacian(grid_quads(n), count).toarray()
    fields = rng.normal(size=(3, count * 3))
    fixed = np.zeros(count * 3, dtype=bool)
    fixed[[5, 100]] = True
    span = dc.SkeletonSpan.of(fields, fixed=fixed).smoothed(dc.sp.csr_matrix(lap), mu)
    r = rng.normal(size=(2, count * 3))
    kept = span.remove(r)
    u = np.concatenate([np.where(fixed, 0.0, fields).T, np.eye(count * 3)[:, fixed]], axis=1)
    metric = np.kron(np.eye(count) + mu * lap, np.eye(3))
    k = u.shape[1]
    kkt = np.block([[2 * metric, u], [u.T, np.zeros((k, k))]])
    for row, out in zip(r, kept):
        solution = np.linalg.solve(kkt, np.concatenate([np.zeros(count * 3), u.T @ row]))
        # Measured 4.4e-16 against entries of ~1.
        assert np.abs(out - (row - solution[: count * 3])).max() < 1e-13
    assert np.abs(u.T @ kept.T).max() < 1e-12
    # A projection: what is off the span stays.
    assert np.abs(span.remove(kept) - kept).max() < 1e-13


def test_smoothed_removal_leaves_no_steps_at_the_joints(model, fields):
    # The bug it fixes: a smooth residual (a low-frequency field over the body) lost its span part
    # orthogonally, through the length fields' steps at the joints, and came out rough.
    template = model.t["template.vertices"]
    fixed = dc.extent_mask(template, BODY)
    plain = dc.SkeletonSpan.of(fields, fixed=fixed)
    lap = dc.edge_laplacian(model.t["mesh.faces"], len(template))
    smooth = plain.smoothed(lap)
    y = template[:, 1:2]
    r = (0.01 * np.cos(4.0 * y) * template * [1.0, 0.0, 1.0]).reshape(1, -1)

    def roughness(x):
        x = x.reshape(-1, 3)[:BODY]
        return float((x * (lap[:BODY, :BODY] @ x)).sum() / (x * x).sum())

    kept = smooth.remove(r)
    inside, total = smooth.energy(kept)
    assert inside < 1e-28 * total
    # Dirichlet energy per unit norm of the part removed, measured: 0.0054 orthogonally (rougher than the
    # residual's own 0.0022: the steps), 0.00084 smoothed.
    assert roughness(r - kept) < 0.5 * roughness(r) < roughness(r - plain.remove(r))
