"""Pose correctives that stay on their side (issue 11 item 3; docs/training.md, "Symmetry"): the tying of
tools/atlas_learn/symmetry.py and the side rules of masks.py on a tiny synthetic rig, the side rule on
the committed model's masks, and the shipped model's midline measurement (atlas_check 4) over the whole
limit box of every lateral joint. Bounds are ~10x the measured difference; where that is exactly 0, 0."""
import numpy as np
import pytest

from tools.atlas_check import midline
from tools.atlas_learn import correctives as corr
from tools.atlas_learn import dqs, masks, retarget
from tools.atlas_learn.fixtures import reference_mlp
from tools.atlas_learn.nn import pose_features
from tools.atlas_learn.symmetry import tie, tied_export

BODY = 13380
# A spine with two clavicles and two arms; vertices mirror in pairs about x = 0, and two on it.
NAMES = ["root", "spine", "clavicle.L", "clavicle.R", "arm.L", "arm.R"]
PARENTS = np.array([-1, 0, 1, 1, 2, 3])
JOINT_MIRROR = np.array([0, 1, 3, 2, 5, 4])
X = np.array([0.3, 0.15, 0.06, 0.005, 0.0, -0.005, -0.06, -0.15, -0.3, 0.0])
VERTEX_MIRROR = np.array([8, 7, 6, 5, 4, 3, 2, 1, 0, 9])
JOINT_X = np.array([0.0, 0.0, 0.1, -0.1, 0.25, -0.25])


def _tied(rng, hidden=4, output=3):
    """(tensors, units, apps, params) of random trained-like parameters on the synthetic rig."""
    groups = masks.groups(NAMES, PARENTS, JOINT_MIRROR)
    vertices = np.stack([X, np.arange(len(X)) * 0.1, np.zeros(len(X))], axis=1)
    mk = []
    for j, _ in groups:
        side = masks.own_side(vertices, np.sign(JOINT_X[j]))
        verts = np.flatnonzero(side & (np.abs(X) <= 0.2 if j == 1 else side))
        mk.append((verts, rng.uniform(0.1, 1.0, len(verts))))
    units, apps, unit_of = tie(groups, mk, JOINT_MIRROR, VERTEX_MIRROR)
    params = corr.init_params(units, hidden, output, False, rng)
    for p in params:
        p["P"] = rng.normal(size=p["P"].shape)
        p["a"][0] = -0.2  # a dead mask entry: not shipped
    return tied_export(params, units, unit_of, groups, hidden, output, JOINT_MIRROR, VERTEX_MIRROR), units, apps, params


def _offsets(t, theta):
    """[V,3] offsets of the shipped tensors at one pose [J,3], as every evaluator computes them."""
    h = reference_mlp(t, pose_features(theta)[None])[0]
    out = np.zeros((len(X), 3))
    for g in range(len(t["poseCorrectives.b1"])):
        s, e = t["poseCorrectives.groupVertexStart"][g:g + 2]
        np.add.at(out, t["poseCorrectives.groupVertices"][s:e], t["poseCorrectives.P"][s:e] @ h[g])
    return out


def test_midline_groups_take_no_lateral_inputs_and_lateral_masks_stay_on_their_side():
    groups = dict(masks.groups(NAMES, PARENTS, JOINT_MIRROR))
    assert groups[1] == [1] and groups[2] == [2, 1, 4] and groups[5] == [5, 3]
    vertices = np.stack([X, np.zeros_like(X), np.zeros_like(X)], axis=1)
    assert masks.own_side(vertices, 1.0).tolist() == (X > -masks.MIDLINE_BAND).tolist()
    assert masks.own_side(vertices, -1.0).tolist() == (X < masks.MIDLINE_BAND).tolist()
    assert masks.own_side(vertices, 0.0).all()
    dom = np.array([2, 2, 1, 1, 1, 1, 1, 3, 3, 1])
    assert [masks.joint_side(vertices, dom, j, JOINT_MIRROR[j] != j) for j in (1, 2, 3)] == [0, 1, -1]


def test_tied_export_is_exactly_mirror_symmetric_and_equals_the_training_form():
    rng = np.random.default_rng(7)
    t, _, apps, params = _tied(rng)
    assert t["poseCorrectives.b1"].shape == (5, 8) and t["poseCorrectives.w2"].shape == (5, 6, 8)
    theta = rng.normal(0, 0.5, (len(NAMES), 3))
    a = _offsets(t, theta)
    b = _offsets(t, retarget.mirror_poses(theta[None], JOINT_MIRROR)[0])
    trained = corr.predict(params, apps, pose_features(theta)[None], len(X))[0] / corr.MM
    # Measured 1.1e-3 m, 1.1e-19 m, and 6.7e-11 m (the shipped tensors are float32).
    assert np.abs(a).max() > 1e-4
    assert np.abs(b[VERTEX_MIRROR] * [-1, 1, 1] - a).max() < 1e-18
    assert np.abs(trained - a).max() < 1e-9


