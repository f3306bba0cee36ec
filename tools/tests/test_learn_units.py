"""Unit tests of the learned-parts pipeline's stages (tools/atlas_learn) on small synthetic data and
on the committed model's skeleton: analytic gradients, DQS targets, registrations, retargeting, limits.
Bounds are ~10x the largest difference measured; where that is 0, a few float64 steps."""
import numpy as np
import pytest

from tools.atlas_learn import cmu, dqs, hands, limits, masks, prior, retarget
from tools.atlas_learn import correctives as corr
from tools.atlas_learn.nn import matrices_from_6d, pose_features
from tools.atlas_build.rotations import euler_xyz_to_matrix
from tools.tests.conftest import CMU_DIR, require

BODY = 13380


def _numeric_check(loss, params, grads, rng, per_key=4):
    """Largest relative difference between analytic and central-difference gradients."""
    worst = 0.0
    for key, value in params.items():
        for i in rng.choice(value.size, min(per_key, value.size), replace=False):
            old = value.flat[i]
            value.flat[i] = old + 1e-6
            up = loss()
            value.flat[i] = old - 1e-6
            down = loss()
            value.flat[i] = old
            num = (up - down) / 2e-6
            worst = max(worst, abs(num - grads[key].flat[i]) / (abs(num) + 1e-6))
    return worst


@pytest.mark.parametrize("linear", [False, True])
def test_corrective_gradients_match_finite_differences(linear):
    rng = np.random.default_rng(0)
    groups = [(0, [0, 1]), (1, [1, 2])]
    mk = [(np.array([0, 2, 3]), np.array([0.9, 0.5, 0.2])), (np.array([1, 2]), np.array([0.7, 0.6]))]
    feats, targets = rng.normal(size=(5, 3, 6)), rng.normal(size=(5, 4, 3))
    units, apps = corr.untied(groups, mk)
    params = corr.init_params(units, 4, 3, linear, rng)
    for p in params:
        for k in p:
            p[k] += rng.normal(0, 0.3, p[k].shape)
    _, _, grads = corr.loss_and_grads(params, apps, feats, targets, 0.1)
    for g, p in enumerate(params):
        err = _numeric_check(lambda: corr.loss_and_grads(params, apps, feats, targets, 0.1)[0], p, grads[g], rng)
        # Measured 6.5e-8 (central differences, step 1e-6).
        assert err < 6e-7


def test_vae_gradients_match_finite_differences(monkeypatch):
    monkeypatch.setattr(prior, "WIDTH", 8)
    monkeypatch.setattr(prior, "LATENT", 3)
    rng = np.random.default_rng(1)
    p = prior.init(rng, 5)
    for k in p:
        p[k] += rng.normal(0, 0.2, p[k].shape)
    x, eps = rng.normal(size=(4, 5)), rng.normal(size=(4, 3))
    _, _, grads = prior.loss_and_grads(p, x, eps, 0.3)
    # Measured 1.2e-7.
    assert _numeric_check(lambda: prior.loss_and_grads(p, x, eps, 0.3)[0], p, grads, rng) < 1e-6


def test_exported_corrective_is_zero_at_rest_and_outside_its_mask():
    rng = np.random.default_rng(2)
    groups = [(0, [0, 1]), (2, [2])]
    mk = [(np.array([3, 5]), np.array([0.8, 0.4])), (np.array([1, 5, 6]), np.array([0.6, 0.5, 0.1]))]
    units, apps = corr.untied(groups, mk)
    params = corr.init_params(units, 4, 3, False, rng)
    for p in params:
        p["P"] = rng.normal(size=p["P"].shape)
    params[1]["a"][2] = -0.3  # a dead mask entry: not stored, receives nothing
    t = corr.export(params, groups, mk, 4, 3)
    assert t["poseCorrectives.groupVertices"].tolist() == [3, 5, 1, 5]
    assert t["poseCorrectives.P"].shape == (4, 3, 3)
    feats = rng.normal(size=(1, 3, 6))
    from tools.atlas_learn.fixtures import reference_mlp
    h = reference_mlp(t, feats)[0]
    offsets = np.zeros((8, 3))
    for g in range(2):
        s, e = t["poseCorrectives.groupVertexStart"][g:g + 2]
        np.add.at(offsets, t["poseCorrectives.groupVertices"][s:e], t["poseCorrectives.P"][s:e] @ h[g])
    want = corr.predict(params, apps, feats, 8)[0] / corr.MM
    # Measured 2.9e-10 m and 4.3e-9 (the exported tensors are float32).
    assert np.abs(offsets - want).max() < 3e-9
    assert np.all(offsets[[0, 2, 4, 6, 7]] == 0)
    assert np.abs(reference_mlp(t, np.zeros((1, 3, 6)))).max() < 4e-8


