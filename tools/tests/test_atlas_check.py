"""Unit tests of tools/atlas_check's pure measurements on small synthetic cases with known answers."""
import numpy as np
import pytest

from tools.atlas_check import folds, measures, midline, span
from tools.atlas_ref.forward import euler_xyz_to_matrix


# --- 1. span -------------------------------------------------------------------------------------

def test_a_basis_inside_the_span_is_all_in_it_and_an_orthogonal_one_none():
    rng = np.random.default_rng(0)
    fields = rng.standard_normal((5, 40))
    q = span.orthonormal_span(fields)
    inside = rng.standard_normal((7, 5)) @ fields
    other = rng.standard_normal((7, 40))
    outside = other - (other @ q) @ q.T
    # Measured 1 - 2.2e-16 and 3.7e-32.
    assert span.span_fraction(inside, q)[0] == pytest.approx(1.0, abs=1e-12)
    assert span.span_fraction(outside, q)[0] == pytest.approx(0.0, abs=1e-12)


def test_the_fraction_weights_each_basis_row_by_its_variance():
    q = np.eye(4)[:, :1]
    basis = np.array([[3.0, 0, 0, 0], [0, 0, 1.0, 0]])
    total, per_row = span.span_fraction(basis, q)
    assert total == pytest.approx(9 / 10, abs=1e-15)
    assert per_row.tolist() == pytest.approx([1.0, 0.0], abs=1e-15)


def test_rank_deficient_fields_give_their_rank():
    rng = np.random.default_rng(1)
    base = rng.standard_normal((3, 30))
    fields = np.concatenate([base, base[:1] * 2.0, base[1:2] - base[2:3]])
    q = span.orthonormal_span(fields)
    assert q.shape == (30, 3)
    assert np.abs(q.T @ q - np.eye(3)).max() < 1e-12


def test_random_fields_land_in_the_span_by_rank_over_dimension():
    q = span.orthonormal_span(np.random.default_rng(2).standard_normal((20, 2000)))
    measured, expected = span.random_control(q, count=128, seed=3)
    assert expected == 0.01
    # 128 fields of 2000 entries: the fraction's relative spread is sqrt(2/(20·128)) = 2.8 %; measured 0.0095.
    assert measured == pytest.approx(expected, rel=0.15)


# --- 2. measurements ---------------------------------------------------------------------------

def _figure():
    """A stick figure: feet at y = 0, head top at 1.7, crotch (midline points 0, 1) at 0.8 and 1.2."""
    points = np.array([[0.0, 0.8, 0.0], [0.0, 1.2, 0.1], [0.1, 0.0, 0.0], [-0.1, 0.0, 0.0], [0.0, 1.7, 0.0],
                       [0.18, 1.45, 0.0], [-0.18, 1.45, 0.0], [0.85, 1.3, 0.0], [-0.84, 1.3, 0.0]])
    return points, np.array([0, 1, 4])


def test_stature_inseam_shoulder_width_and_arm_span_of_a_stick_figure():
    points, midline_ = _figure()
    assert measures.stature(points) == pytest.approx(1.7)
    assert measures.inseam(points, midline_) == pytest.approx(0.8)
    assert measures.landmark_distance(points, (5, 6)) == pytest.approx(0.36)
    assert measures.arm_span(points) == pytest.approx(1.69)
    lifted = points + [0.3, -0.2, 0.5]
    assert measures.stature(lifted) == pytest.approx(1.7) and measures.inseam(lifted, midline_) == pytest.approx(0.8)


def test_the_acromion_is_the_top_of_the_column_over_the_joint():
    points = np.array([[0.17, 0.55, 0.0], [0.175, 0.59, 0.005], [0.17, 0.62, 0.03], [0.2, 0.61, 0.0],
                       [0.17, 0.50, 0.0]])
    assert measures.acromion_vertex(points, np.array([0.175, 0.53, 0.0]), radius=0.015) == 1
    with pytest.raises(ValueError):
        measures.acromion_vertex(points, np.array([0.5, 0.53, 0.0]), radius=0.015)


def test_aligning_rotation_takes_u_to_v_and_is_the_smallest():
    u, v = np.array([0.3, -0.4, 0.2]), np.array([1.0, 0.0, 0.0])
    r = measures.aligning_rotation(u, v)
    assert np.abs(r @ (u / np.linalg.norm(u)) - v).max() < 1e-15
    # The smallest rotation turns about u × v, which it leaves fixed.
    axis = np.cross(u, v)
    assert np.abs(r @ axis - axis).max() < 1e-15
    assert np.array_equal(measures.aligning_rotation(v, 2 * v), np.eye(3))


def test_local_angles_turn_the_joint_frame_in_world_space_in_the_references_convention():
    rng = np.random.default_rng(4)
    parent = euler_xyz_to_matrix(rng.uniform(-1, 1, 3))
    current = rng.uniform(-0.5, 0.5, 3)
    change = measures.aligning_rotation(rng.standard_normal(3), rng.standard_normal(3))
    theta = measures.local_angles(parent, change, current)
    world_before = parent @ euler_xyz_to_matrix(current)
    # Measured 5.6e-16.
    assert np.abs(parent @ euler_xyz_to_matrix(theta) - change @ world_before).max() < 5e-15


