"""Measurement 4: pose correctives of one side's joint that reach the other side of the body.

For every lateral joint (name ending ``.L``/``.R`` or ``_l``/``_r``; +x is the body's left) alone at points
of its joint limits, B^p(θ) from the reference (fw.pose_correctives) is evaluated and the largest
displacement of the vertices lying more than ``MARGIN`` beyond the midline on the other side (template x) is
taken. Such a vertex carries no skin weight of that joint's chain, so the paper's sparse masks should leave
it exactly still. Points ("any point of the limits"): a ``GRID``³ grid over the joint's limit box (its 8
corners, edge, face and inner points), the 6 axis extremes (one angle at a limit, the others 0) and
``INTERIOR`` points drawn uniformly inside the box (seeded), duplicates removed (a DoF with lower = upper
collapses the grid).
"""
import numpy as np

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import Model

MARGIN = 0.05
THRESHOLD = 1e-3
INTERIOR = 16
GRID = 4  # values per axis, limits included: 64 points, the corners and the thirds of every edge
SIDES = {".L": 1.0, "_l": 1.0, ".R": -1.0, "_r": -1.0}


def side_of(name):
    """+1 for a left joint, -1 for a right one, 0 for the midline."""
    return next((sign for suffix, sign in SIDES.items() if name.endswith(suffix)), 0.0)


def limit_points(lower, upper, interior=INTERIOR, seed=0, grid=GRID):
    """[P,3] distinct angle triples: the box's ``grid``³ grid (corners first), axis extremes, then
    ``interior`` uniform samples."""
    lower, upper = np.asarray(lower, dtype=np.float64), np.asarray(upper, dtype=np.float64)
    corners = np.array([[(upper if (c >> d) & 1 else lower)[d] for d in range(3)] for c in range(8)])
    steps = np.linspace(lower, upper, max(grid, 2))
    lattice = np.stack(np.meshgrid(steps[:, 0], steps[:, 1], steps[:, 2], indexing="ij"), -1).reshape(-1, 3)
    axes = np.zeros((6, 3))
    for d in range(3):
        axes[2 * d, d], axes[2 * d + 1, d] = lower[d], upper[d]
    inside = np.random.default_rng(seed).uniform(lower, upper, (interior, 3))
    points = np.concatenate([corners, lattice, axes, inside])
    _, first = np.unique(points, axis=0, return_index=True)
    return points[np.sort(first)]


def cross_side(displacement, rest_x, side, margin=MARGIN, threshold=THRESHOLD):
    """(largest |displacement| [m], count above ``threshold``) over the vertices with ``rest_x`` [V] more than
    ``margin`` on the side opposite ``side`` (+1 left, -1 right); ``displacement`` [V,3]."""
    far = rest_x * side < -margin
    norms = np.linalg.norm(displacement[far], axis=1)
    if len(norms) == 0:
        return 0.0, 0
    return float(norms.max()), int((norms > threshold).sum())


def single_group(model, g):
    """``model`` with every pose-corrective group but ``g`` silenced (its rows of P zeroed), so that the
    reference's own B^p gives group g's share."""
    t = model.t
    start, stop = t["poseCorrectives.groupVertexStart"][g:g + 2].astype(np.int64)
    p = np.zeros_like(t["poseCorrectives.P"])
    p[start:stop] = t["poseCorrectives.P"][start:stop]
    return Model(model.meta, {**t, "poseCorrectives.P": p})


def group_shares(model, rotations, side, limit=THRESHOLD):
    """{group's joint name: largest other-side displacement [mm] of that group alone} for the groups above
    ``limit`` at ``rotations`` [J,3], largest first."""
    rest_x = model.t["template.vertices"][:, 0]
    names = model.joint_names
    shares = {}
    for g, joint in enumerate(model.meta["learned"]["poseCorrectives"]["joints"]):
        largest, _ = cross_side(fw.pose_correctives(single_group(model, g), rotations), rest_x, side)
        if largest > limit:
            shares[names[joint]] = largest * 1e3
    return dict(sorted(shares.items(), key=lambda item: -item[1]))


