"""Measurement 5: poses inside the joint limits that put a limb through the torso, or a spike at the shoulder.

Poses are sampled inside the committed limits (``jointLimits.lower/upper`` [J,3]) of the left shoulder chain
(clavicle, shoulder01, upperarm01/02, lowerarm01) and hip chain (upperleg01/02, lowerleg01); the right side
is their mirror image (limits and mesh are mirror-symmetric) and is not sampled. Each joint alone at its box
corners, axis extremes, a grid and random points, then whole-chain combinations (every chain joint random
in its box, and the chain's main joint at a corner with the others random). The mean body is posed by the
reference (tools/atlas_ref, pose correctives included).

Torso test: a limb vertex (skin weight ≥ 0.5 on the limb's subtree: upperarm01 or upperleg01 and all below)
is *inside* the torso when it lies more than ``MARGIN`` behind the posed torso surface at its nearest torso
vertex (weight ≥ 0.5 on root, pelvis and spine), along that vertex's outward normal. This nearest-point sign
test is a local signed distance: it follows the torso's concavities (between the breasts, the spine's
groove), which a capsule or convex slices would fill, and it needs no closed mesh (the torso part is open at
the neck, arms and legs, so ray parity is not defined on it). The rest pose gives 0 inside; ``MARGIN``
(5 mm) keeps skin resting on skin (the armpit, the groin) from counting.

Spike: over the faces around the chain (a vertex with weight ≥ 0.05 on the chain), the largest edge stretch
(posed / rest length) and the largest fold between adjacent faces (the dihedral angle, degrees, minus the
rest angle of the same edge); a spike shows as both.
"""
import numpy as np
from scipy.spatial import cKDTree

from tools.atlas_ref import forward as fw

MARGIN = 0.005
RIM_RINGS = 1
CHAINS = {
    "shoulder": ("clavicle.L", "shoulder01.L", "upperarm01.L", "upperarm02.L", "lowerarm01.L"),
    "hip": ("upperleg01.L", "upperleg02.L", "lowerleg01.L"),
}
LIMB_ROOT = {"shoulder": "upperarm01.L", "hip": "upperleg01.L"}
# The trunk up to the neck and both shoulders' roots; a chain's own joints are taken out of it.
TORSO = ("root", "pelvis.L", "pelvis.R", "spine01", "spine02", "spine03", "spine04", "spine05", "neck01",
         "neck02", "neck03", "clavicle.L", "clavicle.R", "shoulder01.L", "shoulder01.R")


def subtree(parents, j):
    """[J] bool: joint ``j`` and all its descendants (parents precede children)."""
    mask = np.zeros(len(parents), bool)
    mask[j] = True
    for k in range(j + 1, len(parents)):
        mask[k] = mask[k] or (parents[k] >= 0 and mask[parents[k]])
    return mask


def weight_on(model, joints_mask, body):
    """[V'] sum of each body vertex's skin weights on the joints in ``joints_mask`` [J]."""
    idx, w = model.t["skin.indices"][:body].astype(np.int64), model.t["skin.weights"][:body]
    return (w * joints_mask[idx]).sum(axis=1)


def vertex_normals(x, faces):
    """[V,3] unit area-weighted normals of a quad mesh (``faces`` [F,4], counter-clockwise outward)."""
    n = np.cross(x[faces[:, 2]] - x[faces[:, 0]], x[faces[:, 3]] - x[faces[:, 1]])
    out = np.zeros_like(x)
    for k in range(4):
        np.add.at(out, faces[:, k], n)
    return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)


def edges_and_pairs(faces):
    """Unique edges [E,2] of a quad mesh and, for the edges shared by two faces, (edge [P], face a, face b)."""
    e = np.concatenate([faces[:, [k, (k + 1) % 4]] for k in range(4)])
    owner = np.tile(np.arange(len(faces)), 4)
    key = np.sort(e, axis=1)
    uniq, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    order = np.argsort(inverse, kind="stable")
    start = np.searchsorted(inverse[order], np.arange(len(uniq)))
    shared = np.flatnonzero(counts == 2)
    return uniq, (shared, owner[order[start[shared]]], owner[order[start[shared] + 1]])


def rim(region, faces, rings):
    """[V] bool: the vertices of ``region`` [V] within ``rings`` face rings of a vertex outside it."""
    out = ~region
    for _ in range(rings):
        touched = np.zeros_like(out)
        touched[faces[out[faces].any(axis=1)].reshape(-1)] = True
        out = out | touched
    return out & region


