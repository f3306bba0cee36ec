"""The card's regularised fits (tools/atlas_build/evaluation.py) on a small synthetic leg: one
chain hip-knee-ankle-toe, a surface basis whose first component stretches the leg, and one
skeleton component that lengthens shin and foot. No model files needed."""
from types import SimpleNamespace

import numpy as np

from tools.atlas_build import evaluation as ev
from tools.atlas_build.kinematics import Rig

NAMES = ["root", "upperleg01.L", "lowerleg01.L", "foot.L"]
PARENTS = np.array([-1, 0, 1, 2])


def leg():
    """(model, rig, dense skin weights [V,J]) of the synthetic leg."""
    rig = Rig(PARENTS, np.zeros((4, 3)), np.array([[0, 1.0, 0], [0, 0, 0], [0, -0.5, 0], [0, -0.5, 0]]),
              np.array([2, 3]), np.array([False, False]), np.array([0, 1, 2]), np.array([2, 3]),
              np.array([[0, -1.0, 0], [0, -1.0, 0]]))
    y = np.repeat(np.linspace(1.0, -0.1, 23), 8)
    angle = np.tile(np.linspace(0, 2 * np.pi, 8, endpoint=False), 23)
    vertices = np.stack([0.06 * np.cos(angle), y, 0.06 * np.sin(angle)], axis=1)
    # weights blend over 10 cm about the knee (y = 0.5) and the ankle (y = 0)
    knee, ankle = np.clip((0.55 - y) / 0.1, 0, 1), np.clip((0.05 - y) / 0.1, 0, 1)
    skin = np.stack([np.zeros_like(y), 1 - knee, knee - ankle, ankle], axis=1)
    down = np.zeros_like(vertices)
    down[:, 1] = 0.01 * (y - 1.0)  # 1 cm per σ at the ankle: stretching mimics a longer leg
    radial = vertices * [1, 0, 1] / 0.06 * 0.005
    wave = np.zeros_like(vertices)
    wave[:, 0] = 0.004 * np.sin(6 * y)
    model = SimpleNamespace(t={"template.vertices": vertices, "shape.basis": np.stack([down, radial, wave]),
                               "skeleton.basis": np.array([[0.03, 0.02]])})
    return model, rig, skin


def body(model, rig, skin, surface, skeleton, rotations):
    """Vertices [V,3] of the full leg model at the given coefficients (rotations [3 posed, 3])."""
    full = ev.OursModel(model, rig, len(surface), len(skeleton), ev.pose_joints(NAMES, PARENTS))
    return ev.evaluate(full, skin, np.concatenate([surface, skeleton, np.ravel(rotations), np.zeros(3)]))


def test_a_linear_fit_with_the_prior_is_the_ridge_solution():
    """With no joint free the model is linear in (β^s, τ), so E's minimiser has a closed form;
    this pins the prior's scale (λ per mm² of mean squared vertex distance)."""
    model, rig, skin = leg()
    target = body(model, rig, skin, np.array([0.7, -1.2, 0.4]), np.array([1.5]), np.zeros((3, 3)))
    fit_vertices = np.arange(0, len(target), 2)
    surface_only = ev.OursModel(model, rig, 3, 0, np.array([], dtype=int))
    for weight in (0.0, 0.3, 5.0):
        p, _ = ev.fit(surface_only, skin, target, fit_vertices, ev.Prior(surface=weight))
        basis = model.t["shape.basis"][:, fit_vertices].reshape(3, -1).T
        design = np.concatenate([basis, np.tile(np.eye(3), (len(fit_vertices), 1))], axis=1)
        ridge = np.diag([weight] * 3 + [0.0] * 3) * len(fit_vertices) * 1e-6
        rhs = (target - model.t["template.vertices"])[fit_vertices].reshape(-1)
        expected = np.linalg.solve(design.T @ design + ridge, design.T @ rhs)
        # Measured 2.1e-10, 4.4e-14 and 1.3e-8 σ: Levenberg-Marquardt's 8 steps, slowest along
        # the stretch component, which is nearly a vertical translation.
        assert np.abs(p - expected).max() < 1e-7


def test_an_unregularised_fit_recovers_the_coefficients_of_a_model_body():
    model, rig, skin = leg()
    truth = (np.array([0.7, -1.2, 0.4]), np.array([1.5]), np.array([[0, 0, 0], [0.2, 0, 0.1], [-0.4, 0, 0]]))
    target = body(model, rig, skin, *truth)
    full = ev.OursModel(model, rig, 3, 1, ev.pose_joints(NAMES, PARENTS))
    p, fitted = ev.fit(full, skin, target, np.arange(len(target)))
    surface, skeleton, _ = full.split(p)
    expected = np.concatenate([truth[0], truth[1], truth[2].ravel(), np.zeros(3)])
    # Root and hip share a centre, so only their product rotation is determined: compare the
    # world matrices from the hip down, not the angles.
    # Measured 4.3e-15 σ, 3.1e-15 σ, 1.1e-16 and 5.6e-17 m.
    assert np.abs(surface - truth[0]).max() < 1e-12 and np.abs(skeleton - truth[1]).max() < 1e-12
    assert np.abs(full.world(p[None])[:, 1:] - full.world(expected[None])[:, 1:]).max() < 1e-12
    assert np.abs(fitted - target).max() < 1e-12


