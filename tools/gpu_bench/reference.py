"""The GPU stages' formulas in float64 numpy, for checking tools/gpu_bench's GPU results: paper
eq. 1 (blend shapes and pose correctives), the subdivision stencils, LBS with 8 influences, and
area-weighted quad normals."""
import numpy as np

from tools.atlas_ref import forward as fw
from tools.gpu_bench.levels import LEVEL_NAMES


def rest_shape(model, surface, expressions, h):
    """X̃ = X̄ + Σ β^s S + Σ β^f F + Σ_j P_j h_j at the base level, [V,3], with the MLP outputs h
    [G,C] given (the GPU takes them from the wasm MLP stage, so they are an input here too)."""
    x = fw.rest_vertices(model, surface, expressions)
    t = model.t
    if "poseCorrectives.P" not in t:
        return x
    start, vertices = t["poseCorrectives.groupVertexStart"], t["poseCorrectives.groupVertices"]
    groups = np.repeat(np.arange(len(start) - 1), np.diff(start))
    p = t["poseCorrectives.P"].reshape(len(vertices), 3, -1)
    np.add.at(x, vertices, np.einsum("eac,ec->ea", p, h[groups]))
    return x


def posed(model, levels, level_name, surface, expressions, transforms, h):
    """Skinned positions per render vertex of ``level_name``, [R,3]; ``transforms`` [J,16] column-major."""
    x = rest_shape(model, surface, expressions, h)
    chain = levels[: LEVEL_NAMES.index(level_name) + 1]
    for level in chain[1:]:
        x = level.stencil @ x
    top = chain[-1]
    matrices = transforms.reshape(-1, 4, 4).transpose(0, 2, 1)
    return fw.linear_blend_skinning(x, top.joints, top.weights.astype(np.float64), matrices)[top.render_vertices]


def normals(level, render_positions):
    """Unit area-weighted vertex normals per render vertex from the drawn positions, [R,3]."""
    mesh = np.zeros((level.vertex_count, 3))
    mesh[level.render_vertices] = render_positions
    q = level.quads.astype(np.int64)
    face = np.cross(mesh[q[:, 2]] - mesh[q[:, 0]], mesh[q[:, 3]] - mesh[q[:, 1]])
    n = np.zeros_like(mesh)
    for c in range(4):
        np.add.at(n, q[:, c], face)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-20)
    return n[level.render_vertices]
