"""The landmark hold of the surface-off-the-skeleton build (tools/atlas_build/landmarks.py), on the
committed model's template and skeleton (no wheel, no rebuild). Bounds are ~10x the largest figure measured."""
import numpy as np
import pytest

from tools.atlas_build import decouple as dc
from tools.atlas_build import landmarks as lm
from tools.atlas_build.kinematics import rest_world, rig_from_model
from tools.atlas_check import measures

BODY = 13380


@pytest.fixture(scope="module")
def setup(model):
    t = model.t
    rig = rig_from_model(model)
    template = t["template.vertices"]
    mirror = t["mesh.mirror"].astype(np.int64)
    names = model.joint_names
    world = rest_world(rig)
    shoulders = world[[names.index("upperarm01.L"), names.index("upperarm01.R")], :3, 3]
    idx, w = t["skin.indices"].astype(np.int64), t["skin.weights"]
    dominant = idx[np.arange(len(idx)), np.argmax(w, axis=1)]
    tips = [lm.fingertip_vertex(template, dominant, names.index(f"finger3-3.{s}"), world[names.index(f"wrist.{s}"), :3, 3], BODY)
            for s in "LR"]
    held = lm.landmark_coordinates(template, mirror, BODY, shoulders, tips)
    span = dc.skeleton_span(rig, t["skin.indices"], t["skin.weights"], template, BODY, t["mesh.faces"])
    return template, held, span, lm.LandmarkHold.of(template, held, BODY, span)


def test_landmarks_are_those_the_check_measures(model, setup):
    # Same anatomical definitions, implemented twice (the check must not measure the build with its own code).
    template, held, _, _ = setup
    marks = measures.landmarks(model)
    points = [v for v, axis in held if axis == 0]
    acromions, tips = sorted(points[:2]), points[2:]
    assert acromions == sorted(marks["acromion"])
    # The check's fingertip is the middle_finger_tip keypoint's vertex: the same one, or a neighbour
    # (measured: the same vertex on each side).
    check_tips = measures.fingertips(model)
    for v, side in zip(tips, (".L", ".R")):
        assert np.linalg.norm(template[v] - template[check_tips[side]]) < 0.005
    crotch = {v for v, axis in held if axis == 1 and v not in points}
    lowest = marks["midline"][np.argmin(template[marks["midline"], 1])]
    assert lowest in crotch


def test_hold_zeroes_the_landmarks_and_stays_off_the_span(setup):
    template, held, span, hold = setup
    rng = np.random.default_rng(5)
    residual = span.remove(rng.normal(0.0, 0.005, (4, template.size)))
    kept = hold.remove(residual)
    # Measured 6.6e-16 m against residual coordinates of ~5 mm (3.5e-17 m when the span's removal was
    # orthogonal, before the smooth removal's (UᵀAU)⁻¹): the held coordinates are brought to 0.
    assert np.abs(kept[:, hold.index]).max() < 7e-15
    inside, total = span.energy(kept)
    # Measured 2.0e-29 of the energy (rounding of the smooth removal's (UᵀAU)⁻¹; 6.5e-33 when the removal was
    # orthogonal): the bumps were made orthogonal to the span, so the result stays off it.
    assert inside < 2e-28 * total


def test_hold_changes_little_far_from_the_landmarks(setup):
    # A smooth, local correction: far from every landmark only the bumps' (small) in-span part moves vertices.
    template, held, span, hold = setup
    rng = np.random.default_rng(6)
    residual = span.remove(rng.normal(0.0, 0.005, (4, template.size)))
    change = np.linalg.norm((hold.remove(residual) - residual).reshape(4, -1, 3), axis=2)
    centres = template[[v for v, _ in held]]
    far = np.min(np.linalg.norm(template[:BODY, None] - centres[None], axis=2), axis=1) > lm.RADIUS
    near_largest = change[:, :BODY][:, ~far].max()
    # Measured: the largest change farther than RADIUS from every landmark is 2.4 % of the largest near one.
    assert change[:, :BODY][:, far].max() < 0.25 * near_largest


def test_wendland_is_one_at_the_centre_and_zero_past_the_radius():
    assert lm.wendland(0.0) == 1.0
    assert lm.wendland(1.0) == 0.0 and lm.wendland(2.5) == 0.0
    r = np.linspace(0.0, 1.0, 101)
    assert np.all(np.diff(lm.wendland(r)) <= 0.0)
