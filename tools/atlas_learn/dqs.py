"""Training targets for the pose correctives: dual-quaternion skinning (DQS), and registered meshes.

Why DQS (docs/training.md): it is a closed-form per-pose deformation driven by the same skeleton and
skin weights that LBS cannot represent (it blends rigid motions, not matrices), and it removes exactly
LBS's known artefacts: the volume loss of bent elbows and knees and the candy-wrapper collapse under
twist. It is cheap (no solve per pose) and deterministic. Its own artefact, a slight bulge on the
outside of a strongly bent joint, is what the correctives then learn too.

A corrective is an offset in the rest pose (paper eq. 1), so a posed target x* becomes the rest-space
offset that LBS maps onto it: x_i = A_i x̃_i + b_i with A_i = Σ_k w_ik G_k[:3,:3], hence
δ_i = A_i⁻¹ (x*_i − LBS(x̃)_i).
"""
import numpy as np

from tools.atlas_ref import forward as fw


def rest_world(model):
    """[J,4,4] the rest skeleton T_j(0)."""
    p = fw.identity_params(model)
    return fw.forward_kinematics(model.parents, fw.local_transforms(model, np.zeros(len(p["attribute_offsets"])),
                                                                     p["rotations"], p["translation"]))


def skinning_transforms(model, rest, rotations):
    """[J,4,4] G_j for one pose [J,3] (zero attributes, no translation)."""
    zero = np.zeros(len(model.meta["skeletalAttributes"]))
    world = fw.forward_kinematics(model.parents, fw.local_transforms(model, zero, rotations, np.zeros(3)))
    return fw.skinning_transforms(world, rest)


def quaternion_of(r):
    """[...,3,3] rotations -> [...,4] unit quaternions (w, x, y, z)."""
    w = np.sqrt(np.maximum(1.0 + r[..., 0, 0] + r[..., 1, 1] + r[..., 2, 2], 1e-12)) / 2
    x = np.sqrt(np.maximum(1.0 + r[..., 0, 0] - r[..., 1, 1] - r[..., 2, 2], 0)) / 2
    y = np.sqrt(np.maximum(1.0 - r[..., 0, 0] + r[..., 1, 1] - r[..., 2, 2], 0)) / 2
    z = np.sqrt(np.maximum(1.0 - r[..., 0, 0] - r[..., 1, 1] + r[..., 2, 2], 0)) / 2
    x = np.copysign(x, r[..., 2, 1] - r[..., 1, 2])
    y = np.copysign(y, r[..., 0, 2] - r[..., 2, 0])
    z = np.copysign(z, r[..., 1, 0] - r[..., 0, 1])
    q = np.stack([w, x, y, z], axis=-1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _qmul(a, b):
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def dual_quaternions(g):
    """[J,4,4] rigid transforms -> real [J,4] and dual [J,4] parts."""
    real = quaternion_of(g[:, :3, :3])
    t = np.concatenate([np.zeros((len(g), 1)), g[:, :3, 3]], axis=1)
    return real, 0.5 * _qmul(t, real)


def dqs(vertices, indices, weights, g):
    """[V,3] dual-quaternion skinned vertices (Kavan et al. 2007), hemisphere-aligned to each vertex's
    first influence."""
    real, dual = dual_quaternions(g)
    qr, qd = real[indices], dual[indices]
    sign = np.sign(np.sum(qr * qr[:, :1], axis=-1, keepdims=True))
    sign[sign == 0] = 1
    br = np.sum(weights[..., None] * sign * qr, axis=1)
    bd = np.sum(weights[..., None] * sign * qd, axis=1)
    n = np.linalg.norm(br, axis=1, keepdims=True)
    br, bd = br / n, bd / n
    w, v = br[:, :1], br[:, 1:]
    x = vertices + 2 * np.cross(v, np.cross(v, vertices) + w * vertices)
    t = 2 * (w * bd[:, 1:] - bd[:, :1] * v + np.cross(v, bd[:, 1:]))
    return x + t


def blended_linear(indices, weights, g):
    """[V,3,3] A_i = Σ w_ik G_k[:3,:3] and [V,3] b_i: the LBS map x_i = A_i x̃_i + b_i."""
    blended = np.einsum("vk,vkab->vab", weights, g[indices])
    return blended[:, :3, :3], blended[:, :3, 3]


def rest_offsets(a, b, rest, target):
    """[V,3] δ = A⁻¹ (x* − (A x̃ + b)): the rest-space offset LBS maps onto ``target``."""
    lbs = np.einsum("vab,vb->va", a, rest) + b
    return np.linalg.solve(a, (target - lbs)[..., None])[..., 0]


def dqs_targets(model, poses, vertex_count):
    """[N,V',3] float32 rest-space offsets that make LBS reproduce DQS, for the first ``vertex_count``
    vertices (the body), over poses [N,J,3]."""
    t = model.t
    rest = rest_world(model)
    x = t["template.vertices"][:vertex_count]
    idx, w = t["skin.indices"][:vertex_count].astype(np.int64), t["skin.weights"][:vertex_count]
    out = np.empty((len(poses), vertex_count, 3), np.float32)
    for n, theta in enumerate(poses):
        g = skinning_transforms(model, rest, theta)
        a, b = blended_linear(idx, w, g)
        out[n] = rest_offsets(a, b, x, dqs(x, idx, w, g))
    return out


def registration_targets(model, path, vertex_count):
    """Poses [N,J,3] and rest-space offsets [N,V',3] from registered posed meshes (docs/training.md,
    "Registered meshes"): an .npz with ``poses`` [N,J,3] XYZ Euler radians and ``vertices`` [N,V,3]
    posed vertices in metres on the model's topology, the template's identity, root translation 0;
    optional ``rest`` [N,V,3] each registration's own un-posed surface (default: the template)."""
    data = np.load(path)
    poses, verts = np.asarray(data["poses"], np.float64), np.asarray(data["vertices"], np.float64)
    joints, vertices = len(model.parents), len(model.t["template.vertices"])
    if poses.ndim != 3 or poses.shape[1:] != (joints, 3):
        raise ValueError(f"{path}: poses must be [N,{joints},3], got {list(poses.shape)}")
    if verts.shape != (len(poses), vertices, 3):
        raise ValueError(f"{path}: vertices must be [{len(poses)},{vertices},3], got {list(verts.shape)}")
    rests = np.asarray(data["rest"], np.float64) if "rest" in data else None
    if rests is not None and rests.shape != verts.shape:
        raise ValueError(f"{path}: rest must be like vertices, got {list(rests.shape)}")
    if not (np.isfinite(poses).all() and np.isfinite(verts).all()):
        raise ValueError(f"{path}: non-finite values")
    t = model.t
    rest = rest_world(model)
    idx, w = t["skin.indices"][:vertex_count].astype(np.int64), t["skin.weights"][:vertex_count]
    out = np.empty((len(poses), vertex_count, 3), np.float32)
    for n, theta in enumerate(poses):
        x = (rests[n] if rests is not None else t["template.vertices"])[:vertex_count]
        a, b = blended_linear(idx, w, skinning_transforms(model, rest, theta))
        out[n] = rest_offsets(a, b, x, verts[n, :vertex_count])
    return poses, out
