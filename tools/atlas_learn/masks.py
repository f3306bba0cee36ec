"""Corrective groups and their masks A_j (paper §3.3): one group per joint that bends skin (every
joint but the root, whose rotation is the body's orientation, and the rigid eyes); its inputs are the
pose features of the joint and its kinematic neighbours (parent unless the root, children but the
eyes); its mask is initialised to ``(1 − d(i, j)) · 1[i ∈ seg(j)]`` where seg(j) is the body part of j
and its neighbours (the vertices whose largest skin weight is on one of them), d the mesh-graph
geodesic distance from the ring of vertices nearest to j, normalised by its largest value inside
seg(j)."""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

EXCLUDED = ("root", "eye.L", "eye.R")
RING_SLACK = 1.25  # seed ring: vertices of seg(j) within 1.25x the nearest one's distance to the joint


def groups(names, parents):
    """[(joint, [neighbour joints: the joint first, then its parent, then its children])]."""
    out = []
    for j, name in enumerate(names):
        if name in EXCLUDED:
            continue
        nb = [j]
        if parents[j] >= 0 and names[parents[j]] not in EXCLUDED:
            nb.append(int(parents[j]))
        nb += [c for c in range(len(names)) if parents[c] == j and names[c] not in EXCLUDED]
        out.append((j, nb))
    return out


def mesh_graph(faces, vertices):
    """Sparse [V,V] edge-length graph of a quad mesh."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 3]], faces[:, [3, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    length = np.linalg.norm(vertices[e[:, 0]] - vertices[e[:, 1]], axis=1)
    n = len(vertices)
    return coo_matrix((np.concatenate([length, length]), (np.concatenate([e[:, 0], e[:, 1]]),
                                                          np.concatenate([e[:, 1], e[:, 0]]))), shape=(n, n)).tocsr()


def dominant_joint(indices, weights):
    """[V] the joint with each vertex's largest skin weight."""
    return indices[np.arange(len(indices)), np.argmax(weights, axis=1)]


def initial_masks(vertices, faces, indices, weights, joint_positions, group_list):
    """Per group: (vertex indices [V_g] where the initial mask is > 0, initial values [V_g] in (0, 1])."""
    graph = mesh_graph(faces, vertices)
    dom = dominant_joint(indices, weights)
    out = []
    for j, nb in group_list:
        seg = np.flatnonzero(np.isin(dom, nb))
        dist = np.linalg.norm(vertices[seg] - joint_positions[j], axis=1)
        ring = seg[dist <= RING_SLACK * dist.min()]
        geo = dijkstra(graph, indices=ring, min_only=True)[seg]
        finite = np.isfinite(geo)
        d = geo / geo[finite].max()
        value = np.where(finite, 1.0 - d, 0.0)
        keep = value > 0
        out.append((seg[keep], value[keep]))
    return out
