"""Corrective groups and their masks A_j (paper §3.3): one group per joint that bends skin (every
joint but the root, whose rotation is the body's orientation, and the rigid eyes); its inputs are the
pose features of the joint and its kinematic neighbours (parent unless the root, children but the
eyes); its mask is initialised to ``(1 − d(i, j)) · 1[i ∈ seg(j)]`` where seg(j) is the body part of j
and its neighbours (the vertices whose largest skin weight is on one of them), d the mesh-graph
geodesic distance from the ring of vertices nearest to j, normalised by its largest value inside
seg(j).

Sides (docs/training.md, "Symmetry"): a midline joint's group (its own twin: spine, neck, head, jaw)
takes only midline neighbours as inputs, so no lateral rotation (a clavicle's, under spine01) reaches a
group whose mask spans both sides; a lateral joint's mask keeps only the vertices of seg(j) on its own
side of the midline, at most ``MIDLINE_BAND`` beyond it (seg(j) of a clavicle includes spine01's part,
which spans the back and chest on both sides)."""
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

EXCLUDED = ("root", "eye.L", "eye.R")
RING_SLACK = 1.25  # seed ring: vertices of seg(j) within 1.25x the nearest one's distance to the joint
MIDLINE_BAND = 0.01  # m: a lateral mask may reach 1 cm past x = 0 (smooth offsets at the midline), far
# inside the 5 cm beyond which a lateral joint must move nothing on the other side (issue 11)


def groups(names, parents, joint_mirror):
    """[(joint, [neighbour joints: the joint first, then its parent, then its children])]; a midline
    joint (``joint_mirror`` [J], m(j) = j) keeps only its midline neighbours."""
    out = []
    for j, name in enumerate(names):
        if name in EXCLUDED:
            continue

        def usable(a):
            return names[a] not in EXCLUDED and (joint_mirror[j] != j or joint_mirror[a] == a)
        nb = [j]
        if parents[j] >= 0 and usable(parents[j]):
            nb.append(int(parents[j]))
        nb += [c for c in range(len(names)) if parents[c] == j and usable(c)]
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


def joint_side(vertices, dom, j, lateral):
    """+1 (left, +x) or −1 for a lateral joint, 0 for a midline one: the side of the mean template x of the
    vertices ``dom`` [V] gives to j (not the joint's own x: pelvis.L/.R sit at x = 0, on the root)."""
    if not lateral:
        return 0.0
    own = vertices[dom == j, 0]
    if len(own) == 0 or own.mean() == 0:
        raise ValueError(f"lateral joint {j} has no skin on either side")
    return float(np.sign(own.mean()))


def own_side(vertices, side, band=MIDLINE_BAND):
    """[V] bool: the vertices a joint on ``side`` (+1, −1; 0 midline) may move: template x on that side, at
    most ``band`` beyond x = 0; all of them for a midline joint."""
    if side == 0:
        return np.ones(len(vertices), bool)
    return vertices[:, 0] * side > -band


def initial_masks(vertices, faces, indices, weights, joint_positions, group_list, joint_mirror):
    """Per group: (vertex indices [V_g] where the initial mask is > 0, initial values [V_g] in (0, 1]);
    ``joint_mirror`` [J] tells lateral joints (m(j) ≠ j), whose masks stay on their side."""
    graph = mesh_graph(faces, vertices)
    dom = dominant_joint(indices, weights)
    out = []
    for j, nb in group_list:
        side = own_side(vertices, joint_side(vertices, dom, j, joint_mirror[j] != j))
        seg = np.flatnonzero(np.isin(dom, nb) & side)
        dist = np.linalg.norm(vertices[seg] - joint_positions[j], axis=1)
        ring = seg[dist <= RING_SLACK * dist.min()]
        geo = dijkstra(graph, indices=ring, min_only=True)[seg]
        finite = np.isfinite(geo)
        d = geo / geo[finite].max()
        value = np.where(finite, 1.0 - d, 0.0)
        keep = value > 0
        out.append((seg[keep], value[keep]))
    return out
