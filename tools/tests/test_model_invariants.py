"""Invariants of the committed default model (counts, symmetry, weights, decoupling). Bounds are ~10x
the largest difference measured on it; where that is 0, a few float64 steps (2.2e-16 at 1 m)."""
import hashlib
import json

import numpy as np
import pytest

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import Model
from tools.tests.conftest import MODEL_DIR

MIRROR = np.array([-1.0, 1.0, 1.0])


def test_counts(model):
    meta = model.meta
    assert meta["format"] == "atlas-web-model"
    assert len(meta["joints"]) == 79
    kinds = [a["kind"] for a in meta["skeletalAttributes"]]
    assert len(kinds) == 76 and kinds.count("scale") == 16 and kinds.count("boneLength") == 60
    assert meta["shapeComponents"] == 128 and meta["skeletonComponents"] == 16
    assert len(meta["expressions"]) == 52 and meta["maxInfluences"] == 8
    assert {l["name"]: l["bodyVertices"] for l in meta["lods"]} == {"base": 13380, "high": 53514, "ultra": 214050}
    assert model.t["template.vertices"].shape == (meta["mesh"]["vertices"], 3)
    assert meta["mesh"]["parts"][0]["vertexCount"] == 13380
    assert {k: v["count"] for k, v in meta["keypoints"].items() if k != "face"} == {"body": 33, "leftHand": 21, "rightHand": 21}


def test_files_match_their_recorded_size_and_hash(model):
    for name, info in model.meta["files"].items():
        data = (MODEL_DIR / name).read_bytes()
        assert len(data) == info["bytes"]
        assert hashlib.sha256(data).hexdigest() == info["sha256"]


def test_parents_precede_children(model):
    parents = model.parents
    assert parents[0] == -1 and np.all(parents[1:] < np.arange(1, len(parents)))


def test_skin_weights_are_a_partition_of_unity(model):
    w, idx = model.t["skin.weights"], model.t["skin.indices"]
    # Measured 5.1e-8: float32 weights.
    assert np.all(w >= 0) and np.abs(w.sum(axis=1) - 1.0).max() < 5e-7
    assert idx.max() < len(model.parents)
    assert np.all(np.diff(w, axis=1) <= 0), "influences are sorted by decreasing weight"
    assert np.all(idx[w == 0] == 0), "padding slots point at joint 0"


def test_eyes_are_rigid_on_their_joints(model):
    names = model.joint_names
    part = model.meta["mesh"]["parts"][1]
    start, count = part["vertexStart"], part["vertexCount"]
    idx, w = model.t["skin.indices"][start : start + count], model.t["skin.weights"][start : start + count]
    assert np.all(w[:, 0] == 1.0)
    assert {names[j] for j in idx[:, 0]} == {"eye.L", "eye.R"}


def test_template_skeleton_is_left_right_symmetric(model):
    world = fw.forward(model, fw.identity_params(model))["world"]
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    m = np.diag(MIRROR)
    # Measured 0 for both: the build mirrors the left half onto the right before float32 storage.
    assert np.abs(world[mirror, :3, 3] * MIRROR - world[:, :3, 3]).max() < 1e-15
    assert np.abs(m @ world[:, :3, :3] @ m - world[mirror, :3, :3]).max() < 1e-15


def test_template_mesh_and_bases_are_symmetric(model):
    mirror = model.t["mesh.mirror"].astype(np.int64)
    assert np.all(mirror[mirror] == np.arange(len(mirror)))
    x = model.t["template.vertices"]
    # Measured 1.3e-16 m: midline vertices (their own twins) sit a rounding step off x = 0, where the
    # float64 mean of the training bodies and their mirror images leaves them (5.4e-18 m on the model
    # before the smooth span removal); 1e-15 m is rounding, any real asymmetry is orders above it.
    assert np.abs(x[mirror] * MIRROR - x).max() < 1e-15
    attr_mirror = np.array([a["mirror"] for a in model.meta["skeletalAttributes"]])
    joint_mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    assert np.all(joint_mirror[model.t["attributes.joint"]] == model.t["attributes.joint"][attr_mirror])
    start, joints = model.t["attributes.lengthStart"].astype(np.int64), model.t["attributes.lengthJoints"]
    d = model.t["attributes.lengthDirections"]
    for a, m in enumerate(attr_mirror):
        mine, twin = slice(start[a], start[a + 1]), slice(start[m], start[m + 1])
        assert np.array_equal(joint_mirror[joints[mine]], joints[twin])
        # Measured 0.
        assert np.abs(d[twin] * MIRROR - d[mine]).max(initial=0.0) < 1e-15


