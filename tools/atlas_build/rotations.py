"""Rotation helpers shared by the build and the reference model.

Convention (docs/model-format.md): R(θ) = Rx(θx) · Ry(θy) · Rz(θz), radians — three.js
Euler order 'XYZ'. Arrays broadcast over leading dimensions.
"""
import numpy as np


def euler_xyz_to_matrix(theta):
    """[...,3] Euler angles -> [...,3,3] rotation matrices R = Rx Ry Rz."""
    theta = np.asarray(theta, dtype=np.float64)
    cx, cy, cz = np.cos(theta[..., 0]), np.cos(theta[..., 1]), np.cos(theta[..., 2])
    sx, sy, sz = np.sin(theta[..., 0]), np.sin(theta[..., 1]), np.sin(theta[..., 2])
    r = np.empty(theta.shape[:-1] + (3, 3))
    r[..., 0, 0] = cy * cz
    r[..., 0, 1] = -cy * sz
    r[..., 0, 2] = sy
    r[..., 1, 0] = cx * sz + sx * sy * cz
    r[..., 1, 1] = cx * cz - sx * sy * sz
    r[..., 1, 2] = -sx * cy
    r[..., 2, 0] = sx * sz - cx * sy * cz
    r[..., 2, 1] = sx * cz + cx * sy * sz
    r[..., 2, 2] = cx * cy
    return r


def matrix_to_euler_xyz(r):
    """[...,3,3] rotation -> [...,3] XYZ Euler angles (three.js ``setFromRotationMatrix``)."""
    r = np.asarray(r, dtype=np.float64)
    m13 = np.clip(r[..., 0, 2], -1.0, 1.0)
    y = np.arcsin(m13)
    regular = np.abs(m13) < 0.9999999
    x = np.where(regular, np.arctan2(-r[..., 1, 2], r[..., 2, 2]), np.arctan2(r[..., 2, 1], r[..., 1, 1]))
    z = np.where(regular, np.arctan2(-r[..., 0, 1], r[..., 0, 0]), 0.0)
    return np.stack([x, y, z], axis=-1)


def axis_angle_to_matrix(axis, angle):
    """Rodrigues' formula for a unit ``axis`` [3] and scalar ``angle``."""
    x, y, z = axis
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def blender_bone_matrix(head, tail, roll):
    """Blender's ``vec_roll_to_mat3``: the rest frame of a bone, local Y along head->tail,
    rolled by ``roll`` radians about it. Inputs are in Blender's Z-up axes."""
    nor = (tail - head) / np.linalg.norm(tail - head)
    x, y, z = nor
    theta = 1.0 + y
    theta_alt = x * x + z * z
    if theta > 6.1e-3 or theta_alt > (2.5e-4) ** 2:
        if theta <= 6.1e-3:
            theta = theta_alt * 0.5 + theta_alt * theta_alt * 0.125
        b = np.array([
            [1 - x * x / theta, x, -x * z / theta],
            [-x, y, -z],
            [-x * z / theta, z, 1 - z * z / theta],
        ])
    else:
        b = np.diag([-1.0, -1.0, 1.0])
    return axis_angle_to_matrix(nor, roll) @ b


def rotvec_to_matrix(rotvec):
    """[...,3] rotation vectors (axis * angle) -> [...,3,3], vectorised Rodrigues."""
    rotvec = np.asarray(rotvec, dtype=np.float64)
    angle = np.linalg.norm(rotvec, axis=-1)[..., None, None]
    x, y, z = rotvec[..., 0], rotvec[..., 1], rotvec[..., 2]
    zero = np.zeros_like(x)
    k = np.stack([zero, -z, y, z, zero, -x, -y, x, zero], axis=-1).reshape(rotvec.shape[:-1] + (3, 3))
    small = angle < 1e-12
    safe = np.where(small, 1.0, angle)
    a = np.where(small, 1.0, np.sin(safe) / safe)
    b = np.where(small, 0.5, (1 - np.cos(safe)) / safe**2)
    return np.eye(3) + a * k + b * (k @ k)


def matrix_to_rotvec(r):
    """[...,3,3] rotations -> [...,3] rotation vectors (angles below pi)."""
    r = np.asarray(r, dtype=np.float64)
    cos = np.clip((np.trace(r, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0)
    angle = np.arccos(cos)
    axis = np.stack([r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]], axis=-1)
    s = np.sin(angle)
    scale = np.where(s > 1e-12, angle / np.where(s > 1e-12, 2 * s, 1.0), 0.5)
    return axis * scale[..., None]
