"""Invariants of the committed model's learned parts (public/models/default): layout, the reference
corrective term, the ONNX graphs against numpy, limits, hand space, file budget and fixtures. Bounds
are ~10x the largest difference measured on the committed model."""
import hashlib
import json
from pathlib import Path

import numpy as np
import onnx
import pytest

from tools.atlas_learn import dqs, limits
from tools.atlas_learn import onnx_export as ox
from tools.atlas_learn.fixtures import reference_mlp
from tools.atlas_learn.nn import pose_features
from tools.atlas_ref import forward as fw

MODEL_DIR = Path(__file__).resolve().parents[2] / "public" / "models" / "default"
FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "learned"


@pytest.fixture(scope="module")
def learned(model):
    if model.meta["learned"]["poseCorrectives"] is None:
        pytest.fail("the committed model has no learned parts: run python -m tools.atlas_learn")
    return model.meta["learned"]


def test_layout_agrees_with_model_json(model, learned):
    pc, t = learned["poseCorrectives"], model.t
    start = t["poseCorrectives.groupJointStart"].astype(np.int64)
    assert len(start) == pc["groups"] + 1 and start[-1] == pc["neighbourEntries"]
    assert t["poseCorrectives.groupJoints"][start[:-1]].tolist() == pc["joints"]
    vs = t["poseCorrectives.groupVertexStart"].astype(np.int64)
    assert vs[-1] == pc["vertexEntries"] and np.all(np.diff(vs) >= 0)
    assert t["poseCorrectives.P"].shape == (pc["vertexEntries"], 3, pc["outputWidth"])
    for g in range(pc["groups"]):
        verts = t["poseCorrectives.groupVertices"][vs[g]:vs[g + 1]]
        assert len(np.unique(verts)) == len(verts) and verts.max(initial=0) < model.meta["mesh"]["parts"][0]["vertexCount"]


def test_correctives_vanish_at_rest_and_outside_every_mask(model, learned):
    # Measured 2.0e-10 m at rest, and a largest offset of 1.9e-2 m in the pose below.
    assert np.abs(fw.pose_correctives(model, np.zeros((len(model.parents), 3)))).max() < 2e-9
    theta = np.random.default_rng(0).uniform(0.5 * model.t["jointLimits.lower"], 0.5 * model.t["jointLimits.upper"])
    offsets = fw.pose_correctives(model, theta)
    covered = np.zeros(len(offsets), bool)
    covered[model.t["poseCorrectives.groupVertices"].astype(np.int64)] = True
    assert np.all(offsets[~covered] == 0) and np.abs(offsets[covered]).max() > 2e-3


def test_onnx_graphs_agree_with_numpy(model, learned):
    rng = np.random.default_rng(1)
    theta = rng.uniform(0.5 * model.t["jointLimits.lower"], 0.5 * model.t["jointLimits.upper"], (3, len(model.parents), 3))
    feats = pose_features(theta)
    graph = onnx.load(str(MODEL_DIR / learned["poseCorrectives"]["mlp"]))
    assert graph.opset_import[0].version >= 17
    tensors = {k: v for k, v in model.t.items() if k.startswith("poseCorrectives.")}
    h = ox.run(graph, {"poseFeatures": feats})["h"]
    # Measured 8.5e-7 (float32 graph against float64) and 3.0e-7 below.
    assert np.abs(h - reference_mlp(tensors, feats)).max() < 1e-5
    pp = learned["posePrior"]
    enc = ox.run(onnx.load(str(MODEL_DIR / pp["encoder"])), {"features": feats[:, pp["joints"]].reshape(3, -1)})
    assert enc["mean"].shape == (3, pp["latent"])
    dec = ox.run(onnx.load(str(MODEL_DIR / pp["decoder"])), {"latent": enc["mean"]})
    r = dec["rotations"]
    assert np.abs(np.einsum("nbij,nbik->nbjk", r, r) - np.eye(3)).max() < 3e-6


