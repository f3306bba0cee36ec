"""CMU clips retargeted onto the model's (MakeHuman) skeleton, and mirrored.

Method (docs/training.md, "Retargeting"): every model joint j that has a CMU counterpart b takes b's
world rotation change, ``E_j = W_b · S_b``; a joint without one keeps its parent's (``E_j = E_parent``,
zero local rotation). ``S_b`` is the smallest rotation taking the model bone's rest direction (the
joint frame's +Y) onto the CMU bone's rest direction, for the limbs only, whose rest poses differ (CMU
stands in a T-pose with straight legs apart, the model in an A-pose); the trunk, neck, head and feet
stand neutrally in both rests, so there ``S_b = I``. With ``M_j0`` the model's rest world rotations,
``M_j = E_j M_j0`` and the FK ``M_j = M_p R(θ_j) R(θ̄_j)`` give the local pose
``R(θ_j) = M_p0ᵀ E_pᵀ E_j M_p0``, read back as XYZ Euler angles.
"""
import numpy as np
from scipy.spatial.transform import Rotation

from tools.atlas_build.rotations import matrix_to_euler_xyz

from . import cmu

# model joint -> (CMU bone, alignment): None keeps S = I; ("dir", joint, bone) aligns the rest
# direction of ``joint`` with ``bone``'s; ("hinge", joint, bone, hinge joint, hinge bone) also aligns the
# hinge axis of the elbow, knee or wrist (CMU's x axis of the hinge bone), so that a CMU flexion stays
# the model's flexion; the forearm's twist joint takes the hand's frame, the feet the shank's.
JOINT_MAP = {
    "root": ("root", None),
    "spine05": ("lowerback", None),
    "spine03": ("upperback", None),
    "spine01": ("thorax", None),
    "neck01": ("lowerneck", None),
    "neck03": ("upperneck", None),
    "head": ("head", None),
    "clavicle.L": ("lclavicle", ("dir", "clavicle.L", "lclavicle")),
    "upperarm01.L": ("lhumerus", ("hinge", "upperarm01.L", "lhumerus", "lowerarm01.L", "lradius")),
    "lowerarm01.L": ("lradius", ("hinge", "lowerarm01.L", "lradius", "lowerarm01.L", "lradius")),
    "lowerarm02.L": ("lwrist", ("hinge", "lowerarm01.L", "lradius", "wrist.L", "lhand")),
    "wrist.L": ("lhand", ("hinge", "wrist.L", "lhand", "wrist.L", "lhand")),
    "upperleg01.L": ("lfemur", ("hinge", "upperleg01.L", "lfemur", "lowerleg01.L", "ltibia")),
    "lowerleg01.L": ("ltibia", ("hinge", "lowerleg01.L", "ltibia", "lowerleg01.L", "ltibia")),
    "foot.L": ("lfoot", ("hinge", "lowerleg01.L", "ltibia", "lowerleg01.L", "ltibia")),
    "toes.L": ("ltoes", ("hinge", "lowerleg01.L", "ltibia", "lowerleg01.L", "ltibia")),
}
# (joint, child): the child, which CMU does not have, takes half of the joint's rotation ("chain", for
# the spine and neck) or half of its twist about the bone ("twist", for the limbs' twist joints)
SPLITS = [("spine05", "spine04", "chain"), ("spine03", "spine02", "chain"), ("neck01", "neck02", "chain"),
          ("upperarm01.L", "upperarm02.L", "twist"), ("upperleg01.L", "upperleg02.L", "twist")]


CMU_LEFT = {"lclavicle", "lhumerus", "lradius", "lwrist", "lhand", "lfemur", "ltibia", "lfoot", "ltoes"}


def _right(name):
    if name.endswith(".L"):
        return name[:-2] + ".R"
    return "r" + name[1:] if name in CMU_LEFT else name


def full_map():
    """JOINT_MAP with the right side added."""
    out = dict(JOINT_MAP)
    for joint, (bone, align) in JOINT_MAP.items():
        if joint.endswith(".L"):
            out[_right(joint)] = (_right(bone), tuple(_right(a) for a in align) if align else None)
    return out


def full_splits():
    """SPLITS with the right side added."""
    return SPLITS + [(_right(a), _right(b), k) for a, b, k in SPLITS if a.endswith(".L")]


