"""Skin weights: MakeHuman's ``weights.default.json`` merged onto the kept joints.

A removed bone's weights go to its nearest kept ancestor (toe bones to ``toes``), as anny's
``_filter_rig`` does; then each vertex keeps its 8 largest influences, renormalised.
"""
import numpy as np

from .skeleton import source_bone

MAX_INFLUENCES = 8


def kept_target(rig, bone, kept):
    """Kept joint that inherits ``bone``'s weights."""
    if bone.startswith("toe") and "." in bone:
        return source_bone(bone, bone)
    while bone not in kept:
        bone = rig[bone]["parent"]
    return bone


def dense_weights(rig, weights, names, model_to_full):
    """[V, J] merged weights of the model's vertices (rows not yet normalised)."""
    kept = {n: i for i, n in enumerate(names)}
    full_to_model = np.full(model_to_full.max() + 1, -1)
    full_to_model[model_to_full] = np.arange(len(model_to_full))
    dense = np.zeros((len(model_to_full), len(names)))
    for bone, pairs in weights.items():
        j = kept[kept_target(rig, bone, kept)]
        pairs = np.asarray(pairs, dtype=np.float64).reshape(-1, 2)
        full = pairs[:, 0].astype(np.int64)
        inside = full < len(full_to_model)
        rows = full_to_model[full[inside]]
        ok = rows >= 0
        np.add.at(dense, (rows[ok], j), pairs[inside, 1][ok])
    return dense


def rigid_rows(dense, rows, joint):
    """Drive ``rows`` (e.g. an eyeball) by ``joint`` alone."""
    dense = dense.copy()
    dense[rows] = 0.0
    dense[rows, joint] = 1.0
    return dense


def top_influences(dense, count=MAX_INFLUENCES):
    """Keep each row's ``count`` largest weights (ties: lower joint index first), renormalised.

    Returns indices [V,count] (uint16; padding slots point at joint 0 with weight 0),
    weights [V,count] (float64, rows sum to 1, sorted by decreasing weight) and the weight
    mass dropped per vertex (fraction of the row's total before truncation)."""
    total = dense.sum(axis=1)
    if np.any(total <= 0):
        raise ValueError(f"{int(np.sum(total <= 0))} vertices have no skin weight")
    normalised = dense / total[:, None]
    order = np.lexsort((np.broadcast_to(np.arange(dense.shape[1]), dense.shape), -normalised), axis=1)[:, :count]
    w = np.take_along_axis(normalised, order, axis=1)
    kept_mass = w.sum(axis=1)
    idx = np.where(w > 0, order, 0)
    return idx.astype(np.uint16), w / kept_mass[:, None], 1.0 - kept_mass


def mirror_consistent(dense, vertex_mirror, joint_mirror, lateral):
    """Top influences that respect left/right symmetry: right-side vertices (lateral < 0) copy
    their left twin's choice with mirrored joints, and a midline vertex whose 8 influences are
    not closed under mirroring drops the unpaired ones (a tie between a left and a right joint
    at the cut-off would otherwise be broken one-sidedly)."""
    idx, w, lost = top_influences(dense)
    for v in np.flatnonzero(vertex_mirror == np.arange(len(dense))):
        keep = [k for k in range(idx.shape[1]) if w[v, k] > 0 and joint_mirror[idx[v, k]] in idx[v, w[v] > 0]]
        if len(keep) < int(np.sum(w[v] > 0)):
            row = np.zeros(dense.shape[1])
            row[idx[v, keep]] = dense[v, idx[v, keep]]
            idx[v], w[v], _ = top_influences(row[None])
            lost[v] = 1.0 - row.sum() / dense[v].sum()
    right = np.flatnonzero(lateral < 0)
    idx[right] = joint_mirror[idx[vertex_mirror[right]]].astype(np.uint16)
    w[right], lost[right] = w[vertex_mirror[right]], lost[vertex_mirror[right]]
    idx[w == 0] = 0
    return idx, w, lost
