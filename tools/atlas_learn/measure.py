"""Measurements of the learned parts for the model card (docs/model-card.md, "Learned parts")."""
import numpy as np

from tools.atlas_build.rotations import axis_angle_to_matrix, matrix_to_euler_xyz
from tools.atlas_ref import forward as fw

from . import dqs
from .nn import matrices_from_6d


def posed_error_mm(model, poses, offsets_mm, targets, vertex_count):
    """Mean posed-space distance (mm) between LBS(X̄ + offsets) and the targets' meshes over poses:
    ‖A_i (δ_pred − δ*)_i‖ with A_i the blended LBS matrix of each vertex."""
    rest = dqs.rest_world(model)
    idx, w = model.t["skin.indices"][:vertex_count].astype(np.int64), model.t["skin.weights"][:vertex_count]
    total = 0.0
    for theta, pred, target in zip(poses, offsets_mm, targets):
        a, _ = dqs.blended_linear(idx, w, dqs.skinning_transforms(model, rest, theta))
        diff = np.einsum("vab,vb->va", a, pred / 1000.0 - target)
        total += np.linalg.norm(diff, axis=1).mean()
    return float(total / len(poses) * 1000.0)


def triangles(faces):
    """[2F,3] triangles of quads."""
    return np.concatenate([faces[:, [0, 1, 2]], faces[:, [0, 2, 3]]])


def sphere_volume_inside(vertices, tris, center, radius, step=0.003):
    """Volume (m³) of the part of the closed mesh inside a sphere: points of a grid (spacing ``step``)
    inside the sphere are inside the mesh when a +x ray from them crosses it an odd number of times."""
    t = vertices[tris]
    g = np.arange(-radius, radius + step / 2, step)
    inside = 0
    ylo, yhi = t[:, :, 1].min(1), t[:, :, 1].max(1)
    zlo, zhi = t[:, :, 2].min(1), t[:, :, 2].max(1)
    for dy in g:
        for dz in g:
            r2 = radius**2 - dy**2 - dz**2
            if r2 < 0:
                continue
            y, z = center[1] + dy, center[2] + dz
            hit = (ylo <= y) & (yhi >= y) & (zlo <= z) & (zhi >= z)
            tt = t[hit]
            a, b, c = tt[:, 0], tt[:, 1], tt[:, 2]
            d = (b[:, 1] - a[:, 1]) * (c[:, 2] - a[:, 2]) - (c[:, 1] - a[:, 1]) * (b[:, 2] - a[:, 2])
            ok = np.abs(d) > 1e-18
            a, b, c, d = a[ok], b[ok], c[ok], d[ok]
            u = ((y - a[:, 1]) * (c[:, 2] - a[:, 2]) - (c[:, 1] - a[:, 1]) * (z - a[:, 2])) / d
            v = ((b[:, 1] - a[:, 1]) * (z - a[:, 2]) - (y - a[:, 1]) * (b[:, 2] - a[:, 2])) / d
            on = (u >= 0) & (v >= 0) & (u + v <= 1)
            xs = np.sort((a[:, 0] + u * (b[:, 0] - a[:, 0]) + v * (c[:, 0] - a[:, 0]))[on])
            half = np.sqrt(r2)
            px = np.arange(center[0] - half, center[0] + half, step) + step / 2
            crossings = len(xs) - np.searchsorted(xs, px, side="right")
            inside += int(np.sum(crossings % 2 == 1))
    return inside * step**3


def cross_section_area(vertices, tris, center, normal, radius):
    """Area (m²) of the mesh's cross-section by the plane (center, normal), triangles within ``radius``."""
    t = vertices[tris]
    near = np.all(np.linalg.norm(t - center, axis=2) < radius, axis=1)
    t = t[near]
    s = (t - center) @ normal
    total = 0.0
    nt = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    for k in range(len(t)):
        pts = []
        for i, j in ((0, 1), (1, 2), (2, 0)):
            if (s[k, i] > 0) != (s[k, j] > 0):
                f = s[k, i] / (s[k, i] - s[k, j])
                pts.append(t[k, i] + f * (t[k, j] - t[k, i]))
        if len(pts) != 2:
            continue
        p, q = pts
        if (q - p) @ np.cross(normal, nt[k]) < 0:
            p, q = q, p
        total += 0.5 * np.cross(p - center, q - center) @ normal
    return abs(total)


