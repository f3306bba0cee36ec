"""Catmull-Clark subdivision of the quad template as sparse stencils (docs/model-format.md,
"Levels of detail"). This is the reference the TypeScript loader reproduces exactly.

Level l+1 of a quad mesh with V vertices, E edges and F faces has V + E + F vertices:
  [0, V)          vertex points, in the old vertex order
  [V, V+E)        edge points, edges numbered by first appearance scanning faces in order
                  and each face's corners c = 0..3, edge (f[c], f[(c+1) % 4])
  [V+E, V+E+F)    face points, in face order
and 4F quads: face f's child c (index 4f + c) is (v'[f[c]], e[f, c], fp[f], e[f, c-1]).
Rules (interior): face point = mean of the face's 4 vertices; edge point = (v0 + v1 + fpA +
fpB) / 4; vertex point = ((n-2) v + (Σ neighbours + Σ adjacent face points) / n) / n for
valence n. Boundary (an edge with one face): edge point = (v0 + v1) / 2; a boundary vertex
= (v_prev + 6 v + v_next) / 8 over its two boundary neighbours. The template is closed, so
the boundary rules only matter for other meshes.
UVs are face-varying and linear: a child corner's uv is the parent face's corner uv, the
mean of an edge's two corner uvs within that face, or the mean of the face's 4 corner uvs.
"""
import numpy as np
import scipy.sparse as sp


def edge_table(faces):
    """Edges [E,2] in first-appearance order and [F,4] edge index of each face corner c
    (the edge from corner c to corner c+1)."""
    first = {}
    face_edges = np.empty(faces.shape, dtype=np.int64)
    edges = []
    for f, quad in enumerate(faces.tolist()):
        for c in range(4):
            a, b = quad[c], quad[(c + 1) % 4]
            key = (a, b) if a < b else (b, a)
            e = first.get(key)
            if e is None:
                e = first[key] = len(edges)
                edges.append((a, b))
            face_edges[f, c] = e
    return np.asarray(edges, dtype=np.int64), face_edges


def subdivide(faces, vertex_count):
    """One Catmull-Clark step. Returns (stencil [V+E+F, V] CSR, child faces [4F,4])."""
    faces = np.asarray(faces, dtype=np.int64)
    nf = len(faces)
    edges, face_edges = edge_table(faces)
    ne = len(edges)
    face_point = sp.csr_matrix((np.full(4 * nf, 0.25), (np.repeat(np.arange(nf), 4), faces.ravel())),
                               shape=(nf, vertex_count))
    edge_faces = sp.csr_matrix((np.ones(4 * nf), (face_edges.ravel(), np.repeat(np.arange(nf), 4))), shape=(ne, nf))
    faces_per_edge = np.asarray(edge_faces.sum(axis=1)).ravel()
    if faces_per_edge.max() > 2:
        raise ValueError("non-manifold edge: an edge is shared by more than two faces")
    boundary_edge = faces_per_edge == 1
    ends = sp.csr_matrix((np.full(2 * ne, 0.5), (np.repeat(np.arange(ne), 2), edges.ravel())), shape=(ne, vertex_count))
    interior_edge = 0.5 * ends + 0.25 * (edge_faces @ face_point)
    edge_point = sp.diags(boundary_edge.astype(float)) @ ends + sp.diags((~boundary_edge).astype(float)) @ interior_edge
    vertex_point = _vertex_points(faces, edges, boundary_edge, face_point, vertex_count)
    stencil = sp.vstack([vertex_point, edge_point, face_point]).tocsr()
    v_new, e_new, f_new = np.arange(vertex_count), vertex_count + face_edges, vertex_count + ne + np.arange(nf)
    children = np.stack([
        v_new[faces], e_new, np.broadcast_to(f_new[:, None], (nf, 4)), np.roll(e_new, 1, axis=1)
    ], axis=-1).reshape(4 * nf, 4)
    return stencil, children