def test_zero_parameters_give_the_template(model):
    out = fw.forward(model, fw.identity_params(model))
    # Measured 2.2e-16.
    assert np.abs(out["skinning"] - np.eye(4)).max() < 2e-15
    x = model.t["template.vertices"]
    # With G = I, LBS gives (Σ w) x: the only error is the float32 rounding of the weights (measured
    # 3.2e-8 m against this bound of 4.5e-8 m).
    bound = np.abs(model.t["skin.weights"].sum(axis=1) - 1).max() * np.abs(x).max() + 1e-12
    assert np.abs(out["vertices"] - x).max() <= bound


def test_joints_are_computed_from_the_template_skeleton_and_pose_only(model):
    """The surface never moves a joint by construction, shown structurally: the joint stage runs on a
    model that holds the template skeleton and nothing of the surface, and forward() with random
    surface, expression and pose coefficients gives exactly its joints. Joints regressed from the
    surface (the SMPL way) would fail one or the other."""
    skeleton_only = Model({"skeletalAttributes": model.meta["skeletalAttributes"]},
                          {k: model.t[k] for k in fw.SKELETON_TENSORS})
    rng = np.random.default_rng(1)
    p = fw.identity_params(model)
    p["rotations"] = rng.normal(0, 0.2, p["rotations"].shape)
    p["translation"] = rng.normal(0, 0.2, 3)
    p["skeleton"] = rng.normal(size=p["skeleton"].shape)
    p["attribute_offsets"] = rng.normal(0, 0.02, p["attribute_offsets"].shape)
    p["surface"] = rng.normal(0, 2.0, p["surface"].shape)
    p["expression"] = rng.uniform(0, 1, p["expression"].shape)
    world, _ = fw.joint_transforms(skeleton_only, p["skeleton"], p["attribute_offsets"], p["rotations"], p["translation"])
    assert np.array_equal(fw.forward(model, p)["world"], world)


def _joints(model, attributes):
    p = fw.identity_params(model)
    p["attribute_offsets"] = attributes
    return fw.forward(model, p)["world"]


def _subtree(model, joint):
    inside = np.zeros(len(model.parents), dtype=bool)
    for j, parent in enumerate(model.parents):
        inside[j] = j == joint or (parent >= 0 and inside[parent])
    return inside


@pytest.mark.parametrize("name", ["scale.body", "scale.head", "scale.hand.L", "scale.index.R", "scale.foot.R"])
def test_a_scale_scales_exactly_its_subtree(model, name):
    a = [x["name"] for x in model.meta["skeletalAttributes"]].index(name)
    joint = model.meta["skeletalAttributes"][a]["joint"]
    ell = np.zeros(76)
    ell[a] = 0.3
    rest, scaled = _joints(model, np.zeros(76)), _joints(model, ell)
    inside = _subtree(model, joint)
    assert np.array_equal(rest[~inside], scaled[~inside])
    origin = rest[joint, :3, 3]
    expected = origin + 2**0.3 * (rest[inside, :3, 3] - origin)
    # Measured 2.2e-16 m and 4.4e-16.
    assert np.abs(scaled[inside, :3, 3] - expected).max() < 2e-15
    assert np.abs(scaled[inside, :3, :3] - 2**0.3 * rest[inside, :3, :3]).max() < 4e-15


@pytest.mark.parametrize("name", ["length.upperarm.L", "length.lowerleg.R", "length.spine.chest", "length.hip.width.R",
                                  "length.index.proximal.L"])