def flexion_pose(model, world, joint, hinge, degrees):
    """[J,3] pose that flexes ``joint`` about the world axis ``hinge`` until the anatomical flexion
    (180° minus the angle between the bones) is ``degrees``."""
    parents = model.parents
    a, b = world[parents[joint], :3, 1], world[joint, :3, 1]
    rest_flex = np.degrees(np.arccos(np.clip(a @ b, -1, 1)))
    r_world = axis_angle_to_matrix(hinge / np.linalg.norm(hinge), np.radians(degrees - rest_flex))
    m_p = world[parents[joint], :3, :3]
    theta = np.zeros((len(parents), 3))
    theta[joint] = matrix_to_euler_xyz(m_p.T @ r_world @ m_p)
    return theta


def twist_pose(model, world, joint, degrees):
    """[J,3] pose twisting ``joint`` about its own bone by ``degrees``."""
    m_p = world[model.parents[joint], :3, :3]
    r_world = axis_angle_to_matrix(world[joint, :3, 1], np.radians(degrees))
    theta = np.zeros((len(model.parents), 3))
    theta[joint] = matrix_to_euler_xyz(m_p.T @ r_world @ m_p)
    return theta


def meshes(model, theta, body):
    """Posed body vertices without correctives, with them, and the DQS target."""
    p = fw.identity_params(model)
    p["rotations"] = theta
    with_c = fw.forward(model, p)["vertices"][:body]
    rest = dqs.rest_world(model)
    x = model.t["template.vertices"][:body]
    idx, w = model.t["skin.indices"][:body].astype(np.int64), model.t["skin.weights"][:body]
    g = dqs.skinning_transforms(model, rest, theta)
    a, b = dqs.blended_linear(idx, w, g)
    lbs = np.einsum("vab,vb->va", a, x) + b
    return {"lbs": lbs, "correctives": with_c, "dqs": dqs.dqs(x, idx, w, g)}


def artefacts(model, names, hinges, body_faces, body):
    """Volume change (%) in a sphere about the elbow and knee at 120° flexion and the smallest forearm
    cross-section (% of rest) at 90° twist, for LBS, LBS + correctives and the DQS target."""
    world = dqs.rest_world(model)
    tris = triangles(body_faces)
    rest_x = model.t["template.vertices"][:body]
    out = {}
    for label, joint, radius in (("elbow", "lowerarm01.L", 0.06), ("knee", "lowerleg01.L", 0.08)):
        j = names.index(joint)
        center = world[j, :3, 3]
        v0 = sphere_volume_inside(rest_x, tris, center, radius)
        posed = meshes(model, flexion_pose(model, world, j, hinges[joint], 120.0), body)
        out[label] = {k: 100.0 * (sphere_volume_inside(x, tris, center, radius) / v0 - 1) for k, x in posed.items()}
        out[label]["radius"] = radius
    elbow, wrist = world[names.index("lowerarm01.L"), :3, 3], world[names.index("wrist.L"), :3, 3]
    axis = (wrist - elbow) / np.linalg.norm(wrist - elbow)
    posed = meshes(model, twist_pose(model, world, names.index("lowerarm02.L"), 90.0), body)
    ts = np.linspace(0.15, 0.85, 15)
    rest_area = [cross_section_area(rest_x, tris, elbow + s * (wrist - elbow), axis, 0.07) for s in ts]
    out["forearmTwist"] = {k: 100.0 * min(cross_section_area(x, tris, elbow + s * (wrist - elbow), axis, 0.07) / a0
                                          for s, a0 in zip(ts, rest_area)) for k, x in posed.items()}
    return out


def prior_metrics(decode_fn, encode_fn, held_features, joints, lower, upper, rng, samples=2000):
    """Held-out reconstruction error (mean geodesic degrees per joint), and the share of decoded random
    latents N(0, I) whose every joint (and every single joint value) lies inside the joint limits."""
    mean = encode_fn(held_features)
    rec = decode_fn(mean).reshape(len(held_features), len(joints), 6)
    r_true = matrices_from_6d(held_features.reshape(len(held_features), len(joints), 6))
    r_rec = matrices_from_6d(rec)
    cos = (np.einsum("...ij,...ij->...", r_true, r_rec) - 1) / 2
    error = float(np.degrees(np.arccos(np.clip(cos, -1, 1))).mean())
    z = rng.normal(size=(samples, mean.shape[1]))
    theta = matrix_to_euler_xyz(matrices_from_6d(decode_fn(z).reshape(samples, len(joints), 6)))
    ok = (theta >= lower[joints] - 1e-6) & (theta <= upper[joints] + 1e-6)
    return {"heldOutErrorDegrees": error, "samplesInsideLimits": float(ok.all(axis=(1, 2)).mean()),
            "valuesInsideLimits": float(ok.mean()), "samples": samples}, theta

