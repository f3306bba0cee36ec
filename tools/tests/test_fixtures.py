"""The golden fixtures in tests/fixtures/model/ stay true to the committed model."""
import json

import numpy as np
import pytest

from tools.atlas_ref import forward as fw
from tools.atlas_ref.subdivision import lod_stencil, subdivide
from tools.make_fixtures import OUT, column_major

FORWARD = OUT / "forward.json"
SUBDIVISION = OUT / "subdivision.json"
LEVELS = OUT / "levels.json"


def _load(path):
    if not path.exists():
        pytest.fail(f"{path} is missing: run tools/.venv/bin/python -m tools.make_fixtures")
    return json.loads(path.read_text())


def test_fixtures_were_made_from_the_committed_model(model):
    for path in (FORWARD, SUBDIVISION, LEVELS):
        assert _load(path)["modelFiles"] == {k: v["sha256"] for k, v in model.meta["files"].items()}


def test_forward_fixture_reproduces(model):
    data = _load(FORWARD)
    subset = np.array(data["vertexIndices"])
    assert {c["name"] for c in data["cases"]} == {"zero", "surface", "skeleton", "pose", "expression", "all"}
    # Measured 0 (the writer's code, and JSON keeps float64 exactly); 1e-14 m, ~50 float64 steps at
    # 1 m, leaves room for another BLAS's summation order, not for a changed model or formula.
    for case in data["cases"]:
        p = {k: np.array(v, dtype=np.float64) for k, v in case["params"].items()}
        out = fw.forward(model, p)
        assert np.abs(column_major(out["world"]) - np.array(case["world"])).max() < 1e-14
        assert np.abs(column_major(out["skinning"]) - np.array(case["skinning"])).max() < 1e-14
        assert np.abs(out["restVertices"][subset] - np.array(case["restVertices"])).max() < 1e-14
        assert np.abs(out["vertices"][subset] - np.array(case["vertices"])).max() < 1e-14
        joints = out["world"][:, :3, 3]
        for name, points in case["keypoints"].items():
            assert np.abs(fw.keypoints(model, name, joints, out["vertices"]) - np.array(points)).max() < 1e-14


def test_subdivision_fixture_reproduces(model):
    data = _load(SUBDIVISION)
    for mesh in data["meshes"]:
        stencil, children = subdivide(np.array(mesh["faces"]), len(mesh["vertices"]))
        assert children.tolist() == mesh["children"]
        # Measured 0, as for forward.json.
        assert np.abs(stencil @ np.array(mesh["vertices"]) - np.array(mesh["subdivided"])).max() < 1e-14
    faces = model.t["mesh.faces"].astype(np.int64)
    for lod, level in zip(data["template"], (1, 2)):
        stencil, children = lod_stencil(faces, len(model.t["template.vertices"]), level)
        assert stencil.shape[0] == lod["vertices"] and stencil.nnz == lod["stencilNonZeros"]
        assert children[:8].tolist() == lod["firstChildren"]
        for row in lod["rows"]:
            assert stencil[row["row"]].indices.tolist() == row["cols"]


def test_levels_fixture_reproduces(model):
    from tools.gpu_bench.levels import build_levels
    from tools.make_fixtures import levels_fixture

    fresh = levels_fixture(model, np.random.default_rng(0))["levels"]
    stored = _load(LEVELS)["levels"]
    keys = ("name", "vertexCount", "renderCount", "renderVerticesSha256", "faceOffsetsSha256", "vertexFacesSha256",
            "sortedJointsSha256")
    assert [{k: lv[k] for k in keys} for lv in fresh] == [{k: lv[k] for k in keys} for lv in stored]
    for level, data in zip(build_levels(model, "high"), stored):
        assert np.abs(level.weights[data["sampleVertices"]] - np.array(data["sampleSortedWeights"])).max() == 0
