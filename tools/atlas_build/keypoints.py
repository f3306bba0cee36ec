"""Keypoint regressors: each keypoint is a sparse convex combination of the model's joints
and/or template vertices, chosen once on the template (rules below) so that it can be
computed from any posed mesh. Index space: [0, J) joints, [J, J+V) vertices."""
import numpy as np

SIDES = {"L": "left", "R": "right"}
_FINGERS = [("thumb", ["finger1-1", "finger1-2", "finger1-3"]), ("index", ["finger2-1", "finger2-2", "finger2-3"]),
            ("middle", ["finger3-1", "finger3-2", "finger3-3"]), ("ring", ["finger4-1", "finger4-2", "finger4-3"]),
            ("pinky", ["finger5-1", "finger5-2", "finger5-3"])]
_HAND_POINTS = {"thumb": ["cmc", "mcp", "ip"], "index": ["mcp", "pip", "dip"],
                "middle": ["mcp", "pip", "dip"], "ring": ["mcp", "pip", "dip"], "pinky": ["mcp", "pip", "dip"]}
_MEDIAPIPE_FINGER = {"thumb": "thumb", "index": "index_finger", "middle": "middle_finger",
                     "ring": "ring_finger", "pinky": "pinky"}
# MediaPipe Face Mesh indices of the face landmarks that have a well-known counterpart.
FACE_MESH_INDEX = {"noseTip": 1, "chin": 152, "eyeOuterRight": 33, "eyeInnerRight": 133,
                   "eyeOuterLeft": 263, "eyeInnerLeft": 362, "mouthCornerRight": 61,
                   "mouthCornerLeft": 291, "upperLipInner": 13, "lowerLipInner": 14,
                   "upperEyelidRight": 159, "lowerEyelidRight": 145, "upperEyelidLeft": 386,
                   "lowerEyelidLeft": 374}


class Geometry:
    """What the rules look at: template vertices [V,3], dominant joint per vertex, joint
    names/positions, the eye vertex ranges and the expression displacement magnitudes."""

    def __init__(self, vertices, body_count, eye_ranges, weights_dense, names, parents, joints,
                 expr_idx, expr_basis, expr_names):
        self.v, self.body_count, self.eye_ranges = vertices, body_count, eye_ranges
        self.weights, self.parents = weights_dense, parents
        self.names, self.index, self.joints = names, {n: i for i, n in enumerate(names)}, joints
        self.motion = {}
        for name, offsets in zip(expr_names, expr_basis):
            m = np.zeros(len(vertices))
            m[expr_idx] = np.linalg.norm(offsets, axis=1)
            self.motion[name] = m

    def joint(self, name):
        return [(self.index[name], 1.0)]

    def vertex(self, i):
        return [(len(self.names) + int(i), 1.0)]

    def mean_of(self, indices):
        return [(len(self.names) + int(i), 1.0 / len(indices)) for i in indices]

    def region(self, joint, min_weight=0.5):
        """Body vertices skinned mostly (>= min_weight) to ``joint``."""
        w = self.weights[: self.body_count, self.index[joint]]
        return np.flatnonzero(w >= min_weight)

    def side_mask(self, indices, side):
        x = self.v[indices, 0]
        return indices[(x > 1e-4) if side == "L" else (x < -1e-4)]

    def most(self, indices, score):
        return self.vertex(indices[np.argmax(score(self.v[indices]))])


def fingertip(g, joint):
    """Vertex of the last phalanx farthest along its bone direction from the joint."""
    j = g.index[joint]
    axis = g.joints[j] - g.joints[g.parents[j]]
    region = g.region(joint)
    return g.most(region, lambda p: (p - g.joints[j]) @ axis)


def eye_landmarks(g, side):
    start, count = g.eye_ranges[side]
    eye = g.v[start : start + count]
    centre, radius = eye.mean(0), np.linalg.norm(eye - eye.mean(0), axis=1).max()
    body = np.arange(g.body_count)
    d = np.linalg.norm(g.v[body] - centre, axis=1)
    rim = body[(d < 1.25 * radius) & (g.v[body, 2] > centre[2])]
    lateral = g.v[rim, 0] * (1 if side == "L" else -1)
    lids = g.motion[f"eyeBlink{SIDES[side].title()}"]
    # Lower lid margin: below the pupil, within a third of a radius sideways, the highest point.
    below = rim[(g.v[rim, 1] < centre[1]) & (np.abs(g.v[rim, 0] - centre[0]) < radius / 3)]
    return {
        "inner": g.vertex(rim[np.argmin(lateral)]),
        "outer": g.vertex(rim[np.argmax(lateral)]),
        "pupil": g.vertex(start + np.argmax(eye[:, 2])),
        "upperLid": g.vertex(rim[np.argmax(lids[rim])]),
        "lowerLid": g.vertex(below[np.argmax(g.v[below, 1])]),
    }


