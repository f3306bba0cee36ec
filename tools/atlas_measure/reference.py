"""Body measurements of a rest-pose mesh, written from docs/measurements.md's definitions without the
TypeScript code: numpy for the plane sections, a dictionary walk for their loops, scipy's Qhull for the
convex hulls. ``python -m tools.atlas_measure`` writes tests/fixtures/model/measurements.json, which
tests/node/measure_model.test.ts reads.
"""
import numpy as np
from scipy.spatial import ConvexHull

from tools.atlas_ref import forward as fw

# Spacing [m] of the planes the landmark scans try (docs/measurements.md, "Girths").
SCAN_STEP = 0.002
ACROMION_RADIUS = 0.015
SPINE = ("root", "spine05", "spine04", "spine03", "spine02", "spine01", "neck01")


def body_part(model):
    """(start, stop) of the body part's vertices and its faces [F,4]."""
    part = next(p for p in model.meta["mesh"]["parts"] if p["name"] == "body")
    faces = model.t["mesh.faces"].astype(np.int64)[part["faceStart"]:part["faceStart"] + part["faceCount"]]
    return part["vertexStart"], part["vertexStart"] + part["vertexCount"], faces


def triangles(faces):
    """[T,3] triangles of quads (a, b, c, d) → (a, b, c), (a, c, d); a triangle stored as (a, b, c, c)
    gives one."""
    tris = np.concatenate([faces[:, [0, 1, 2]], faces[:, [0, 2, 3]]])
    return tris[(tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 2] != tris[:, 0])]


def section_loops(x, tris, h):
    """Closed loops [[n,2] (x, z)] of the mesh ``x`` [V,3] cut by the plane y = h. A vertex counts as above
    the plane when y >= h; each crossing point is named by the mesh edge it lies on."""
    above = x[:, 1] >= h
    a = above[tris]
    cut = tris[a.any(1) & ~a.all(1)]
    links = {}
    point = {}
    for tri in cut:
        ends = []
        for i, j in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            if above[i] != above[j]:
                key = (min(i, j), max(i, j))
                if key not in point:
                    p, q = x[key[0]], x[key[1]]
                    t = (h - p[1]) / (q[1] - p[1])
                    point[key] = (p + t * (q - p))[[0, 2]]
                ends.append(key)
        links.setdefault(ends[0], []).append(ends[1])
        links.setdefault(ends[1], []).append(ends[0])
    loops, seen = [], set()
    for start in links:
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [n for n in links[cur] if n != prev and n not in seen]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            seen.add(cur)
            loop.append(cur)
        loops.append(np.array([point[k] for k in loop]))
    return loops