def test_a_lateral_joint_moves_nothing_beyond_the_band_on_the_other_side():
    rng = np.random.default_rng(8)
    t, *_ = _tied(rng)
    far_right, far_left = X < -masks.MIDLINE_BAND, X > masks.MIDLINE_BAND
    rest = _offsets(t, np.zeros((len(NAMES), 3)))  # float32 b2 = −W2 relu(b1): 3e-12 m, not 0
    for joint, far in ((2, far_right), (4, far_right), (3, far_left), (5, far_left)):
        for _ in range(5):
            theta = np.zeros((len(NAMES), 3))
            theta[joint] = rng.uniform(-1.5, 1.5, 3)
            offsets = _offsets(t, theta)
            # Exactly the rest pose's there by construction (no mask entry of the joint's groups, and no
            # midline group sees it); measured up to 2.9e-3 m of change on the joint's own side.
            assert np.array_equal(offsets[far], rest[far])
            assert np.linalg.norm(offsets - rest, axis=1)[~far].max() > 1e-5
    theta = np.zeros((len(NAMES), 3))
    theta[1] = [0.3, 0.4, -0.2]  # the spine still moves both sides
    assert np.linalg.norm(_offsets(t, theta)[far_right], axis=1).max() > 1e-5


def test_tied_gradients_match_finite_differences():
    rng = np.random.default_rng(9)
    _, units, apps, params = _tied(rng)
    for p in params:
        for k in p:
            p[k] += rng.normal(0, 0.3, p[k].shape)
    feats, targets = rng.normal(size=(4, len(NAMES), 6)), rng.normal(size=(4, len(X), 3))
    _, _, grads = corr.loss_and_grads(params, apps, feats, targets, 0.1)
    for p, g in zip(params, grads):
        worst = 0.0
        for key, value in p.items():
            for i in rng.choice(value.size, min(4, value.size), replace=False):
                old = value.flat[i]
                value.flat[i] = old + 1e-6
                up = corr.loss_and_grads(params, apps, feats, targets, 0.1)[0]
                value.flat[i] = old - 1e-6
                down = corr.loss_and_grads(params, apps, feats, targets, 0.1)[0]
                value.flat[i] = old
                num = (up - down) / 2e-6
                worst = max(worst, abs(num - g[key].flat[i]) / (abs(num) + 1e-6))
        # Measured 4.6e-8 (central differences, step 1e-6).
        assert worst < 5e-7


def test_committed_model_masks_stay_on_their_side(model):
    names, parents = model.joint_names, model.parents
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    groups = masks.groups(names, parents, mirror)
    world = dqs.rest_world(model)
    body = model.t["template.vertices"][:BODY]
    mk = masks.initial_masks(body, model.t["mesh.faces"][:13378].astype(np.int64),
                             model.t["skin.indices"][:BODY].astype(np.int64), model.t["skin.weights"][:BODY],
                             world[:, :3, 3], groups, mirror)
    dom = masks.dominant_joint(model.t["skin.indices"][:BODY].astype(np.int64), model.t["skin.weights"][:BODY])
    for (j, nb), (verts, _) in zip(groups, mk):
        side = masks.joint_side(body, dom, j, mirror[j] != j)
        assert side == midline.side_of(names[j]), names[j]
        if mirror[j] == j:
            assert all(mirror[b] == b for b in nb)
        else:
            assert np.all(body[verts, 0] * side > -masks.MIDLINE_BAND)


def test_shipped_correctives_stay_on_their_side_over_the_limits(model):
    """atlas_check's measurement 4 on a 3³ grid, the axis extremes and 4 inner points of every lateral joint's
    limits (the card's figure uses the 4³ grid and 16 points): goal ≤ 1 mm beyond 5 cm."""
    config = model.meta.get("provenance", {}).get("learned", {}).get("config", {})
    result = midline.measure_midline(model, interior=4, grid=3)
    worst = result["joints"][result["worst"]]["maxMm"]
    if config.get("symmetry") != "tied":
        pytest.xfail(f"the committed model predates tied correctives (worst {result['worst']}: {worst:.1f} mm); "
                     "rebuild with python -m tools.atlas_learn")
    assert worst <= 1.0, result["worst"]
