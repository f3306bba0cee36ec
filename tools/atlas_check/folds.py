"""Measurement 3: faces that skeleton edits turn inside out, at the base level and at ``ultra``.

Definition. Each quad (v0, v1, v2, v3) has four corner triangles (v_{c-1}, v_c, v_{c+1}), c = 0..3; their
normals (v_{c+1} − v_c) × (v_{c-1} − v_c) point out of the body on the template (the faces are
counter-clockwise seen from outside). A quad is *inverted* when any corner's normal on the edited body has
a non-positive dot product with the same corner's normal on the template, i.e. the signed volume
det[e1, e2, n_rest] of that corner is ≤ 0. Why corners and the template's normals: the four corners are
both triangulations of the quad (a renderer picks one, subdivision sees all four), so a quad that folds
along either diagonal, or crosses into a bow-tie, is caught; and at θ = 0 every skinning transform G_j is a
scale plus a translation (no rotation), so an edited body's corner may only turn away from its template
normal by folding. On the template the smallest corner triangle has 13 % of its quad's area, so no corner
is close to degenerate and a flip is not rounding. A second, weaker count is reported beside it: the quad's
area normal (v2 − v0) × (v3 − v1) against the template's (the definition behind the figures of issue 11,
which it reproduces); a quad can fold along a diagonal while its area normal still points out, so the
corner count is never smaller and is the one the goal of 0 is held to.

Bodies (θ = 0, the mean surface, skin as the reference's LBS): skeleton-prior bodies (β^k uniform in ±2.5
for every skeleton component, ℓ = Σ β^k K_n clamped to the attribute ranges as the rig clamps it, so the
bodies the app can show; the same bodies unclamped are counted beside them, ``unclamped*``: the box's
corners reach past the ranges, e.g. a foot length of ±6.4 cm against a slider of ±3.7), each attribute alone at
its ``min`` and at its ``max``, all attributes at their ``min``, all at their ``max``. ``ultra`` is two
Catmull-Clark steps of the rest surface skinned with that level's own weights (docs/model-format.md,
"Levels of detail"; tools/atlas_ref/subdivision.py).
"""
import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_ref import subdivision as sd
from tools.atlas_ref.subdivision import skin_matrix

PRIOR_RANGE = 2.5
BATCH = 32


def corner_normals(vertices, quads):
    """[..., F, 4, 3] corner-triangle normals of ``quads`` [F,4] on ``vertices`` [..., V, 3]."""
    p = vertices[..., quads, :]
    return np.cross(np.roll(p, -1, axis=-2) - p, np.roll(p, 1, axis=-2) - p)


def area_normals(vertices, quads):
    """[..., F, 3] area normals (v2 − v0) × (v3 − v1) of ``quads`` [F,4] on ``vertices`` [..., V, 3]."""
    p = vertices[..., quads, :]
    return np.cross(p[..., 2, :] - p[..., 0, :], p[..., 3, :] - p[..., 1, :])


def inverted_faces(rest_normals, vertices, quads):
    """[..., F] bool: quads of ``vertices`` [..., V, 3] with a corner turned against ``rest_normals`` [F,4,3]."""
    dots = np.einsum("...fcx,fcx->...fc", corner_normals(vertices, quads), rest_normals)
    return (dots <= 0).any(axis=-1)


def inverted_area_normals(rest_area_normals, vertices, quads):
    """[..., F] bool: quads of ``vertices`` [..., V, 3] whose area normal turned against ``rest_area_normals`` [F,3]."""
    return np.einsum("...fx,fx->...f", area_normals(vertices, quads), rest_area_normals) <= 0


def skin_batch(skin, rest, transforms):
    """[N, V, 3] LBS of one rest surface ``rest`` [V,3] by N sets of skinning transforms [N, J, 4, 4], as
    fw.linear_blend_skinning computes it (Σ_k ω_k G_k blended first), for N bodies in one sparse product."""
    n, joints = transforms.shape[:2]
    rows = transforms[:, :, :3, :].transpose(1, 0, 2, 3).reshape(joints, n * 12)
    blended = (skin @ rows).reshape(len(rest), n, 3, 4)
    return np.einsum("vnab,vb->nva", blended[..., :3], rest) + blended[..., 3].transpose(1, 0, 2)


def skinning_for(model, skeleton, attributes):
    """[N, J, 4, 4] rest-pose (θ = 0) skinning transforms of N bodies: coefficients [N, K], edits [N, A]."""
    joints = len(model.parents)
    out = []
    for beta, delta in zip(skeleton, attributes):
        world, rest = fw.joint_transforms(model, beta, delta, np.zeros((joints, 3)), np.zeros(3))
        out.append(fw.skinning_transforms(world, rest))
    return np.asarray(out)


