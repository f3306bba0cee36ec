"""Catmull-Clark reference: counts, known values, boundary rules and LOD skin weights. The known values
are reproduced exactly (measured 0; 1e-15 allows another summation order)."""
import numpy as np
import scipy.sparse as sp

from tools.atlas_ref.subdivision import edge_table, lod_levels_skin, lod_skin, lod_stencil, subdivide, subdivide_uvs

CUBE_V = np.array([[x, y, z] for x in (0.0, 1.0) for y in (0.0, 1.0) for z in (0.0, 1.0)])
CUBE_F = np.array([[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]])


def test_cube_step_has_the_textbook_values():
    stencil, faces = subdivide(CUBE_F, 8)
    x = stencil @ CUBE_V
    assert stencil.shape == (8 + 12 + 6, 8) and faces.shape == (24, 4)
    assert np.abs(x[0] - [2 / 9] * 3).max() < 1e-15  # valence-3 corner: ((n-2)v + (Σ nbrs + Σ faces)/n)/n
    edges, _ = edge_table(CUBE_F)
    assert edges[0].tolist() == [0, 1]
    assert np.abs(x[8] - ([0.0, 0.0, 0.5] + np.array([0.25, 0.25, 0.0]) * 0.5)).max() < 1e-15  # (v0+v1+fA+fB)/4
    assert np.abs(x[-1] - CUBE_V[CUBE_F[-1]].mean(axis=0)).max() < 1e-15


def test_children_keep_orientation_and_order():
    stencil, faces = subdivide(CUBE_F, 8)
    _, face_edges = edge_table(CUBE_F)
    f, c = 2, 1
    assert faces[4 * f + c].tolist() == [CUBE_F[f, c], 8 + face_edges[f, c], 8 + 12 + f, 8 + face_edges[f, c - 1]]


def test_boundary_rules_on_an_open_strip():
    faces = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    stencil, _ = subdivide(faces, 6)
    dense = stencil.toarray()
    assert np.abs(dense[1] - [0.125, 0.75, 0.125, 0, 0, 0]).max() < 1e-15
    edges, _ = edge_table(faces)
    boundary = [e for e, (a, b) in enumerate(edges) if {a, b} == {0, 1}][0]
    assert np.abs(dense[6 + boundary] - [0.5, 0.5, 0, 0, 0, 0]).max() < 1e-15


def test_template_lod_counts_and_partition_of_unity(model):
    faces = model.t["mesh.faces"].astype(np.int64)
    count = len(model.t["template.vertices"])
    joints = len(model.parents)
    for lod in model.meta["lods"]:
        stencil, f = lod_stencil(faces, count, lod["subdivisions"])
        assert stencil.shape == (lod["vertices"], count) and len(f) == lod["faces"]
        # Measured 2.2e-16 and 3.3e-16.
        assert np.abs(np.asarray(stencil.sum(axis=1)).ravel() - 1).max() < 2e-15


def test_template_lod_skin_keeps_the_8_largest_of_each_step(model):
    # Each level's weights are the previous level's kept weights blended through one step, the 8
    # largest kept (up to 12 joints reach a fine vertex here), renormalised (measured 0).
    faces = model.t["mesh.faces"].astype(np.int64)
    idx, w = model.t["skin.indices"].astype(np.int64), model.t["skin.weights"]
    joints, count = len(model.parents), len(idx)
    for lod in model.meta["lods"][1:]:
        step, faces = subdivide(faces, count)
        dense = sp.csr_matrix((w.ravel(), (np.repeat(np.arange(count), idx.shape[1]), idx.ravel())), shape=(count, joints))
        top = -np.sort(-(step @ dense).toarray(), axis=1)[:, :8]
        chained_idx, chained_w = lod_levels_skin(model.t["mesh.faces"].astype(np.int64), len(model.t["skin.indices"]),
                                                 lod["subdivisions"], model.t["skin.indices"], model.t["skin.weights"], joints)
        idx, w = lod_skin(step, idx, w, joints)
        assert np.array_equal(idx, chained_idx) and np.array_equal(w, chained_w)
        assert np.abs(w.sum(axis=1) - 1.0).max() < 3e-15 and np.all(np.diff(w, axis=1) <= 0)
        assert np.abs(w - top / top.sum(axis=1, keepdims=True)).max() < 1e-15
        idx, count = idx.astype(np.int64), step.shape[0]


def test_uvs_subdivide_linearly_per_face():
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    new, faces = subdivide_uvs(np.array([[0, 1, 2, 3]]), uvs)
    assert len(new) == 4 + 4 + 1 and faces.shape == (4, 4)
    assert np.abs(new[faces[0]] - [[0, 0], [0.5, 0], [0.5, 0.5], [0, 0.5]]).max() < 1e-15
