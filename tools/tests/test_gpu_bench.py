"""tools/gpu_bench: the viewer's WGSL kernels run by wgpu-native (SwiftShader's Vulkan here, the
card's on a GPU machine) against the float64 formulas, and its port of the viewer's level data."""
import json

import numpy as np
import pytest

from tools.atlas_ref.io import Model
from tools.gpu_bench.levels import (
    build_levels,
    corrective_tables,
    refine_uv_quads,
    render_vertices,
    vertex_major_basis,
)
from tools.tests.conftest import require

NO_GPU = ("; install Debian's chromium for its SwiftShader Vulkan driver and run with "
          "VK_ICD_FILENAMES=/usr/lib/chromium/vk_swiftshader_icd.json LD_LIBRARY_PATH=/usr/lib/chromium "
          "(npm test sets both), or run on a machine with a Vulkan GPU")


def gpu_or_skip():
    """A wgpu device; without one the test skips, or fails under CI (conftest.require)."""
    from tools.gpu_bench.pipeline import Gpu

    try:
        return Gpu()
    except RuntimeError as e:
        require(False, f"{e}{NO_GPU}")


def test_render_vertices_split_only_where_uvs_differ(model):
    levels = build_levels(model, "high")
    for level in levels:
        r = level.render_vertices
        assert len(r) >= level.vertex_count and np.array_equal(np.unique(r), np.arange(level.vertex_count))
    # The base level's split, directly: one render vertex per distinct (vertex, uv) corner.
    quads, uvq = model.t["mesh.faces"], model.t["mesh.faceUvs"]
    assert len(levels[0].render_vertices) == len({(int(v), int(u)) for v, u in zip(quads.ravel(), uvq.ravel())})


def test_refined_uvs_share_an_edge_midpoint_only_across_a_shared_uv_edge():
    # Two quads sharing the edge 1-2 in uv space too, a third meeting them across a seam.
    uvq = np.array([[0, 1, 2, 3], [1, 4, 5, 2], [6, 7, 8, 9]])
    fine, count = refine_uv_quads(uvq, 10)
    mids = fine.reshape(3, 4, 4)[:, :, 1]
    assert mids[0, 1] == mids[1, 3]  # edge 1→2 of face 0 and 2→1 of face 1
    assert len(set(mids.ravel())) == 11 and count == 10 + 11 + 3
    assert len(render_vertices(np.arange(12).reshape(3, 4), uvq, 10)) == 12


def test_corrective_tables_keep_every_entry_once():
    start = np.array([0, 3, 5])
    vertices = np.array([4, 1, 7, 1, 4])
    p = np.arange(5 * 3 * 2, dtype=float)
    touched, entry_start, entries, padded = corrective_tables(start, vertices, p, 2, 4)
    assert touched.tolist() == [1, 4, 7] and entry_start.tolist() == [0, 2, 4, 5]
    assert sorted(map(tuple, entries.tolist())) == [(0, 0), (1, 0), (2, 0), (3, 1), (4, 1)]
    assert np.all(vertices[entries[:, 0]] == np.repeat(touched, np.diff(entry_start)))
    assert padded.shape == (5, 3, 4) and np.all(padded[:, :, 2:] == 0) and padded[1, 2, 1] == p[11]


def test_vertex_major_basis_pads_components_to_four():
    basis = np.arange(7 * 2 * 3, dtype=float).reshape(7, 2, 3)
    out = vertex_major_basis(basis, 8)
    assert out.shape == (2, 3, 8) and np.all(out[:, :, 7] == 0)
    assert out[1, 2, 5] == basis[5, 1, 2]


def test_kernels_pad_sizes_that_are_not_multiples_of_four(model):
    """7 surface and 5 expression components and 6 corrective outputs: every padded path runs."""
    from tools.gpu_bench.__main__ import check
    from tools.gpu_bench.pipeline import SharedModel

    gpu = gpu_or_skip()
    t = dict(model.t)
    t["shape.basis"] = t["shape.basis"][:7]
    t["expression.basis"] = t["expression.basis"][:5]
    t["poseCorrectives.P"] = t["poseCorrectives.P"][:, :, :6]
    meta = json.loads(json.dumps(model.meta))
    meta["learned"]["poseCorrectives"]["outputWidth"] = 6
    small = Model(meta, t)
    levels = build_levels(small, "base")
    shared = SharedModel(gpu, small, levels)
    assert (shared.blends["surface"][1], shared.blends["expressions"][1], shared.padded) == (8, 8, 8)
    positions, normals = check(small, levels, gpu, shared, "base", np.random.default_rng(3))
    # Measured 1.9e-7 m and 4.9e-7 (SwiftShader's Vulkan, and llvmpipe's OpenGL where the Vulkan
    # variables are unset); gpu_bench's own goal is 1e-4.
    assert positions < 2e-6 and normals < 5e-6


def test_wgsl_kernels_match_the_formulas_and_are_timed(tmp_path):
    from tools.gpu_bench.__main__ import main

    gpu_or_skip()
    out = tmp_path / "figures.json"
    assert main(["--levels", "base,high", "--runs", "2", "--out", str(out)]) == 0
    figures = json.loads(out.read_text())
    for name, entry in figures["levels"].items():
        # Measured 4.0e-7 m, 5.3e-7 (base) and 3.3e-7 m, 1.2e-6 (high) on SwiftShader's Vulkan, normals
        # up to 2.4e-6 on llvmpipe's OpenGL; main() itself exits non-zero only past the goal of 1e-4.
        assert entry["maxPositionError"] < 4e-6 and entry["maxNormalError"] < 1e-5
        full, pose = entry["full"]["stagesGpuMs"], entry["pose-only"]["stagesGpuMs"]
        assert {"surface", "expressions", "correctives", "skin"} <= set(full)
        assert "surface" not in pose and ("subdivide-high" in pose) == (name == "high")
        assert all(ms > 0 for ms in [*full.values(), *pose.values(), entry["full"]["wallMs"]])
        # The span holds every stage (measured 0.3 % above their sum); 0.1 % below covers the rounding
        # of the stage times.
        assert entry["full"]["gpuSpanMs"] >= sum(full.values()) * 0.999