def face_normals(x, faces):
    """[F,3] unit normals of quads."""
    n = np.cross(x[faces[:, 2]] - x[faces[:, 0]], x[faces[:, 3]] - x[faces[:, 1]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)


class Check:
    """The torso and spike tests for one chain of one model (see the module docstring)."""

    def __init__(self, model, chain):
        self.model, self.chain = model, chain
        names, parents = model.joint_names, model.parents
        self.body = model.meta["mesh"]["parts"][0]["vertexCount"]
        faces = model.t["mesh.faces"][: model.meta["mesh"]["parts"][0]["faceCount"]].astype(np.int64)
        self.faces = faces
        self.limb = weight_on(model, subtree(parents, names.index(LIMB_ROOT[chain])), self.body) >= 0.5
        torso_mask = np.isin(np.arange(len(names)), [names.index(n) for n in TORSO if n not in CHAINS[chain]])
        self.torso = weight_on(model, torso_mask, self.body) >= 0.5
        self.rim = rim(self.torso, faces, RIM_RINGS)
        region = weight_on(model, np.isin(np.arange(len(names)), [names.index(n) for n in CHAINS[chain]]),
                           self.body) >= 0.05
        near = region[faces].any(axis=1)
        self.region_faces = faces[near]
        self.edges, (self.shared, self.fa, self.fb) = edges_and_pairs(self.region_faces)
        rest = self.posed(np.zeros((len(names), 3)))
        self.rest_length = np.linalg.norm(rest[self.edges[:, 0]] - rest[self.edges[:, 1]], axis=1)
        self.rest_fold = self.folds(rest)

    def posed(self, rotations):
        """[V',3] posed body vertices of the mean body at ``rotations`` [J,3] (correctives included)."""
        p = fw.identity_params(self.model)
        p["rotations"] = rotations
        return fw.forward(self.model, p)["vertices"][: self.body]

    def folds(self, x):
        """[P] dihedral angles (degrees) between the faces sharing each interior region edge."""
        n = face_normals(x, self.region_faces)
        return np.degrees(np.arccos(np.clip((n[self.fa] * n[self.fb]).sum(axis=1), -1, 1)))

    def measure(self, rotations):
        """{inside: limb vertices inside the torso, depthMm: the deepest, stretch: max edge stretch,
        foldDegrees: max dihedral increase over rest} at ``rotations`` [J,3]."""
        x = self.posed(rotations)
        torso = np.flatnonzero(self.torso)
        normals = vertex_normals(x, self.faces)[torso]
        _, nearest = cKDTree(x[torso]).query(x[self.limb])
        depth = -((x[self.limb] - x[torso][nearest]) * normals[nearest]).sum(axis=1)
        depth[self.rim[torso][nearest]] = 0.0  # nearer the torso's openings than its skin: outside
        stretch = np.linalg.norm(x[self.edges[:, 0]] - x[self.edges[:, 1]], axis=1) / self.rest_length
        return {"inside": int((depth > MARGIN).sum()), "depthMm": float(max(depth.max(), 0.0) * 1e3),
                "stretch": float(stretch.max()), "foldDegrees": float((self.folds(x) - self.rest_fold).max())}


def box_points(lower, upper, grid, random, rng):
    """[P,3] angle triples inside one joint's box: 8 corners, 6 axis extremes (others 0, clipped into the
    box), a ``grid``³ grid and ``random`` uniform points; duplicates removed."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    corners = np.array([[(upper if (c >> d) & 1 else lower)[d] for d in range(3)] for c in range(8)])
    axes = np.tile(np.clip(0.0, lower, upper), (6, 1))
    for d in range(3):
        axes[2 * d, d], axes[2 * d + 1, d] = lower[d], upper[d]
    g = np.stack(np.meshgrid(*[np.linspace(lower[d], upper[d], grid) for d in range(3)], indexing="ij"), -1)
    points = np.concatenate([corners, axes, g.reshape(-1, 3), rng.uniform(lower, upper, (random, 3))])
    _, first = np.unique(points.round(9), axis=0, return_index=True)
    return points[np.sort(first)]


def chain_poses(model, chain, grid=4, random=24, combos=64, seed=0):
    """[(label, rotations [J,3])] for ``chain``: each joint alone at its box_points, then ``combos`` poses
    with every chain joint uniform in its box, then each corner of the main joint (upperarm01, upperleg01)
    with the other chain joints random."""
    names, rng = model.joint_names, np.random.default_rng(seed)
    lo, up = model.t["jointLimits.lower"], model.t["jointLimits.upper"]
    joints = [names.index(n) for n in CHAINS[chain]]
    out = []
    for j in joints:
        for point in box_points(lo[j], up[j], grid, random, rng):
            theta = np.zeros((len(names), 3))
            theta[j] = point
            out.append((names[j], theta))
    for _ in range(combos):
        theta = np.zeros((len(names), 3))
        theta[joints] = rng.uniform(lo[joints], up[joints])
        out.append(("chain", theta))
    main = names.index(LIMB_ROOT[chain])
    for c in range(8):
        theta = np.zeros((len(names), 3))
        theta[joints] = rng.uniform(lo[joints], up[joints])
        theta[main] = [(up if (c >> d) & 1 else lo)[main, d] for d in range(3)]
        out.append(("chain, main joint at a corner", theta))
    return out


def measure_limits(model, grid=4, random=24, combos=64, seed=0):
    """{chain: {poses, posesInside, verticesInside (the most in one pose), depthMm, stretch, foldDegrees,
    worst: {joint, degrees [J',3] of the chain, ...its figures}, rest: the figures at rest}}."""
    if "jointLimits.lower" not in model.t:
        return {"note": "the model has no joint limits"}
    names = model.joint_names
    out = {}
    for chain in CHAINS:
        check = Check(model, chain)
        joints = [names.index(n) for n in CHAINS[chain]]
        rows = [(label, theta, check.measure(theta)) for label, theta in
                chain_poses(model, chain, grid, random, combos, seed)]
        worst = max(rows, key=lambda r: (r[2]["inside"], r[2]["depthMm"]))
        spike = max(rows, key=lambda r: r[2]["stretch"])
        summary = lambda r: {"pose": r[0], **r[2], "degrees": {  # noqa: E731
            names[j]: np.degrees(r[1][j]).round(1).tolist() for j in joints if np.any(r[1][j] != 0)}}
        out[chain] = {
            "poses": len(rows), "posesInside": sum(r[2]["inside"] > 0 for r in rows),
            "verticesInside": max(r[2]["inside"] for r in rows), "depthMm": max(r[2]["depthMm"] for r in rows),
            "stretch": max(r[2]["stretch"] for r in rows), "foldDegrees": max(r[2]["foldDegrees"] for r in rows),
            "worst": summary(worst), "worstStretch": summary(spike),
            "rest": check.measure(np.zeros((len(names), 3)))}
    return out
