"""The arrays the WGSL kernels read, built from a loaded model the way the TypeScript viewer builds
them at load (src/model/lod.ts, renderMesh.ts, topology.ts and the upload-time layouts in
src/gpu/*Pass.ts), so that tools/gpu_bench can run shaders/*.wgsl outside a browser.

Shapes follow the TypeScript docs: [V,3] positions, [F,4] quads, CSR stencils [R+1]/[nnz]/[nnz].
"""
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from tools.atlas_ref.subdivision import lod_skin, subdivide

LEVEL_NAMES = ("base", "high", "ultra")
INFLUENCES = 8


@dataclass
class Level:
    """One level of detail: its stencil from the level before (None at base), skin weights sorted as
    the skinning kernel reads them, and the normals pass's topology."""

    name: str
    vertex_count: int
    quads: np.ndarray  # [F,4] uint32
    stencil: sp.csr_matrix | None  # [V_l, V_{l-1}]
    joints: np.ndarray  # [V,8] uint8, largest |weight| first
    weights: np.ndarray  # [V,8] float32, zeros last
    face_offsets: np.ndarray  # [V+1] uint32
    vertex_faces: np.ndarray  # [Σ valence] uint32, ascending per vertex
    render_vertices: np.ndarray  # [R] uint32 mesh vertex of each render vertex


def refine_uv_quads(uv_quads, uv_count):
    """Face-varying uv indices one level finer, with the equalities of catmullClark.ts's: a corner
    keeps its uv, an edge midpoint is shared by faces that share the edge's two uvs, each face has
    its own centre. Returns ([4F,4] indices, uv count)."""
    f = len(uv_quads)
    a, b = uv_quads, np.roll(uv_quads, -1, axis=1)
    key = np.minimum(a, b).astype(np.int64) * uv_count + np.maximum(a, b)
    unique, mid = np.unique(key.ravel(), return_inverse=True)
    mid = (uv_count + mid).reshape(f, 4)
    centre = uv_count + len(unique) + np.arange(f)
    children = np.stack([uv_quads, mid, np.broadcast_to(centre[:, None], (f, 4)), np.roll(mid, 1, axis=1)], axis=-1)
    return children.reshape(4 * f, 4), uv_count + len(unique) + f


def render_vertices(quads, uv_quads, uv_count):
    """Mesh vertex of each render vertex: corners split where their uvs differ, numbered in order of
    first use walking faces and corners (renderMesh.ts)."""
    key = quads.ravel().astype(np.int64) * uv_count + uv_quads.ravel()
    _, first = np.unique(key, return_index=True)
    return quads.ravel()[np.sort(first)].astype(np.uint32)


def vertex_faces(quads, vertex_count):
    """Faces around each vertex as CSR (topology.ts): a repeated corner counts once per corner."""
    corners = quads.ravel().astype(np.int64)
    faces = np.repeat(np.arange(len(quads), dtype=np.uint32), 4)
    order = np.argsort(corners, kind="stable")
    offsets = np.zeros(vertex_count + 1, dtype=np.uint32)
    np.cumsum(np.bincount(corners, minlength=vertex_count), out=offsets[1:])
    return offsets, faces[order]


def sort_influences(joints, weights):
    """Each vertex's influences by decreasing |weight|, zeros last, ties in order (SkinningPass.ts)."""
    order = np.argsort(-np.abs(weights), axis=1, kind="stable")
    return (np.take_along_axis(joints, order, axis=1).astype(np.uint8),
            np.take_along_axis(weights, order, axis=1).astype(np.float32))


def build_levels(model, up_to="ultra"):
    """Levels base .. ``up_to`` of a model loaded by tools.atlas_ref.io.load_model."""
    quads = model.t["mesh.faces"].astype(np.int64)
    uv_quads = model.t["mesh.faceUvs"].astype(np.int64)
    uv_count = len(model.t["mesh.uvs"])
    count = len(model.t["template.vertices"])
    joints = model.t["skin.indices"].astype(np.int64)
    weights = model.t["skin.weights"]
    joint_count = len(model.t["skeleton.parents"])
    levels = []
    stencil = None
    for name in LEVEL_NAMES[: LEVEL_NAMES.index(up_to) + 1]:
        if name != "base":
            stencil, quads = subdivide(quads, count)
            uv_quads, uv_count = refine_uv_quads(uv_quads, uv_count)
            count = stencil.shape[0]
            joints, weights = lod_skin(stencil, joints, weights, joint_count, INFLUENCES)
            joints = joints.astype(np.int64)
        sorted_joints, sorted_weights = sort_influences(joints, weights)
        offsets, faces = vertex_faces(quads, count)
        levels.append(Level(name, count, quads.astype(np.uint32), stencil, sorted_joints, sorted_weights,
                            offsets, faces, render_vertices(quads, uv_quads, uv_count)))
    return levels


def vertex_major_basis(basis, slots):
    """[N,K,3] component-major basis → [K,3,N4] float32 with zeros after N (BlendPass.uploadBasis)."""
    n, k, _ = basis.shape
    out = np.zeros((k, 3, slots), dtype=np.float32)
    out[:, :, :n] = np.transpose(basis, (1, 2, 0))
    return out


def corrective_tables(group_vertex_start, group_vertices, p, width, padded):
    """Vertex-major corrective tables (CorrectivePass.ts): touched vertices [T], entry starts [T+1],
    (row of P, group) per entry [E,2], and P padded to [E,3,C4]."""
    groups = np.repeat(np.arange(len(group_vertex_start) - 1), np.diff(group_vertex_start))
    order = np.argsort(group_vertices, kind="stable")
    vertices = group_vertices[order]
    touched, starts = np.unique(vertices, return_index=True)
    entries = np.stack([order, groups[order]], axis=1).astype(np.uint32)
    p_padded = np.zeros((len(group_vertices), 3, padded), dtype=np.float32)
    p_padded[:, :, :width] = p.reshape(len(group_vertices), 3, width)
    entry_start = np.append(starts, len(vertices)).astype(np.uint32)
    return touched.astype(np.uint32), entry_start, entries, p_padded