def measure_midline(model, interior=INTERIOR, seed=0, grid=GRID):
    """{joints: {name: {maxMm, verticesOver1mm, worstDegrees, groupsMm}}, worst} for every lateral joint;
    ``groupsMm``: each corrective group's own share at the worst point, for the joints above 1 mm (else
    empty)."""
    t = model.t
    if "poseCorrectives.P" not in t or "jointLimits.lower" not in t:
        return {"joints": {}, "worst": None, "note": "the model has no pose correctives or no joint limits"}
    rest_x = t["template.vertices"][:, 0]
    world, _ = fw.joint_transforms(model, np.zeros(model.meta["skeletonComponents"]),
                                   np.zeros(len(model.meta["skeletalAttributes"])),
                                   np.zeros((len(model.parents), 3)), np.zeros(3))
    out = {}
    for j, name in enumerate(model.joint_names):
        side = side_of(name)
        if side == 0:
            continue
        if world[j][0, 3] * side < 0:
            raise ValueError(f"joint {name} lies on the other side of the midline from its name")
        worst = (0.0, 0, None)
        for point in limit_points(t["jointLimits.lower"][j], t["jointLimits.upper"][j], interior, seed + j, grid):
            rotations = np.zeros((len(model.parents), 3))
            rotations[j] = point
            largest, over = cross_side(fw.pose_correctives(model, rotations), rest_x, side)
            if largest > worst[0]:
                worst = (largest, over, point)
        out[name] = {"maxMm": worst[0] * 1e3, "verticesOver1mm": worst[1],
                     "worstDegrees": None if worst[2] is None else np.degrees(worst[2]).round(2).tolist()}
        out[name]["groupsMm"] = {}
        if worst[0] > THRESHOLD:
            rotations = np.zeros((len(model.parents), 3))
            rotations[j] = worst[2]
            out[name]["groupsMm"] = group_shares(model, rotations, side)
    top = max(out, key=lambda n: out[n]["maxMm"]) if out else None
    return {"joints": out, "worst": top}


def worst_point(model, name, interior=INTERIOR, seed=0, grid=GRID):
    """([J,3] the pose of joint ``name`` alone at the point of its limits (``limit_points``) where its
    correctives move the other side most, largest displacement [m] there)."""
    j = model.joint_names.index(name)
    rest_x = model.t["template.vertices"][:, 0]
    best = (-1.0, None)
    lower, upper = model.t["jointLimits.lower"][j], model.t["jointLimits.upper"][j]
    for point in limit_points(lower, upper, interior, seed + j, grid):
        rotations = np.zeros((len(model.parents), 3))
        rotations[j] = point
        largest, _ = cross_side(fw.pose_correctives(model, rotations), rest_x, side_of(name))
        if largest > best[0]:
            best = (largest, rotations)
    return best[1], best[0]


def picture(models, labels, name, path, full_scale_mm=5.0, size=360):
    """Front and back views of each model's upper body in the rest pose, each face coloured by the largest
    corrective displacement of its vertices with joint ``name`` alone at its worst point of the limits
    (skin colour 0, red ``full_scale_mm`` and more); blue lines at x = ±MARGIN. Saved to ``path``."""
    from tools.atlas_build.render import frame_box, render, side_by_side

    images, names = [], []
    for model, label in zip(models, labels):
        rotations, largest = worst_point(model, name)
        body = model.meta["mesh"]["parts"][0]
        v = model.t["template.vertices"][:body["vertexCount"]]
        faces = model.t["mesh.faces"][:body["faceCount"]].astype(np.int64)
        moved = np.linalg.norm(fw.pose_correctives(model, rotations)[:len(v)], axis=1) * 1e3
        t = np.clip(moved[faces].max(axis=1) / full_scale_mm, 0, 1)[:, None]
        colors = (1 - t) * np.array([205.0, 180, 160]) + t * np.array([230.0, 20, 20])
        upper = v[v[:, 1] > np.percentile(v[:, 1], 55)]
        degrees = np.degrees(rotations[model.joint_names.index(name)]).round().astype(int).tolist()
        for flip, view in ((1.0, "front"), (-1.0, "back")):
            x = v * [flip, 1, flip]
            box = frame_box(upper * [flip, 1, flip], "front")
            lines = [((s * MARGIN, upper[:, 1].min(), 1.0), (s * MARGIN, upper[:, 1].max(), 1.0), (40, 90, 220))
                     for s in (-1, 1)]
            images.append(render(x, faces, "front", size=size, box=box, face_colors=colors, bones=lines))
            names.append(f"{label}, {view}\n{name} at {degrees} deg\nother side > 5 cm: {largest * 1e3:.1f} mm")
    side_by_side(images, names).save(path)


if __name__ == "__main__":
    import argparse

    from tools.atlas_ref.io import load_model

    parser = argparse.ArgumentParser(description="picture of one lateral joint's correctives at its worst point")
    parser.add_argument("--model", action="append", required=True, help="model folder (repeat to compare)")
    parser.add_argument("--label", action="append", required=True, help="one label per --model")
    parser.add_argument("--joint", default="clavicle.L")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    picture([load_model(m) for m in args.model], args.label, args.joint, args.out)