def face_set(g):
    head = g.region("head", 0.3)
    jaw = g.region("jaw", 0.3)
    mid = lambda idx: idx[np.abs(g.v[idx, 0]) < 2e-3]
    face = np.arange(g.body_count)
    # The chin tip is the point of the jaw that jawOpen moves farthest (farthest from the hinge).
    out = {"noseTip": g.most(mid(head), lambda p: p[:, 2]),
           "chin": g.vertex(mid(jaw)[np.argmax(g.motion["jawOpen"][mid(jaw)])])}
    out["upperLipInner"] = g.vertex(mid(face)[np.argmax(g.motion["mouthRollUpper"][mid(face)])])
    out["lowerLipInner"] = g.vertex(mid(face)[np.argmax(g.motion["mouthRollLower"][mid(face)])])
    for side, word in SIDES.items():
        Word = word.title()
        e = eye_landmarks(g, side)
        out[f"eyeInner{Word}"], out[f"eyeOuter{Word}"] = e["inner"], e["outer"]
        out[f"pupil{Word}"] = e["pupil"]
        out[f"upperEyelid{Word}"], out[f"lowerEyelid{Word}"] = e["upperLid"], e["lowerLid"]
        out[f"mouthCorner{Word}"] = g.vertex(np.argmax(g.motion[f"mouthSmile{Word}"]))
        lateral = g.side_mask(face, side)
        out[f"browInner{Word}"] = g.vertex(lateral[np.argmax(g.motion["browInnerUp"][lateral])])
        out[f"browOuter{Word}"] = g.vertex(np.argmax(g.motion[f"browOuterUp{Word}"]))
        ear = g.side_mask(head, side)
        far = np.abs(g.v[ear, 0])
        out[f"ear{Word}"] = g.mean_of(ear[far > far.max() - 0.012])
    return out


def body_set(g):
    """The 33 BlazePose landmarks, in BlazePose order."""
    foot = {s: g.region(f"foot.{s}", 0.3) for s in "LR"}
    toes = {s: g.region(f"toes.{s}", 0.3) for s in "LR"}
    face = face_set(g)
    names, rows = ["nose"], [face["noseTip"]]
    for side in "LR":
        w = SIDES[side]
        names += [f"{w}_eye_inner", f"{w}_eye", f"{w}_eye_outer"]
        rows += [face[f"eyeInner{w.title()}"], face[f"pupil{w.title()}"], face[f"eyeOuter{w.title()}"]]
    names += ["left_ear", "right_ear", "mouth_left", "mouth_right"]
    rows += [face["earLeft"], face["earRight"], face["mouthCornerLeft"], face["mouthCornerRight"]]
    per_side = [("shoulder", "upperarm01"), ("elbow", "lowerarm01"), ("wrist", "wrist"),
                ("pinky", "finger5-1"), ("index", "finger2-1"), ("thumb", "finger1-3"),
                ("hip", "upperleg01"), ("knee", "lowerleg01"), ("ankle", "foot")]
    for part, joint in per_side:
        for side in "LR":
            names.append(f"{SIDES[side]}_{part}")
            rows.append(g.joint(f"{joint}.{side}"))
    for side in "LR":
        low = foot[side][g.v[foot[side], 1] < g.v[foot[side], 1].min() + 0.03]
        names.append(f"{SIDES[side]}_heel")
        rows.append(g.most(low, lambda p: -p[:, 2]))
    for side in "LR":
        names.append(f"{SIDES[side]}_foot_index")
        rows.append(g.most(toes[side], lambda p: p[:, 2]))
    return names, rows


def hand_set(g, side):
    """The 21 MediaPipe hand landmarks of one hand, in MediaPipe order."""
    names, rows = ["wrist"], [g.joint(f"wrist.{side}")]
    for finger, bones in _FINGERS:
        labels = _HAND_POINTS[finger]
        prefix = _MEDIAPIPE_FINGER[finger]
        for label, bone in zip(labels, bones):
            names.append(f"{prefix}_{label}")
            rows.append(g.joint(f"{bone}.{side}"))
        names.append(f"{prefix}_tip")
        rows.append(fingertip(g, f"{bones[-1]}.{side}"))
    return names, rows


def to_csr(rows):
    """(indptr [K+1] int32, indices [nnz] int32, weights [nnz] float32) of sparse rows."""
    indptr = np.cumsum([0] + [len(r) for r in rows]).astype(np.int32)
    indices = np.array([i for r in rows for i, _ in r], dtype=np.int32)
    weights = np.array([w for r in rows for _, w in r], dtype=np.float32)
    return indptr, indices, weights


def keypoint_sets(g):
    """Name -> (landmark names, sparse rows) for body, leftHand, rightHand and face."""
    face = face_set(g)
    face_names = sorted(face)
    return {
        "body": body_set(g),
        "leftHand": hand_set(g, "L"),
        "rightHand": hand_set(g, "R"),
        "face": (face_names, [face[n] for n in face_names]),
    }