def test_onnx_fixture_agrees_with_numpy(model, learned):
    """tests/fixtures/learned/onnx.json holds Python onnxruntime's outputs (onnxruntime-web reads it in
    tests/node/learned_onnx.test.ts); numpy reads it here too: the corrective MLP on the model's
    safetensors tensors, the prior on the weights inside its graphs."""
    from onnx import numpy_helper

    from tools.atlas_learn import prior
    from tools.atlas_learn.nn import matrices_from_6d

    cases = json.loads((FIXTURES / "onnx.json").read_text())["cases"]
    tensors = {k: v for k, v in model.t.items() if k.startswith("poseCorrectives.")}
    worst = {}
    for c in cases:
        x = {k: np.array(t["data"], np.float64).reshape(t["dims"]) for k, t in (c["inputs"] | c["outputs"]).items()}
        graph = onnx.load(str(MODEL_DIR / c["file"])).graph
        # The graphs store each dense layer's W transposed, for MatMul.
        p = {i.name: numpy_helper.to_array(i).astype(np.float64) for i in graph.initializer}
        p = {k: v.T if k.endswith(".W") else v for k, v in p.items()}
        if c["file"] == learned["poseCorrectives"]["mlp"]:
            got = {"h": reference_mlp(tensors, x["poseFeatures"])}
        elif c["file"] == learned["posePrior"]["encoder"]:
            mean, log_variance, _ = prior.encode(p, x["features"])
            got = {"mean": mean, "logVariance": log_variance}
        else:
            features, _ = prior.decode(p, x["latent"])
            got = {"features": features, "rotations": matrices_from_6d(features.reshape(len(features), -1, 6))}
        assert set(got) == set(c["outputs"]), c["file"]
        worst[c["file"]] = max(np.abs(got[k] - x[k]).max() for k in got)
    # Measured 1.3e-6, 1.2e-6 and 4.7e-7 (float32 graphs against float64).
    assert worst[learned["poseCorrectives"]["mlp"]] < 1e-5
    assert worst[learned["posePrior"]["encoder"]] < 1e-5
    assert worst[learned["posePrior"]["decoder"]] < 4e-6


def test_joint_limits_are_the_pipelines_and_ordered(model, learned):
    names, mirror = model.joint_names, np.array([j["mirror"] for j in model.meta["joints"]])
    lower, upper = limits.joint_limits(dqs.rest_world(model), names, model.parents, mirror)
    # Measured 8.7e-8 and 1.2e-7 rad: the model stores them as float32.
    assert np.abs(model.t["jointLimits.lower"] - lower).max() < 1e-6
    assert np.abs(model.t["jointLimits.upper"] - upper).max() < 1e-6
    assert np.all(lower <= upper)


def test_hand_space(model, learned):
    hp = learned["handPoseSpace"]
    comp = model.t["handPose.components"]
    assert comp.shape == (hp["components"], 6 * len(hp["joints"]))
    # Measured 3.3e-8 (float32 storage).
    assert np.abs(comp @ comp.T - np.eye(len(comp))).max() < 3e-7
    assert [model.meta["joints"][j]["mirror"] for j in hp["joints"]] == hp["mirrorJoints"]


def test_files_fit_the_budget_and_fixtures_are_current(model, learned):
    total = sum(f["bytes"] for f in model.meta["files"].values())
    assert total <= 40_000_000
    for name, info in model.meta["files"].items():
        data = (MODEL_DIR / name).read_bytes()
        assert len(data) == info["bytes"] and hashlib.sha256(data).hexdigest() == info["sha256"], name
    for fixture in ("onnx.json", "correctives.json"):
        files = json.loads((FIXTURES / fixture).read_text())["modelFiles"]
        assert files == {k: v["sha256"] for k, v in model.meta["files"].items()}, f"{fixture} is stale"