def test_the_surface_prior_stops_a_surface_only_fit_from_mimicking_stature():
    """A leg 10 cm longer in bone only: the surface-only fit stretches soft tissue to follow it
    unless the prior prices the σ it spends."""
    model, rig, skin = leg()
    target = body(model, rig, skin, np.zeros(3), np.array([2.0]), np.zeros((3, 3)))
    surface_only = ev.OursModel(model, rig, 3, 0, ev.pose_joints(NAMES, PARENTS))
    fit_vertices = np.arange(len(target))
    used = []
    for weight in (0.0, 1.0, 10.0, 100.0):
        p, _ = ev.fit(surface_only, skin, target, fit_vertices, ev.Prior(surface=weight))
        used.append(ev.latent_extremes(surface_only, p, NAMES)["surface"])
    # Measured 9.78, 8.97, 5.12 and 0.97 σ: unregularised, the stretch component is spent far
    # out in its tail; the prior shrinks it monotonically.
    assert used[0] > 9.0
    assert all(b < a for a, b in zip(used, used[1:]))
    assert used[3] < 1.5


def test_the_pose_prior_shrinks_a_rotation_towards_the_rest_pose():
    model, rig, skin = leg()
    knee = np.array([[0, 0, 0], [0, 0, 0], [-0.6, 0, 0]])
    target = body(model, rig, skin, np.zeros(3), np.zeros(1), knee)
    surface_only = ev.OursModel(model, rig, 3, 0, ev.pose_joints(NAMES, PARENTS))
    angles = []
    for weight in (0.0, 1e2, 1e3):
        p, _ = ev.fit(surface_only, skin, target, np.arange(len(target)), ev.Prior(pose=weight))
        angles.append(ev.latent_extremes(surface_only, p, NAMES)["rotation"])
    # Measured 34.377° (the true 0.6 rad), then 33.93° and 30.36°.
    assert abs(angles[0] - np.degrees(0.6)) < 1e-4
    assert angles[2] < angles[1] < angles[0]


def test_joint_error_is_zero_for_the_generating_skeleton():
    model, rig, skin = leg()
    full = ev.OursModel(model, rig, 3, 1, ev.pose_joints(NAMES, PARENTS))
    p = np.zeros(full.size())
    p[3] = 2.0
    joints = full.world(p[None])[0, :, :3, 3]
    assert ev.joint_error_mm(full, p, joints, np.ones(4)) == 0.0
    # The template's knee is 6 cm above the longer leg's, its ankle 10 cm: (0 + 0 + 60 + 100) / 4 mm.
    assert abs(ev.joint_error_mm(full, np.zeros(full.size()), joints, np.ones(4)) - 40.0) < 1e-9


def test_the_weight_search_reuses_a_fit_only_where_the_fit_cannot_differ(monkeypatch):
    """select_prior runs each row's fit once per value of its own free latents' weights; every
    recorded fit must equal a fit run afresh with the row's whole prior, and the chosen weights
    are the row of the smallest score."""
    from tools import evaluate

    model, rig, skin = leg()
    model.meta, model.joint_names = {"shapeComponents": 3, "skeletonComponents": 1}, NAMES
    monkeypatch.setattr(evaluate, "GRID", (0.0, 10.0))
    posed = ev.pose_joints(NAMES, PARENTS)
    bodies = []
    for skeleton, knee in ((1.0, -0.3), (-0.5, 0.2)):
        target = body(model, rig, skin, np.array([0.5, 0.8, -0.3]), np.array([skeleton]), [[0, 0, 0], [0, 0, 0], [knee, 0, 0]])
        full = ev.OursModel(model, rig, 3, 1, posed)
        p = np.zeros(full.size())
        p[3] = skeleton
        bodies.append((target, full.world(p[None])[0, :, :3, 3]))
    sigma = np.full((len(posed), 3), 0.5)
    fit_vertices, weights = np.arange(0, len(bodies[0][0]), 3), np.ones(4)
    selection = evaluate.select_prior(model, rig, skin, bodies, posed, fit_vertices, sigma, weights)
    assert len(selection["rows"]) == 8
    for row in selection["rows"]:
        prior = ev.Prior(row["surface"], row["skeleton"], row["pose"], sigma)
        for name, (s, k) in evaluate.configurations(model).items():
            fresh = evaluate.fit_report(ev.OursModel(model, rig, s, k, posed), skin, bodies, fit_vertices, prior, weights, NAMES)
            assert fresh == row["fits"][name]
    best = min(selection["rows"], key=lambda r: r["criterion"])
    assert selection["chosen"] == {k: best[k] for k in ("surface", "skeleton", "pose")}