def inside(polygon, p):
    """Even-odd rule: is the point p [2] inside the polygon [n,2]?"""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    crosses = (a[:, 1] > p[1]) != (b[:, 1] > p[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (p[1] - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.sum(crosses & (xs > p[0])) % 2)


def spine_point(joints, names, h):
    """(x, z) of the spine polyline (root … neck01) at height h; below the root, the root's."""
    chain = np.array([joints[names.index(n)] for n in SPINE])
    for p, q in zip(chain[:-1], chain[1:]):
        if p[1] <= h <= q[1] and q[1] > p[1]:
            t = (h - p[1]) / (q[1] - p[1])
            return (p + t * (q - p))[[0, 2]]
    return chain[0][[0, 2]] if h < chain[0][1] else chain[-1][[0, 2]]


def torso_loop(x, tris, joints, names, h):
    """The section loop at y = h that holds the spine, or None."""
    axis = spine_point(joints, names, h)
    for loop in section_loops(x, tris, h):
        if len(loop) >= 3 and inside(loop, axis):
            return loop
    return None


def hull_perimeter(loop):
    """Perimeter [m] of the convex hull of the points [n,2] (for 2-D input Qhull's 'area' is it)."""
    return float(ConvexHull(loop).area)


def girth(x, tris, joints, names, h):
    loop = torso_loop(x, tris, joints, names, h)
    return None if loop is None else hull_perimeter(loop)


def bone_point(joints, names, a, b, h):
    p, q = joints[names.index(a)], joints[names.index(b)]
    t = (h - p[1]) / (q[1] - p[1])
    return (p + t * (q - p))[[0, 2]]


def landmarks(model):
    """Template landmarks: midline vertices, acromion pair, middle fingertips (body-part indices)."""
    start, stop, _ = body_part(model)
    x = model.t["template.vertices"][start:stop]
    mirror = model.t["mesh.mirror"].astype(np.int64)[start:stop] - start
    midline = np.flatnonzero(mirror == np.arange(stop - start))
    names = [j["name"] for j in model.meta["joints"]]
    world, _ = fw.joint_transforms(model, np.zeros(model.meta["skeletonComponents"]),
                                   np.zeros(len(model.meta["skeletalAttributes"])),
                                   np.zeros((len(names), 3)), np.zeros(3))
    g = world[names.index("upperarm01.L")][:3, 3]
    near = np.flatnonzero((np.abs(x[:, 0] - g[0]) < ACROMION_RADIUS) & (np.abs(x[:, 2] - g[2]) < ACROMION_RADIUS)
                          & (x[:, 1] > g[1]))
    left = int(near[np.argmax(x[near, 1])])
    tips = {}
    joints = len(names)
    for side, hand in (("L", "leftHand"), ("R", "rightHand")):
        row = model.meta["keypoints"][hand]["names"].index("middle_finger_tip")
        ip = model.t[f"keypoints.{hand}.indptr"]
        idx = model.t[f"keypoints.{hand}.indices"][ip[row]:ip[row + 1]].astype(np.int64)
        w = model.t[f"keypoints.{hand}.weights"][ip[row]:ip[row + 1]]
        tips[side] = int(idx[np.argmax(w)]) - joints - start
    return {"midline": midline, "acromion": (left, int(mirror[left])), "fingertips": tips}


def measure(model, params, marks=None):
    """Every measurement [m] and landmark height of the body ``params`` in the rest pose."""
    marks = marks or landmarks(model)
    names = [j["name"] for j in model.meta["joints"]]
    rest = dict(params, rotations=np.zeros((len(names), 3)), translation=np.zeros(3),
                expression=np.zeros(len(model.meta["expressions"])))
    out = fw.forward(model, rest)
    start, stop, faces = body_part(model)
    x = out["vertices"][start:stop]
    joints = out["world"][:, :3, 3]
    tris = triangles(faces - start)
    floor = x[:, 1].min()
    j = {n: joints[names.index(n)] for n in names}
    span = np.linalg.norm(j["upperarm01.L"] - j["upperarm01.R"])
    for s in "LR":
        tip = x[marks["fingertips"][s]]
        span += (np.linalg.norm(j[f"lowerarm01.{s}"] - j[f"upperarm01.{s}"])
                 + np.linalg.norm(j[f"wrist.{s}"] - j[f"lowerarm01.{s}"]) + np.linalg.norm(tip - j[f"wrist.{s}"]))
    crotch = x[marks["midline"], 1].min()
    # Chest: scanning down from the shoulder joints, the first plane whose torso loop holds neither upper arm.
    top = min(j["upperarm01.L"][1], j["upperarm01.R"][1])
    h = top - SCAN_STEP
    chest_h = None
    while h > crotch:
        loop = torso_loop(x, tris, joints, names, h)
        arms = [bone_point(joints, names, f"upperarm01.{s}", f"lowerarm01.{s}", h) for s in "LR"]
        if loop is not None and not any(inside(loop, a) for a in arms):
            chest_h = h
            break
        h -= SCAN_STEP
    # Hip: the largest torso girth from 1 cm above the crotch up to the spine04 joint.
    hip_h, hip = None, -1.0
    h = crotch + 0.01
    while h <= j["spine04"][1]:
        g = girth(x, tris, joints, names, h)
        if g is not None and g > hip:
            hip_h, hip = h, g
        h += SCAN_STEP
    # Waist: the smallest torso girth over the lumbar spine, from the spine04 joint up to the spine02 joint.
    waist_h, waist = None, np.inf
    h = j["spine04"][1]
    while h <= j["spine02"][1]:
        g = girth(x, tris, joints, names, h)
        if g is not None and g < waist:
            waist_h, waist = h, g
        h += SCAN_STEP
    return {
        "stature": float(x[:, 1].max() - floor),
        "shoulderWidth": float(np.linalg.norm(x[marks["acromion"][0]] - x[marks["acromion"][1]])),
        "armSpan": float(span),
        "inseam": float(crotch - floor),
        "chestGirth": girth(x, tris, joints, names, chest_h),
        "waistGirth": float(waist),
        "hipGirth": float(hip),
        "heights": {"chest": float(chest_h - floor), "waist": float(waist_h - floor), "hip": float(hip_h - floor)},
    }