# --- 3. folds ----------------------------------------------------------------------------------

STRIP = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0], [2, 1, 0]], dtype=float)
STRIP_QUADS = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])


def test_corner_normals_of_a_counter_clockwise_quad_point_out():
    n = folds.corner_normals(STRIP, STRIP_QUADS)
    assert n.shape == (2, 4, 3)
    assert np.array_equal(n, np.broadcast_to([0.0, 0.0, 1.0], n.shape))


def test_a_quad_folded_back_over_its_neighbour_counts_one():
    rest = folds.corner_normals(STRIP, STRIP_QUADS)
    folded = STRIP.copy()
    folded[[2, 5], 0] = 0.5
    assert folds.inverted_faces(rest, folded, STRIP_QUADS).tolist() == [False, True]
    assert folds.inverted_area_normals(folds.area_normals(STRIP, STRIP_QUADS), folded, STRIP_QUADS).tolist() == [False, True]


def test_scaling_and_moving_a_mesh_inverts_nothing():
    rest = folds.corner_normals(STRIP, STRIP_QUADS)
    moved = STRIP * [0.3, 2.0, 1.0] + [1.0, -2.0, 5.0]
    assert not folds.inverted_faces(rest, moved, STRIP_QUADS).any()


def test_a_fold_along_a_diagonal_is_caught_by_the_corners_not_by_the_area_normal():
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    quad = np.array([[0, 1, 2, 3]])
    folded = square.copy()
    folded[2] = [0.2, 0.2, 0.0]  # v2 pulled back across the diagonal v1-v3
    assert folds.inverted_faces(folds.corner_normals(square, quad), folded, quad).tolist() == [True]
    assert folds.inverted_area_normals(folds.area_normals(square, quad), folded, quad).tolist() == [False]


def test_skin_batch_blends_transforms_like_lbs():
    indices = np.array([[0, 1], [1, 0]])
    weights = np.array([[0.25, 0.75], [1.0, 0.0]])
    skin = folds.skin_matrix(indices, weights, 2)
    g = np.tile(np.eye(4), (2, 2, 1, 1))
    g[0, 1, :3, 3] = [1.0, 0, 0]
    g[1, 0, :3, :3] *= 2.0
    rest = np.array([[1.0, 2.0, 3.0], [0.0, 1.0, 0.0]])
    x = folds.skin_batch(skin, rest, g)
    assert np.allclose(x[0], [[1.75, 2.0, 3.0], [1.0, 1.0, 0.0]], atol=1e-15)
    assert np.allclose(x[1], [[1.25, 2.5, 3.75], [0.0, 1.0, 0.0]], atol=1e-15)


# --- 4. midline ----------------------------------------------------------------------------------

def test_limit_points_are_a_grid_axis_extremes_and_interior_without_duplicates():
    points = midline.limit_points([-1.0, -0.5, 0.0], [2.0, 0.5, 0.0], interior=0, grid=2)
    # A zero-width z axis folds 8 corners into 4, and its two axis extremes into the origin.
    assert len(points) == 4 + 4 + 1
    assert {tuple(p) for p in points} >= {(-1.0, -0.5, 0.0), (2.0, 0.5, 0.0), (2.0, 0.0, 0.0), (0.0, 0.0, 0.0)}
    # grid 4: x in {-1, 0, 1, 2}, y in {-1/2, -1/6, 1/6, 1/2}, z = 0 (16 points, the corners among them);
    # of the 5 distinct axis extremes, (0, ±1/2, 0) lie on it, (-1, 0, 0), (2, 0, 0) and (0, 0, 0) do not.
    grid = midline.limit_points([-1.0, -0.5, 0.0], [2.0, 0.5, 0.0], interior=0, grid=4)
    assert len(grid) == 16 + 3 and {tuple(p) for p in grid} >= {(1.0, 0.5, 0.0), (0.0, 0.0, 0.0)}
    inside = midline.limit_points([-1.0, -0.5, -0.2], [2.0, 0.5, 0.3], interior=5, grid=4)[64 + 6:]
    assert len(inside) == 5 and np.all(inside >= [-1.0, -0.5, -0.2]) and np.all(inside <= [2.0, 0.5, 0.3])


def test_a_corrective_confined_to_its_side_gives_zero_and_a_crossing_one_its_size():
    rest_x = np.array([0.3, 0.1, 0.0, -0.04, -0.06, -0.3])
    own_side = np.zeros((6, 3))
    own_side[:2] = [0.0, 0.01, 0.0]
    own_side[3] = [0.0, 0.0, 0.02]  # within the 5 cm margin: not counted
    assert midline.cross_side(own_side, rest_x, side=1.0) == (0.0, 0)
    crossing = own_side.copy()
    crossing[4] = [0.0, 0.003, 0.004]
    crossing[5] = [0.0005, 0.0, 0.0]
    largest, over = midline.cross_side(crossing, rest_x, side=1.0)
    assert largest == pytest.approx(0.005) and over == 1
    assert midline.cross_side(crossing, -rest_x, side=-1.0) == (largest, over)


def test_side_of_reads_both_naming_schemes():
    assert [midline.side_of(n) for n in ("clavicle.L", "hip_r", "spine01", "eye.R", "knee_l")] == [1, -1, 0, -1, 1]
