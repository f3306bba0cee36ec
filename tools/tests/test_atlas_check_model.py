"""tools/atlas_check's stages on the committed model, against answers known in closed form: the attribute
fields against the LBS derivative, the batched skinning against the reference, the T-pose, the sweep on
bases whose effect is known, and the group decomposition of the correctives. Bounds ~10x the measured
errors, which are quoted beside them."""
import numpy as np
import pytest

from tools.atlas_check import folds, measures, midline, span
from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import Model


def _attribute(model, name):
    return [a["name"] for a in model.meta["skeletalAttributes"]].index(name)


def _subtree(model, joint):
    inside = np.zeros(len(model.parents), dtype=bool)
    for j, parent in enumerate(model.parents):
        inside[j] = j == joint or (parent >= 0 and inside[parent])
    return inside


def _field(model, name, step=span.FIELD_STEP):
    delta = np.zeros(len(model.meta["skeletalAttributes"]))
    delta[_attribute(model, name)] = step
    return (span.rest_mesh(model, delta) - span.rest_mesh(model, -delta)) / (2 * step)


def _rest_world(model):
    world, _ = fw.joint_transforms(model, np.zeros(model.meta["skeletonComponents"]),
                                   np.zeros(len(model.meta["skeletalAttributes"])),
                                   np.zeros((len(model.parents), 3)), np.zeros(3))
    return world


def test_the_body_scale_field_is_ln2_times_the_offset_from_the_root(model):
    # Every G_j = T_0(σ) T_0(0)^-1 when only the root scales: x' = root + 2^σ (x − root).
    root = _rest_world(model)[0, :3, 3]
    x = model.t["template.vertices"]
    mass = model.t["skin.weights"].sum(axis=1, keepdims=True)
    # Measured 5.0e-10 (the central difference's ε² term); weights' float32 mass is in the expected value.
    assert np.abs(_field(model, "scale.body") - mass * np.log(2) * (x - root)).max() < 5e-9


@pytest.mark.parametrize("name", ["length.upperleg.L", "length.spine.chest", "length.index.metacarpal.R"])
def test_a_length_field_is_the_skin_mass_of_its_subtrees_along_its_entries(model, name):
    # Σ over the attribute's entries e: the skin mass on joint e's subtree times R_parent(e) d_e.
    a = _attribute(model, name)
    start = model.t["attributes.lengthStart"].astype(np.int64)
    expected = np.zeros_like(model.t["template.vertices"])
    for e in range(start[a], start[a + 1]):
        joint = int(model.t["attributes.lengthJoints"][e])
        direction = _rest_world(model)[model.parents[joint], :3, :3] @ model.t["attributes.lengthDirections"][e]
        inside = _subtree(model, joint)[model.t["skin.indices"].astype(np.int64)]
        expected += (model.t["skin.weights"] * inside).sum(axis=1, keepdims=True) * direction
    # Measured 6.4e-13 (lengths act linearly: rounding only).
    assert np.abs(_field(model, name) - expected).max() < 6e-12


def test_skin_batch_equals_the_reference_lbs(model):
    beta = np.random.default_rng(0).uniform(-2.5, 2.5, (3, model.meta["skeletonComponents"]))
    g = folds.skinning_for(model, beta, np.zeros((3, len(model.meta["skeletalAttributes"]))))
    t = model.t
    rest = t["template.vertices"]
    batch = folds.skin_batch(folds.skin_matrix(t["skin.indices"], t["skin.weights"], len(model.parents)), rest, g)
    for x, transforms in zip(batch, g):
        # Measured 3.3e-16 m.
        assert np.abs(x - fw.linear_blend_skinning(rest, t["skin.indices"], t["skin.weights"], transforms)).max() < 4e-15


def test_the_template_folds_nothing_and_its_levels_have_the_documented_size(model):
    by_name = folds.levels(model, ("base", "high"))
    lods = {lod["name"]: lod for lod in model.meta["lods"]}
    for name, level in by_name.items():
        assert level.rest.shape == (lods[name]["vertices"], 3) and len(level.quads) == lods[name]["faces"]
        identity = np.tile(np.eye(4), (1, len(model.parents), 1, 1))
        assert level.count(identity).tolist() == [[0, 0]]


def test_the_t_pose_puts_elbows_wrists_and_middle_fingertips_on_the_shoulder_line(model):
    pose = measures.t_pose(model)
    params = fw.identity_params(model)
    params["rotations"] = pose
    out = fw.forward(model, params)
    names = model.joint_names
    tips = measures.fingertips(model)
    for side, sign in ((".L", 1.0), (".R", -1.0)):
        shoulder = out["world"][names.index("upperarm01" + side)][:3, 3]
        for point in (out["world"][names.index("lowerarm01" + side)][:3, 3],
                      out["world"][names.index("wrist" + side)][:3, 3], out["vertices"][tips[side]]):
            # Measured 2.2e-16 m off the line (the fingertip vertex is rigid on finger3-3).
            assert np.abs(point[1:] - shoulder[1:]).max() < 2e-15 and (point[0] - shoulder[0]) * sign > 0.1
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    # Measured 2.2e-16 rad: the right arm's angles are the left's mirrored (θx, −θy, −θz).
    assert np.abs(pose[mirror] * [1, -1, -1] - pose).max() < 2e-15


def _with_basis(model, basis):
    meta = {**model.meta, "shapeComponents": len(basis)}
    return Model(meta, {**model.t, "shape.basis": basis})


def test_the_sweep_sees_a_uniform_scaling_and_ignores_a_translation(model):
    x = model.t["template.vertices"]
    start, stop = measures.body_range(model)
    floor = x[start:stop, 1].min()
    k = 0.01
    scaling = k * (x - [0.0, floor, 0.0])
    lift = np.broadcast_to([0.0, 0.004, 0.0], x.shape)
    sweep = measures.component_sweep(_with_basis(model, np.stack([scaling, lift])))
    base = sweep["template"]
    for key in ("stature", "inseam", "shoulderWidth"):
        # A rest-pose measure of a body scaled by 1 ± 2.5k about the floor changes by 2.5k of itself
        # (measured 9.0e-17 m off); a translation changes none of them (measured 0).
        assert sweep["changes"][key][0] == pytest.approx(2.5 * k * base[key], abs=1e-15)
        assert sweep["changes"][key][1] < 1e-15


def test_the_corrective_groups_shares_add_up_to_the_whole(model):
    if "poseCorrectives.P" not in model.t:
        pytest.skip("the model has no pose correctives")
    rotations = np.zeros((len(model.parents), 3))
    j = model.joint_names.index("clavicle.L")
    rotations[j] = model.t["jointLimits.upper"][j]
    whole = fw.pose_correctives(model, rotations)
    parts = sum(fw.pose_correctives(midline.single_group(model, g), rotations)
                for g in range(len(model.meta["learned"]["poseCorrectives"]["joints"])))
    # Measured 0 (B^p is linear in P; values up to 3.3 cm, whose float64 step is 7e-18 m).
    assert np.abs(parts - whole).max() < 1e-16
