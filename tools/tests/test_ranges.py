"""Fold-free attribute ranges (tools/atlas_build/ranges.py): the corner polynomial's roots on synthetic strips,
and on the shipped model every attribute alone at its min and max folding nothing, counted by the
independent check (tools/atlas_check/folds.py)."""
import numpy as np
import pytest

from tools.atlas_build import ranges
from tools.atlas_check import folds


def strip(count=6):
    """A row of unit quads in the xy-plane, counter-clockwise seen from +z: vertices [2·(count+1), 3], quads."""
    x = np.arange(count + 1, dtype=np.float64)
    vertices = np.concatenate([np.column_stack([x, np.zeros_like(x), np.zeros_like(x)]),
                               np.column_stack([x, np.ones_like(x), np.zeros_like(x)])])
    top = count + 1
    quads = np.array([[i, i + 1, top + i + 1, top + i] for i in range(count)])
    return vertices, quads


def brute_force_bounds(vertices, quads, field, steps=np.linspace(-3.0, 3.0, 60001)):
    """The first g on either side of 0 at which a corner turns, by scanning."""
    def folded(g):
        p = (vertices + g * field)[quads]
        n = np.cross(np.roll(p, -1, axis=1) - p, np.roll(p, 1, axis=1) - p)
        p0 = vertices[quads]
        n0 = np.cross(np.roll(p0, -1, axis=1) - p0, np.roll(p0, 1, axis=1) - p0)
        return (np.einsum("fci,fci->fc", n, n0) <= 0).any()
    negative = [g for g in steps[steps < 0][::-1] if folded(g)]
    positive = [g for g in steps[steps > 0] if folded(g)]
    return (negative[0] if negative else -np.inf), (positive[0] if positive else np.inf)


def test_a_step_along_the_strip_folds_when_the_edge_closes():
    vertices, quads = strip()
    field = np.zeros_like(vertices)
    field[vertices[:, 0] >= 3, 0] = 1.0  # everything from x = 3 on moves along +x: the edges 2-3 stretch or close
    lowest, highest = ranges.corner_roots(vertices, quads, field)
    assert lowest == pytest.approx(-1.0, abs=1e-12)  # the unit edge closes at g = −1
    assert highest == np.inf


def test_roots_agree_with_a_scan_for_random_fields():
    rng = np.random.default_rng(0)
    vertices, quads = strip()
    for _ in range(5):
        field = rng.normal(0.0, 0.6, vertices.shape)
        field[:, 2] = 0.0  # in the plane: the quadratic term is active
        lowest, highest = ranges.corner_roots(vertices, quads, field)
        scan_low, scan_high = brute_force_bounds(vertices, quads, field)
        # The scan's step is 1e-4: the exact roots lie within one step before the first folded sample.
        assert scan_low <= lowest < scan_low + 1.1e-4 or (lowest == -np.inf and scan_low == -np.inf)
        assert scan_high - 1.1e-4 < highest <= scan_high or (highest == np.inf and scan_high == np.inf)


def test_field_coefficient_and_attribute_are_inverse():
    for value in (-0.7, -0.1, 0.0, 0.3, 1.2):
        assert ranges.to_attribute(ranges.to_field(value, True), True) == pytest.approx(value, abs=1e-12)
        assert ranges.to_attribute(ranges.to_field(value, False), False) == value
    assert ranges.to_attribute(-2.0, True) == -np.inf  # a scale factor ≤ 0: no attribute value


@pytest.fixture(scope="module")
def single_sets(model):
    sets = folds.body_sets(model, 0)
    return {"single": sets["single"]}


@pytest.mark.parametrize("level", ["base", "ultra"])
def test_every_attribute_alone_at_its_limits_folds_nothing(model, single_sets, level):
    counts = folds.count_sets(model, folds.levels(model, (level,))[level], single_sets)["single"][:, 0]
    labels = single_sets["single"][2]
    assert {labels[i]: int(c) for i, c in enumerate(counts) if c} == {}


@pytest.mark.xfail(strict=True, reason="issue 11 item 2, open: every attribute at its minimum together still folds "
                                       "12 quads at base (98 at ultra) after the per-attribute and combined caps: a "
                                       "box of ranges cannot forbid it without limits on sums along a chain (model card)")
def test_all_attributes_at_their_minimum_fold_nothing(model):
    sets = {"extremes": folds.body_sets(model, 0)["extremes"]}
    counts = folds.count_sets(model, folds.levels(model, ("base",))["base"], sets)["extremes"][:, 0]
    assert counts.tolist() == [0, 0]


def two_part_strip(boundaries):
    """The strip of ``strip()`` skinned rigidly to joints 0..len(boundaries): a vertex with x ≥ boundaries[k]
    (and below the next) follows joint k + 1. Returns one level for ``combined_fold_free_ranges``."""
    vertices, quads = strip()
    joint = np.searchsorted(np.asarray(boundaries, dtype=np.float64), vertices[:, 0], side="right")
    return [(vertices, quads, joint[:, None].astype(np.int64), np.ones((len(vertices), 1)))]


def translation_derivatives(subtrees, joint_count):
    """[A,J,4,4]: attribute a translates the joints of subtrees[a] (a bone length moves its subtree) along
    +x (∂G/∂ℓ = e_x in the last column)."""
    dg = np.zeros((len(subtrees), joint_count, 4, 4))
    for a, joints in enumerate(subtrees):
        dg[a, joints, 0, 3] = 1.0
    return dg


@pytest.mark.parametrize("names", [["length.arm.upper", "length.arm.lower"], ["length.arm", "length.shoulder"]],
                         ids=["one family", "a pair of families"])
def test_two_lengths_that_close_one_edge_together_are_capped_together(names):
    # Both attributes move the part right of x = 3: alone each closes the unit edge 2–3 at −1 (inside their
    # ranges of ±0.7 with the margin), together at −0.5 each.
    meshes = two_part_strip([3.0])
    dg = translation_derivatives([[1], [1]], 2)
    lo, hi, caps = ranges.combined_fold_free_ranges(dg, np.zeros(2, dtype=bool), names, meshes,
                                                    np.array([-0.7, -0.7]), np.array([0.7, 0.7]))
    # t* = 1/1.4 for both at −0.7; capped to 0.8·t*·(−0.7) = −0.4 each; the maxima only stretch the edge.
    assert lo == pytest.approx([-0.4, -0.4], abs=1e-4)
    assert list(hi) == [0.7, 0.7]
    assert len(caps) == 1 and caps[0][1] == names
    vertices, quads, _, _ = meshes[0]
    field = np.zeros_like(vertices)
    field[vertices[:, 0] >= 3, 0] = 1.0
    assert brute_force_bounds(vertices, quads, field)[0] < lo.sum() / 0.8 + 1e-3  # fold-free with the margin


def test_lengths_acting_on_different_edges_are_left_alone():
    # A chain of three parts: one length moves everything right of x = 2 (joints 1 and 2), the other the
    # part right of x = 4 (joint 2): they close different edges and share no transition quad, so neither a
    # pair nor (different families) a family edit caps them.
    meshes = two_part_strip([2.0, 4.0])
    dg = translation_derivatives([[1, 2], [2]], 3)
    lo, hi, caps = ranges.combined_fold_free_ranges(dg, np.zeros(2, dtype=bool), ["length.arm", "length.leg"],
                                                    meshes, np.array([-0.7, -0.7]), np.array([0.7, 0.7]))
    assert caps == []
    assert list(lo) == [-0.7, -0.7] and list(hi) == [0.7, 0.7]