def test_dqs_equals_lbs_for_rigid_vertices_and_targets_round_trip(model):
    rng = np.random.default_rng(3)
    theta = rng.normal(0, 0.3, (len(model.parents), 3))
    rest = dqs.rest_world(model)
    g = dqs.skinning_transforms(model, rest, theta)
    x = model.t["template.vertices"][:BODY]
    idx, w = model.t["skin.indices"][:BODY].astype(np.int64), model.t["skin.weights"][:BODY]
    a, b = dqs.blended_linear(idx, w, g)
    target = dqs.dqs(x, idx, w, g)
    rigid = w[:, 0] > 0.99999
    # Measured 3.3e-15 m, 2.2e-16 m and 3.2e-8 m (the last: float32 skin weights at the rest pose).
    assert np.abs(target - (np.einsum("vab,vb->va", a, x) + b))[rigid].max() < 3e-14
    delta = dqs.rest_offsets(a, b, x, target)
    assert np.abs(np.einsum("vab,vb->va", a, x + delta) + b - target).max() < 2e-15
    assert np.abs(dqs.dqs_targets(model, np.zeros((1,) + theta.shape), BODY)).max() < 3e-7


def test_registered_meshes_give_the_same_targets_as_dqs(model, tmp_path):
    rng = np.random.default_rng(4)
    poses = rng.normal(0, 0.2, (2, len(model.parents), 3))
    rest = dqs.rest_world(model)
    x = model.t["template.vertices"]
    idx, w = model.t["skin.indices"].astype(np.int64), model.t["skin.weights"]
    verts = np.stack([dqs.dqs(x, idx, w, dqs.skinning_transforms(model, rest, t)) for t in poses])
    np.savez(tmp_path / "reg.npz", poses=poses, vertices=verts)
    got_poses, got = dqs.registration_targets(model, tmp_path / "reg.npz", BODY)
    assert np.array_equal(got_poses, poses)
    # Measured 0: the same float64 steps; 1e-15 m allows another order.
    assert np.abs(got - dqs.dqs_targets(model, poses, BODY)).max() < 1e-15
    np.savez(tmp_path / "bad.npz", poses=poses[:, :5], vertices=verts)
    with pytest.raises(ValueError, match="poses must be"):
        dqs.registration_targets(model, tmp_path / "bad.npz", BODY)


def test_limits_are_ordered_mirrored_and_leave_the_root_free(model):
    world = dqs.rest_world(model)
    names, mirror = model.joint_names, np.array([j["mirror"] for j in model.meta["joints"]])
    lower, upper = limits.joint_limits(world, names, model.parents, mirror)
    assert np.all(lower <= upper)
    # Measured 0 for all four: the limits are the table's angles, mirrored by negation.
    assert np.all(lower[0] == -np.pi) and np.all(upper[0] == np.pi)
    right = [j for j, n in enumerate(names) if n.endswith(".R")]
    assert np.abs(lower[right, 0] - lower[mirror[right], 0]).max() < 1e-15
    assert np.abs(lower[right, 1:] + upper[mirror[right], 1:]).max() < 1e-15
    elbow = names.index("lowerarm01.L")
    order, signs = limits.axis_signs(elbow, limits.TABLE["lowerarm01.L"], world, names, model.parents)
    assert upper[elbow, order[0]] * signs[0] == pytest.approx(np.radians(110), rel=0, abs=1e-15)