def test_a_bone_length_moves_exactly_its_entries_subtrees(model, name):
    # Each entry e translates the subtree of its joint by ℓ R_parent d_e; nothing rotates, nothing else moves.
    a = [x["name"] for x in model.meta["skeletalAttributes"]].index(name)
    start = model.t["attributes.lengthStart"].astype(np.int64)
    entries = range(start[a], start[a + 1])
    ell = np.zeros(76)
    ell[a] = 0.02
    rest, moved = _joints(model, np.zeros(76)), _joints(model, ell)
    shift, inside = np.zeros((len(model.parents), 3)), np.zeros(len(model.parents), dtype=bool)
    for e in entries:
        joint = int(model.t["attributes.lengthJoints"][e])
        below = _subtree(model, joint)
        shift[below] += 0.02 * rest[model.parents[joint], :3, :3] @ model.t["attributes.lengthDirections"][e]
        inside |= below
    assert len(entries) == (2 if name.split(".")[1] in ("upperarm", "lowerleg") else 1)
    assert np.array_equal(rest[~inside], moved[~inside])
    # Measured 1.1e-16 m.
    assert np.abs(moved[:, :3, 3] - (rest[:, :3, 3] + shift)).max() < 1e-15
    assert np.array_equal(moved[:, :3, :3], rest[:, :3, :3])


def test_keypoint_rows_are_convex_combinations(model):
    points = len(model.parents) + len(model.t["template.vertices"])
    for name in model.meta["keypoints"]:
        indptr = model.t[f"keypoints.{name}.indptr"]
        idx, w = model.t[f"keypoints.{name}.indices"], model.t[f"keypoints.{name}.weights"]
        assert indptr[0] == 0 and indptr[-1] == len(idx) and np.all(np.diff(indptr) > 0)
        assert idx.min() >= 0 and idx.max() < points and np.all(w > 0)
        sums = np.add.reduceat(w, indptr[:-1])
        # Measured 1.0e-8: float32 weights.
        assert np.abs(sums - 1.0).max() < 1e-7


def test_expressions_touch_only_the_head(model):
    idx = model.t["expression.vertexIndices"].astype(np.int64)
    x = model.t["template.vertices"]
    neck = fw.forward(model, fw.identity_params(model))["world"][model.joint_names.index("neck01"), 1, 3]
    # The lowest expression vertex is 2.5 cm below the neck joint (measured), none reaches the chest.
    assert np.all(x[idx, 1] > neck - 0.05)
    # Measured 3.4e-2 m: the largest displacement of any expression.
    assert np.abs(model.t["expression.basis"]).max() > 3e-3


def test_model_json_matches_the_tensor_headers(model):
    meta = json.loads((MODEL_DIR / "model.json").read_text())
    for name, info in meta["tensors"].items():
        assert list(model.t[name].shape) == info["shape"]


def test_a_mirrored_pose_gives_the_mirrored_body(model):
    rng = np.random.default_rng(5)
    p = fw.identity_params(model)
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    theta = rng.normal(0, 0.3, p["rotations"].shape)
    theta[mirror == np.arange(len(mirror))] = 0.0
    p["rotations"] = theta
    q = fw.identity_params(model)
    q["rotations"] = theta[mirror] * np.array([1.0, -1.0, -1.0])
    x, y = fw.forward(model, p)["vertices"], fw.forward(model, q)["vertices"]
    vm = model.t["mesh.mirror"].astype(np.int64)
    # Measured 1.1e-16 m, the pose correctives included: they are exported mirror-symmetric.
    assert np.abs(y[vm] * MIRROR - x).max() < 1e-15


def test_quads_face_outwards(model):
    x = model.t["template.vertices"]
    f = model.t["mesh.faces"].astype(np.int64)
    body = model.meta["mesh"]["parts"][0]
    quads = x[f[: body["faceCount"]]]
    normal = np.cross(quads[:, 1] - quads[:, 0], quads[:, 3] - quads[:, 0])
    # Divergence theorem: the signed volume of a closed, outward-facing surface is positive.
    volume = np.einsum("fi,fi->f", quads.mean(axis=1), normal).sum() / 3.0
    # Measured 0.068 m³, an adult's; inward faces would make it negative.
    assert 0.03 < volume < 0.2