def smallest_rotation(a, b):
    """[3,3] rotation of least angle taking unit direction ``a`` to ``b``."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    v, c = np.cross(a, b), float(a @ b)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1.0 + c)


def frame_alignment(d_from, h_from, d_to, h_to):
    """[3,3] rotation taking direction d_from to d_to and the hinge h_from (made orthogonal to d) to h_to."""
    def frame(d, h):
        d = d / np.linalg.norm(d)
        h = h - (h @ d) * d
        h /= np.linalg.norm(h)
        return np.stack([d, h, np.cross(d, h)], axis=1)
    return frame(d_to, h_to) @ frame(d_from, h_from).T


def alignment(align, skeleton, joint_names, rest_world_rot, hinges):
    """S_b of one JOINT_MAP entry (see the module docstring)."""
    if align is None:
        return np.eye(3)
    d_mh = rest_world_rot[joint_names.index(align[1])][:, 1]
    d_cmu = skeleton.bones[align[2]].direction
    if align[0] == "dir":
        return smallest_rotation(d_mh, d_cmu)
    h_mh = hinges[align[3]]
    h_cmu = cmu.zyx_matrix(skeleton.bones[align[4]].axis)[:, 0]
    return frame_alignment(d_mh, h_mh, d_cmu, h_cmu)


def split(local, rest_rot, joint_names, splits):
    """Moves half of a joint's rotation (or of its twist) to its CMU-less child; ``local`` [J,F,3,3]
    are the local pose rotations R(θ_j) (the child's is the identity before), in place."""
    for a, b, kind in splits:
        ia, ib = joint_names.index(a), joint_names.index(b)
        rot = Rotation.from_matrix(local[ia])
        if kind == "chain":
            half = Rotation.from_rotvec(rot.as_rotvec() / 2).as_matrix()
            local[ia] = half
        else:
            u = rest_rot[ia][:, 1]
            q = rot.as_quat()  # x y z w
            twist = np.concatenate([(q[:, :3] @ u)[:, None] * u, q[:, 3:]], axis=1)
            twist /= np.maximum(np.linalg.norm(twist, axis=1, keepdims=True), 1e-12)
            half = Rotation.from_rotvec(Rotation.from_quat(twist).as_rotvec() / 2).as_matrix()
            local[ia] = local[ia] @ np.swapaxes(half, -1, -2)
        local[ib] = rest_rot[ia].T @ half @ rest_rot[ia]


def hinge_axes(world, names, parents, limits_module):
    """{joint: world axis about which it flexes positively} for the elbows and knees (rest pose)."""
    out = {}
    for name, motion in (("lowerarm01.L", "parent"), ("lowerleg01.L", "back"), ("wrist.L", "palm")):
        j = names.index(name)
        motions = limits_module.TABLE[name]
        order, signs = limits_module.axis_signs(j, motions, world, names, parents)
        i = [m[0] for m in motions].index(motion)
        h = world[parents[j], :3, order[i]] * signs[i]
        out[name] = h
        out[_right(name)] = -h * np.array([-1.0, 1.0, 1.0])
    return out


def retarget(skeleton, motion, joint_names, parents, rest_world_rot, rest_rot, hinges):
    """[F,J,3] XYZ Euler poses of the model from one CMU clip.

    ``rest_world_rot`` [J,3,3]: the model's rest world rotations M_j0; ``rest_rot`` [J,3,3] its rest
    rotations R(θ̄_j); ``hinges``: {joint: world axis about which it flexes positively}."""
    world = cmu.world_rotations(skeleton, motion)
    frames = len(motion["root"])
    mapping = full_map()
    delta = np.empty((len(joint_names), frames, 3, 3))
    for j, name in enumerate(joint_names):
        if name in mapping:
            bone, align = mapping[name]
            delta[j] = world[bone] @ alignment(align, skeleton, joint_names, rest_world_rot, hinges)
        else:
            delta[j] = delta[parents[j]] if parents[j] >= 0 else np.eye(3)
    local = np.empty_like(delta)
    for j in range(len(joint_names)):
        p = parents[j]
        if p < 0:
            local[j] = delta[j]
        else:
            m_p0 = rest_world_rot[p]
            local[j] = m_p0.T @ np.swapaxes(delta[p], -1, -2) @ delta[j] @ m_p0
    split(local, rest_rot, joint_names, full_splits())
    return np.stack([matrix_to_euler_xyz(local[j]) for j in range(len(joint_names))], axis=1)


def mirror_poses(theta, mirror):
    """[F,J,3] mirror images: θ'_j = (θx, −θy, −θz) of the twin joint (docs/model-format.md)."""
    return theta[:, mirror] * np.array([1.0, -1.0, -1.0])


def load_clips(data_dir, joint_names, parents, rest_world_rot, rest_rot, hinges, stride):
    """{clip id: [F,J,3]} every CMU clip under ``data_dir``/subjects, every ``stride``-th frame."""
    clips = {}
    for asf in sorted((data_dir / "subjects").glob("*/*.asf")):
        skeleton = cmu.read_asf(asf)
        for amc in sorted(asf.parent.glob("*.amc")):
            motion = cmu.read_amc(amc, skeleton, stride)
            clips[amc.stem] = retarget(skeleton, motion, joint_names, parents, rest_world_rot, rest_rot, hinges)
    return clips