def test_retargeting_matches_cmu_bone_directions(model):
    data = CMU_DIR / "subjects" / "02"
    require((data / "02.asf").exists() and (data / "02_01.amc").exists(),
            f"CMU clips not present: {data} needs 02.asf and 02_01.amc. Provide the CMU Graphics Lab mocap "
            f"clips (ASF/AMC, mocap.cs.cmu.edu) as {CMU_DIR}/subjects/NN/: shared/ beside the repository, "
            "which CI copies next to its clone")
    sk = cmu.read_asf(data / "02.asf")
    motion = cmu.read_amc(data / "02_01.amc", sk, 40)
    world = dqs.rest_world(model)
    names = model.joint_names
    hinges = retarget.hinge_axes(world, names, model.parents, limits)
    theta = retarget.retarget(sk, motion, names, model.parents, world[:, :3, :3],
                              euler_xyz_to_matrix(model.t["skeleton.restRotations"]), hinges)
    cmu_world = cmu.world_rotations(sk, motion)
    from tools.atlas_ref import forward as fw
    for f in range(len(theta)):
        p = fw.identity_params(model)
        p["rotations"] = theta[f]
        posed = fw.forward(model, p)["world"]
        for joint, bone in (("lowerarm01.L", "lradius"), ("lowerleg01.R", "rtibia"), ("upperarm01.R", "rhumerus")):
            want = cmu_world[bone][f] @ sk.bones[bone].direction
            # Measured 3.1e-7 (a hinge joint's direction is the closest its axis allows).
            assert np.abs(posed[names.index(joint), :3, 1] - want).max() < 1e-6


def test_mirroring_twice_is_the_identity_and_mirrors_the_mesh(model):
    from tools.atlas_ref.io import Model
    model = Model(model.meta, {k: v for k, v in model.t.items() if not k.startswith("poseCorrectives.")})
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    theta = np.random.default_rng(5).normal(0, 0.3, (1, len(mirror), 3))
    assert np.array_equal(retarget.mirror_poses(retarget.mirror_poses(theta, mirror), mirror), theta)
    from tools.atlas_ref import forward as fw
    p, q = fw.identity_params(model), fw.identity_params(model)
    p["rotations"], q["rotations"] = theta[0], retarget.mirror_poses(theta, mirror)[0]
    a, b = fw.forward(model, p)["vertices"], fw.forward(model, q)["vertices"]
    vm = model.t["mesh.mirror"].astype(np.int64)
    # Measured 5.6e-17 m.
    assert np.abs(a[vm] * [-1, 1, 1] - b).max() < 5e-16


def test_hand_set_is_inside_the_limits_and_its_pca_is_orthonormal(model):
    world = dqs.rest_world(model)
    names, mirror = model.joint_names, np.array([j["mirror"] for j in model.meta["joints"]])
    lower, upper = limits.joint_limits(world, names, model.parents, mirror)
    hs = hands.hand_pose_set(names, world, model.parents, lower, upper, 0)
    k = len(hands.KEY_POSES)
    assert len(hs) == (k + len(hands.BLENDS) * k * (k - 1) // 2) * (1 + hands.NOISE_COPIES)
    assert limits.inside(hs, lower, upper).all()
    mean, comp, std, ratio = hands.hand_pca(hs, hands.hand_joints(names), 8)
    # Measured 1.1e-15; eight components explain 98.4 % of the set (measured).
    assert np.abs(comp @ comp.T - np.eye(8)).max() < 1e-14 and np.all(np.diff(std) <= 0) and 0.9 < ratio <= 1


def test_masks_start_inside_the_segment_and_never_on_the_eyes(model):
    names, parents = model.joint_names, model.parents
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    groups = masks.groups(names, parents, mirror)
    assert [names[j] for j, _ in groups if names[j] in masks.EXCLUDED] == []
    world = dqs.rest_world(model)
    mk = masks.initial_masks(model.t["template.vertices"][:BODY], model.t["mesh.faces"][:13378].astype(np.int64),
                             model.t["skin.indices"][:BODY].astype(np.int64), model.t["skin.weights"][:BODY],
                             world[:, :3, 3], groups, mirror)
    dom = masks.dominant_joint(model.t["skin.indices"][:BODY].astype(np.int64), model.t["skin.weights"][:BODY])
    for (j, nb), (verts, value) in zip(groups, mk):
        assert np.all(np.isin(dom[verts], nb)) and np.all((value > 0) & (value <= 1))


def test_six_d_round_trip():
    theta = np.random.default_rng(6).uniform(-1.2, 1.2, (50, 3))
    # Measured 2.2e-16.
    assert np.abs(matrices_from_6d(pose_features(theta)) - euler_xyz_to_matrix(theta)).max() < 2e-15
