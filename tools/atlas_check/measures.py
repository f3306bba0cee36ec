"""Measurement 2: body measurements on the mesh, and what each surface component at ±2.5σ does to them.

Definitions (body part of the mesh only; the eyeballs sit inside the head):
- stature: top of the head to the floor in the rest pose, max y − min y (the floor is the lowest sole point);
- inseam: crotch to floor in the rest pose: the lowest midline vertex (a vertex that is its own mirror twin,
  ``mesh.mirror[i] == i``) above the floor; between the legs the lowest midline point is the crotch;
- shoulder width: acromion to acromion in the rest pose, the distance between two landmark vertices chosen
  once on the template: the highest body vertex within ``ACROMION_RADIUS`` (in x and z) of the vertical line
  through the glenohumeral joint (upperarm01.L), i.e. the top of the shoulder over the humeral head, and its
  mirror twin;
- arm span: fingertip to fingertip in a T-pose, the x extent of the posed mesh. The T-pose is found once on
  the template skeleton: the shoulder (upperarm01), elbow (lowerarm01) and wrist of each side are rotated in
  turn, by the smallest rotation that points the next segment (elbow, wrist, then the middle fingertip
  vertex of the hand keypoints) along ±x. Every body is posed with those same angles (the surface never
  moves a joint, so the skeleton is the template's for all of them); the angles may lie outside the joint
  limits (a measuring pose, not a display pose), and the pose correctives they add are the same for every
  body, so they cancel in the changes reported.
"""
import numpy as np
from scipy.spatial.transform import Rotation

from tools.atlas_ref import forward as fw

ACROMION_RADIUS = 0.015
SWEEP_SIGMA = 2.5
# T-pose chain of each side: (the joint rotated, the joint its segment ends at or None for the fingertip).
ARM_CHAIN = (("upperarm01", "lowerarm01"), ("lowerarm01", "wrist"), ("wrist", None))


def body_range(model):
    """(start, stop) of the body part's vertices."""
    body = next(p for p in model.meta["mesh"]["parts"] if p["name"] == "body")
    return body["vertexStart"], body["vertexStart"] + body["vertexCount"]


def stature(body_vertices):
    """Top of the head to the floor [m] of a rest-pose body mesh [V,3]."""
    return float(body_vertices[:, 1].max() - body_vertices[:, 1].min())


def inseam(body_vertices, midline):
    """Crotch (lowest of the ``midline`` vertex indices) to floor [m] of a rest-pose body mesh [V,3]."""
    return float(body_vertices[midline, 1].min() - body_vertices[:, 1].min())


def landmark_distance(vertices, pair):
    """Distance [m] between the two vertices ``pair`` = (i, j) of ``vertices`` [V,3]."""
    return float(np.linalg.norm(vertices[pair[0]] - vertices[pair[1]]))


def arm_span(posed_body_vertices):
    """Fingertip to fingertip [m] of a T-posed body mesh [V,3]: its extent along x."""
    return float(np.ptp(posed_body_vertices[:, 0]))


def acromion_vertex(body_vertices, joint_position, radius=ACROMION_RADIUS):
    """Index of the highest vertex of ``body_vertices`` [V,3] within ``radius`` in x and z of the vertical
    line through ``joint_position`` [3]."""
    near = np.flatnonzero((np.abs(body_vertices[:, 0] - joint_position[0]) < radius)
                          & (np.abs(body_vertices[:, 2] - joint_position[2]) < radius)
                          & (body_vertices[:, 1] > joint_position[1]))
    if len(near) == 0:
        raise ValueError("no vertex above the shoulder joint within the acromion radius")
    return int(near[np.argmax(body_vertices[near, 1])])


def aligning_rotation(u, v):
    """[3,3] the smallest rotation taking the direction of ``u`` [3] to that of ``v`` [3]."""
    u, v = u / np.linalg.norm(u), v / np.linalg.norm(v)
    axis = np.cross(u, v)
    sin, cos = np.linalg.norm(axis), float(u @ v)
    if sin < 1e-12:
        if cos > 0:
            return np.eye(3)
        raise ValueError("opposite directions: the aligning rotation is not unique")
    return Rotation.from_rotvec(axis / sin * np.arctan2(sin, cos)).as_matrix()


def local_angles(parent_rotation, world_change, current):
    """XYZ Euler angles θ' of a joint so that its world frame turns by ``world_change`` [3,3] about itself:
    R(θ') = Pᵀ Q P R(θ) with P the parent's world rotation [3,3] and θ = ``current`` [3]."""
    r = parent_rotation.T @ world_change @ parent_rotation @ Rotation.from_euler("XYZ", current).as_matrix()
    return Rotation.from_euler("XYZ", Rotation.from_matrix(r).as_euler("XYZ")).as_euler("XYZ")


