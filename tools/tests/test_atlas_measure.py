"""The measurement reference (tools/atlas_measure) on shapes with known answers: the torso loop and its
hull perimeter of a cylinder, a concave section, a plane through a ring of vertices."""
import numpy as np
import pytest

from tools.atlas_measure import reference as r


def prism(outline, height=1.0, rings=5):
    """Vertices [V,3] and quads [F,4] of the outline [n,2] (x, z) swept along y, capped by fans."""
    outline = np.asarray(outline, dtype=float)
    n = len(outline)
    ys = np.linspace(0, height, rings)
    x = np.array([[p[0], y, p[1]] for y in ys for p in outline])
    centre = outline.mean(0)
    x = np.vstack([x, [centre[0], 0, centre[1]], [centre[0], height, centre[1]]])
    quads = [[k * n + i, k * n + (i + 1) % n, (k + 1) * n + (i + 1) % n, (k + 1) * n + i]
             for k in range(rings - 1) for i in range(n)]
    bottom = rings * n
    quads += [[(i + 1) % n, i, bottom, bottom] for i in range(n)]
    quads += [[(rings - 1) * n + i, (rings - 1) * n + (i + 1) % n, bottom + 1, bottom + 1] for i in range(n)]
    return x, np.array(quads)


def circle(radius, n, cx=0.0):
    a = 2 * np.pi * np.arange(n) / n
    return np.stack([cx + radius * np.cos(a), radius * np.sin(a)], 1)


def test_a_cylinder_section_is_one_loop_whose_hull_is_the_inscribed_polygon():
    x, quads = prism(circle(0.15, 64))
    loops = r.section_loops(x, r.triangles(quads), 0.4)
    assert len(loops) == 1
    perimeter = r.hull_perimeter(loops[0])
    assert perimeter == pytest.approx(2 * 64 * 0.15 * np.sin(np.pi / 64), abs=1e-12)
    assert 0 < 2 * np.pi * 0.15 - perimeter < np.pi**3 * 0.15 / (3 * 64**2) + 1e-12


def test_a_plane_through_a_ring_of_vertices_still_cuts_one_closed_loop():
    x, quads = prism([[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]])
    loops = r.section_loops(x, r.triangles(quads), 0.5)
    assert len(loops) == 1 and r.hull_perimeter(loops[0]) == pytest.approx(1.2, abs=1e-12)


def test_the_hull_bridges_a_concave_section_and_the_even_odd_rule_picks_the_loop():
    x, quads = prism([[0, 0], [0.3, 0], [0.3, 0.1], [0.1, 0.1], [0.1, 0.3], [0, 0.3]])
    arm, arm_quads = prism(circle(0.04, 24, cx=0.6))
    both = np.vstack([x, arm])
    tris = r.triangles(np.vstack([quads, arm_quads + len(x)]))
    loops = r.section_loops(both, tris, 0.3)
    assert len(loops) == 2
    holding = [loop for loop in loops if r.inside(loop, np.array([0.05, 0.05]))]
    assert len(holding) == 1
    assert r.hull_perimeter(holding[0]) == pytest.approx(0.8 + np.hypot(0.2, 0.2), abs=1e-12)
    assert not any(r.inside(loop, np.array([0.2, 0.2])) for loop in loops)