def body_sets(model, prior_bodies, seed=0):
    """{set name: (skeleton [N,K], attributes [N,A], labels [N])} of the bodies the module docstring lists."""
    attrs = model.meta["skeletalAttributes"]
    count, k = len(attrs), model.meta["skeletonComponents"]
    lo, hi = np.array([a["min"] for a in attrs]), np.array([a["max"] for a in attrs])
    beta = np.random.default_rng(seed).uniform(-PRIOR_RANGE, PRIOR_RANGE, (prior_bodies, k))
    clamped = np.clip(beta @ model.t["skeleton.basis"][:k], lo, hi)
    single = np.concatenate([np.diag(lo), np.diag(hi)])
    labels = [f"{a['name']} min" for a in attrs] + [f"{a['name']} max" for a in attrs]
    names = [f"prior {i}" for i in range(prior_bodies)]
    return {
        "prior": (np.zeros((prior_bodies, k)), clamped, names),
        "priorUnclamped": (beta, np.zeros((prior_bodies, count)), names),
        "single": (np.zeros((2 * count, k)), single, labels),
        "extremes": (np.zeros((2, k)), np.stack([lo, hi]), ["all min", "all max"]),
    }


class Level:
    """One level's rest surface [V,3], quads [F,4], sparse skin [V,J] and template normals."""

    def __init__(self, rest, quads, skin):
        self.rest, self.quads, self.skin = rest, quads, skin
        self.rest_normals = corner_normals(rest, quads)
        self.rest_area_normals = area_normals(rest, quads)

    def count(self, transforms):
        """[N, 2] inverted quads (corners, area normals) of the bodies skinned by ``transforms`` [N, J, 4, 4]."""
        return np.array([(inverted_faces(self.rest_normals, x, self.quads).sum(),
                          inverted_area_normals(self.rest_area_normals, x, self.quads).sum())
                         for x in skin_batch(self.skin, self.rest, transforms)]).reshape(-1, 2)


def levels(model, names=("base", "ultra")):
    """{name: Level} of the mean body's rest surface (correctives at θ = 0 included, as the reference does)."""
    t, joints = model.t, len(model.parents)
    rest = fw.rest_vertices(model, np.zeros(model.meta["shapeComponents"]), np.zeros(len(model.meta["expressions"])))
    rest = rest + fw.pose_correctives(model, np.zeros((joints, 3)))
    quads = t["mesh.faces"].astype(np.int64)
    out = {}
    for lod in model.meta["lods"]:
        if lod["name"] not in names:
            continue
        steps = lod["subdivisions"]
        stencil, faces = sd.lod_stencil(quads, len(rest), steps)
        indices, weights = sd.lod_levels_skin(quads, len(rest), steps, t["skin.indices"], t["skin.weights"], joints)
        out[lod["name"]] = Level(stencil @ rest, faces, skin_matrix(indices, weights, joints))
    return out


def count_sets(model, level, sets):
    """{set name: [N, 2] inverted quads per body (corners, area normals)} on ``level`` for ``sets`` of
    ``body_sets``' form."""
    out = {}
    for name, (beta, delta, _) in sets.items():
        counts = [level.count(skinning_for(model, beta[i:i + BATCH], delta[i:i + BATCH]))
                  for i in range(0, len(beta), BATCH)]
        out[name] = np.concatenate(counts) if counts else np.zeros((0, 2), dtype=np.int64)
    return out


def summarise(counts, sets):
    """Figures of one level: prior (max, mean, bodies folded, total), single extremes (total and the
    non-zero ones by label), all min, all max."""
    prior = counts["prior"]
    labels = sets["single"][2]
    return {
        "priorBodies": int(len(prior)),
        "priorMax": int(prior.max()) if len(prior) else 0,
        "priorMean": float(prior.mean()) if len(prior) else 0.0,
        "priorFolded": int((prior > 0).sum()),
        "priorTotal": int(prior.sum()),
        "unclampedMax": int(counts["priorUnclamped"].max()) if len(prior) else 0,
        "unclampedMean": float(counts["priorUnclamped"].mean()) if len(prior) else 0.0,
        "unclampedFolded": int((counts["priorUnclamped"] > 0).sum()),
        "singleTotal": int(counts["single"].sum()),
        "single": {labels[i]: int(c) for i, c in enumerate(counts["single"]) if c > 0},
        "allMin": int(counts["extremes"][0]),
        "allMax": int(counts["extremes"][1]),
    }


def measure_folds(model, prior_bodies, ultra_prior_bodies, seed=0, level_names=("base", "ultra")):
    """Measurement 3 at each level of ``level_names``: {level: {"corners": figures, "areaNormals": figures}};
    ``ultra`` sees only the first ``ultra_prior_bodies`` of the prior bodies (the same ones as ``base``)
    and all the extremes."""
    out = {}
    for name, level in levels(model, level_names).items():
        bodies = prior_bodies if name == "base" else min(prior_bodies, ultra_prior_bodies)
        sets = body_sets(model, bodies, seed)
        counts = count_sets(model, level, sets)
        out[name] = {key: summarise({s: c[:, d] for s, c in counts.items()}, sets)
                     for d, key in enumerate(("corners", "areaNormals"))}
    return out