def _posed(model, rotations):
    params = fw.identity_params(model)
    params["rotations"] = rotations
    return fw.forward(model, params)


def t_pose(model):
    """[J,3] the measuring T-pose of the module docstring (template skeleton)."""
    names = model.joint_names
    rotations = np.zeros((len(names), 3))
    tip = fingertips(model)
    for side, target in ((".L", np.array([1.0, 0, 0])), (".R", np.array([-1.0, 0, 0]))):
        for joint, child in ARM_CHAIN:
            j = names.index(joint + side)
            out = _posed(model, rotations)
            start = out["world"][j][:3, 3]
            end = out["vertices"][tip[side]] if child is None else out["world"][names.index(child + side)][:3, 3]
            parent = out["world"][model.parents[j]][:3, :3]
            parent = parent / np.cbrt(np.linalg.det(parent))
            rotations[j] = local_angles(parent, aligning_rotation(end - start, target), rotations[j])
    return rotations


def fingertips(model):
    """{".L": vertex, ".R": vertex} of the hands' middle_finger_tip keypoints (vertex-based rows)."""
    joints = len(model.parents)
    out = {}
    for side, hand in ((".L", "leftHand"), (".R", "rightHand")):
        row = model.meta["keypoints"][hand]["names"].index("middle_finger_tip")
        indptr = model.t[f"keypoints.{hand}.indptr"]
        points = model.t[f"keypoints.{hand}.indices"][indptr[row]:indptr[row + 1]].astype(np.int64)
        weights = model.t[f"keypoints.{hand}.weights"][indptr[row]:indptr[row + 1]]
        point = int(points[np.argmax(weights)])
        if point < joints:
            raise ValueError(f"{hand} middle_finger_tip is a joint, not a mesh vertex")
        out[side] = point - joints
    return out


def landmarks(model):
    """Template-chosen landmarks: midline vertex indices and the acromion pair (left, right)."""
    start, stop = body_range(model)
    x = model.t["template.vertices"][start:stop]
    mirror = model.t["mesh.mirror"].astype(np.int64)[start:stop] - start
    midline = np.flatnonzero(mirror == np.arange(stop - start))
    world, _ = fw.joint_transforms(model, np.zeros(model.meta["skeletonComponents"]),
                                   np.zeros(len(model.meta["skeletalAttributes"])),
                                   np.zeros((len(model.parents), 3)), np.zeros(3))
    left = acromion_vertex(x, world[model.joint_names.index("upperarm01.L")][:3, 3])
    return {"midline": midline, "acromion": (left, int(mirror[left]))}


def measurements(rest_body, posed_body, marks):
    """{stature, armSpan, inseam, shoulderWidth} [m] of one body: rest-pose and T-posed body meshes [V,3]."""
    return {
        "stature": stature(rest_body),
        "armSpan": arm_span(posed_body),
        "inseam": inseam(rest_body, marks["midline"]),
        "shoulderWidth": landmark_distance(rest_body, marks["acromion"]),
    }


def component_sweep(model, sigma=SWEEP_SIGMA):
    """Each surface component alone at ±``sigma``: the template's measurements and, per component, the
    largest |change| of each measurement over the two signs [m]."""
    start, stop = body_range(model)
    marks = landmarks(model)
    pose = t_pose(model)
    params = fw.identity_params(model)
    params["rotations"] = pose
    world, rest = fw.joint_transforms(model, params["skeleton"], params["attribute_offsets"], pose, params["translation"])
    g = fw.skinning_transforms(world, rest)
    correctives = fw.pose_correctives(model, pose)
    t = model.t

    def measure(shape):
        x_rest = fw.rest_vertices(model, shape, params["expression"])
        x_posed = fw.linear_blend_skinning(x_rest + correctives, t["skin.indices"], t["skin.weights"], g)
        return measurements(x_rest[start:stop], x_posed[start:stop], marks)

    base = measure(np.zeros(model.meta["shapeComponents"]))
    changes = {key: [] for key in base}
    for n in range(model.meta["shapeComponents"]):
        shape = np.zeros(model.meta["shapeComponents"])
        worst = dict.fromkeys(base, 0.0)
        for sign in (-1.0, 1.0):
            shape[n] = sign * sigma
            for key, value in measure(shape).items():
                worst[key] = max(worst[key], abs(value - base[key]))
        for key in base:
            changes[key].append(worst[key])
    return {"template": base, "changes": changes, "sigma": sigma,
            "acromion": list(marks["acromion"]), "tPose": pose.tolist()}