def _vertex_points(faces, edges, boundary_edge, face_point, vertex_count):
    nf = len(faces)
    incidence = sp.csr_matrix((np.ones(4 * nf), (faces.ravel(), np.repeat(np.arange(nf), 4))), shape=(vertex_count, nf))
    both = np.concatenate([edges, edges[:, ::-1]])
    on_boundary = np.concatenate([boundary_edge, boundary_edge])
    neighbours = sp.csr_matrix((np.ones(len(both)), (both[:, 0], both[:, 1])), shape=(vertex_count, vertex_count))
    valence = np.asarray(neighbours.sum(axis=1)).ravel()
    n = np.where(valence > 0, valence, 1.0)
    interior = sp.diags((n - 2) / n) + sp.diags(1 / n**2) @ (neighbours + incidence @ (face_point * 4.0) * 0.25)
    bnd = both[on_boundary]
    boundary_vertex = np.zeros(vertex_count, dtype=bool)
    boundary_vertex[bnd[:, 0]] = True
    crease = sp.diags(np.where(boundary_vertex, 0.75, 0.0)) + sp.csr_matrix(
        (np.full(len(bnd), 0.125), (bnd[:, 0], bnd[:, 1])), shape=(vertex_count, vertex_count))
    keep = sp.diags((~boundary_vertex).astype(float))
    return (keep @ interior + crease).tocsr()


def subdivide_uvs(face_uvs, uvs):
    """Face-varying linear UV subdivision: returns (uvs', faceUvs' [4F,4]) where uvs' holds
    the old uvs, then 4 per-face edge-midpoint uvs (corner c: mid of c and c+1), then one
    face-centre uv per face."""
    face_uvs = np.asarray(face_uvs, dtype=np.int64)
    nf, nu = len(face_uvs), len(uvs)
    corner = uvs[face_uvs]
    mids = 0.5 * (corner + np.roll(corner, -1, axis=1))
    centre = corner.mean(axis=1)
    mid_index = nu + 4 * np.arange(nf)[:, None] + np.arange(4)[None]
    centre_index = nu + 4 * nf + np.arange(nf)
    children = np.stack([
        face_uvs, mid_index, np.broadcast_to(centre_index[:, None], (nf, 4)), np.roll(mid_index, 1, axis=1)
    ], axis=-1).reshape(4 * nf, 4)
    return np.concatenate([uvs, mids.reshape(-1, 2), centre]), children


def lod_stencil(faces, vertex_count, levels):
    """Composite stencil [V_l, V] and faces of ``levels`` subdivision steps."""
    stencil = sp.identity(vertex_count, format="csr")
    for _ in range(levels):
        step, faces = subdivide(faces, stencil.shape[0])
        stencil = (step @ stencil).tocsr()
    return stencil, faces


def skin_matrix(indices, weights, joints):
    """[V, J] sparse skin weights from the file's ``skin.indices`` / ``skin.weights`` layout [V, 8]."""
    rows = np.repeat(np.arange(len(indices)), indices.shape[1])
    return sp.csr_matrix((weights.ravel(), (rows, indices.ravel().astype(np.int64))), shape=(len(indices), joints))


def lod_skin(stencil, indices, weights, joints, count=8):
    """Skin weights one subdivision step finer: blend the coarser level's kept weights through the
    step's ``stencil``, keep the ``count`` largest per vertex (ties: lower joint index first),
    renormalise. Returns (indices uint16, weights)."""
    blended = (stencil @ skin_matrix(indices, weights, joints)).toarray()
    order = np.lexsort((np.broadcast_to(np.arange(joints), blended.shape), -blended), axis=1)[:, :count]
    w = np.take_along_axis(blended, order, axis=1)
    w = w / w.sum(axis=1, keepdims=True)
    return np.where(w > 0, order, 0).astype(np.uint16), w


def lod_levels_skin(faces, vertex_count, levels, indices, weights, joints, count=8):
    """Skin weights of the level ``levels`` steps above the base, step by step as the format defines
    them (docs/model-format.md): each step blends the previous level's kept weights, so `ultra`'s
    come from `high`'s 8, not from the base weights through the composite stencil."""
    count_now = vertex_count
    for _ in range(levels):
        step, faces = subdivide(faces, count_now)
        indices, weights = lod_skin(step, indices, weights, joints, count)
        count_now = step.shape[0]
    return indices, weights
