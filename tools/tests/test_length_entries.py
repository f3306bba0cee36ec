"""Bone lengths spread over their whole segment (issue 11 item 2(a); ``attributes.length*`` tensors): on a
synthetic straight arm split by a twist joint, in the build's kinematics, in the reference and in the
skeletal fit's Jacobian; and the entries of the committed model. No wheel, no rebuild for the synthetic part."""
from types import SimpleNamespace

import numpy as np
import pytest

from tools.atlas_build import attributes as at
from tools.atlas_build import fitting
from tools.atlas_build.kinematics import Rig, local_matrices, world_matrices
from tools.atlas_build.rotations import euler_xyz_to_matrix, matrix_to_euler_xyz
from tools.atlas_ref import forward as fw

NAMES = ["root", "upperarm01.L", "upperarm02.L", "lowerarm01.L", "lowerarm02.L", "wrist.L", "finger2-1.L"]
PARENTS = np.array([-1, 0, 1, 2, 3, 4, 5])
TABLE = [("scale.hand.L", "scale", "wrist.L", None),
         ("length.upperarm.L", "boneLength", "lowerarm01.L", None),
         ("length.lowerarm.L", "boneLength", "wrist.L", None),
         ("length.index.metacarpal.L", "boneLength", "finger2-1.L", None),
         ("length.clavicle.offset.L", "boneLength", "upperarm01.L", np.array([1.0, 0, 0]))]
AXIS = np.array([0.3, -1.0, 0.2]) / np.linalg.norm([0.3, -1.0, 0.2])
# Heights along the arm's axis [m]: the upper arm 0.12 + 0.18 (shares 0.4 / 0.6), the forearm 0.13 + 0.13.
ALONG = np.array([0.0, 0.1, 0.22, 0.40, 0.53, 0.66, 0.74])


def arm():
    """(rig, model) of the synthetic straight arm: frames twisted about the arm's axis and tilted, so that
    every t̄ and d_e is expressed in a non-trivial parent frame."""
    heads = np.array([[0.0, 1.4, 0.0]]) + ALONG[:, None] * AXIS
    heads[1:] += [0.05, 0, 0]  # the shoulder sits off the root's axis
    frames = euler_xyz_to_matrix(np.random.default_rng(3).uniform(-1.0, 1.0, (len(NAMES), 3)))
    t_bar = np.array([heads[0]] + [frames[p].T @ (heads[j] - heads[p]) for j, p in enumerate(PARENTS) if p >= 0])
    theta_bar = matrix_to_euler_xyz(np.array([frames[0]] + [frames[p].T @ frames[j] for j, p in enumerate(PARENTS)
                                                            if p >= 0]))
    start, joints, dirs = at.length_entries(TABLE, NAMES, PARENTS, frames, t_bar)
    index = {n: i for i, n in enumerate(NAMES)}
    kinds = [row[1] for row in TABLE]
    rig = Rig(PARENTS, theta_bar, t_bar, np.array([index[row[2]] for row in TABLE]),
              np.array([k == "scale" for k in kinds]), start, joints, dirs)
    model = SimpleNamespace(
        parents=PARENTS, meta={"skeletalAttributes": [{"kind": k} for k in kinds]},
        t={"skeleton.restOffsets": t_bar, "skeleton.restRotations": theta_bar, "attributes.joint": rig.attr_joint,
           "attributes.lengthStart": start.astype(np.uint32), "attributes.lengthJoints": joints.astype(np.int32),
           "attributes.lengthDirections": dirs})
    return rig, model


def build_joints(rig, ell, theta=None):
    """[J,3] joint positions by the build's kinematics for attributes ℓ [A] (and pose θ [J,3])."""
    theta = np.zeros((len(PARENTS), 3)) if theta is None else theta
    return world_matrices(rig.parents, local_matrices(rig, ell[None], theta[None], np.zeros((1, 3))))[0, :, :3, 3]


def reference_joints(model, ell, theta=None):
    """[J,3] joint positions by tools/atlas_ref/forward.py."""
    theta = np.zeros((len(PARENTS), 3)) if theta is None else theta
    return fw.forward_kinematics(PARENTS, fw.local_transforms(model, ell, theta, np.zeros(3)))[:, :3, 3]


def test_entries_of_the_synthetic_arm():
    rig, _ = arm()
    # scale: none; upper arm and forearm: twist joint then end joint; the finger and the clavicle axis: one.
    assert rig.length_start.tolist() == [0, 0, 2, 4, 5, 6]
    assert rig.length_joints.tolist() == [2, 3, 4, 5, 6, 1]
    shares = np.linalg.norm(rig.length_dirs, axis=1)
    # Measured 0 and 1.1e-16: the shares are |t̄| / path length.
    assert np.abs(shares[:4] - [0.4, 0.6, 0.5, 0.5]).max() < 1e-15
    assert np.abs(shares[4:] - 1.0).max() < 1e-15


@pytest.mark.parametrize("joints", [build_joints, "reference"])
def test_a_two_entry_length_moves_the_twist_joint_by_its_share_and_the_end_joint_by_ell(joints):
    rig, model = arm()
    def position(ell):
        return build_joints(rig, ell) if joints is build_joints else reference_joints(model, ell)

    rest = position(np.zeros(5))
    for a, twist, end, share in [(1, 2, 3, 0.4), (2, 4, 5, 0.5)]:
        ell = np.zeros(5)
        ell[a] = 0.05
        moved = position(ell)
        # Measured 1.4e-17 m: everything above the segment stays, the twist joint moves its share of ℓ
        # along the straight segment, the end joint (and all below it) the whole ℓ.
        assert np.abs(moved[:twist] - rest[:twist]).max() < 1e-15
        assert np.abs(moved[twist] - (rest[twist] + share * 0.05 * AXIS)).max() < 1e-15
        assert np.abs(moved[end:] - (rest[end:] + 0.05 * AXIS)).max() < 1e-15
        # The twist joint keeps its fraction of the segment.
        start = rest[twist - 1]
        fraction = np.linalg.norm(moved[twist] - start) / np.linalg.norm(moved[end] - start)
        assert abs(fraction - share) < 1e-12


def test_build_and_reference_agree_on_random_lengths_and_poses():
    rig, model = arm()
    rng = np.random.default_rng(4)
    for _ in range(20):
        ell = rng.uniform(-0.1, 0.1, 5)
        theta = rng.uniform(-1.0, 1.0, (len(PARENTS), 3))
        # Measured 1.1e-16 m: the same float64 sums in another order.
        assert np.abs(build_joints(rig, ell, theta) - reference_joints(model, ell, theta)).max() < 1e-14


def test_the_fits_jacobian_of_a_length_sums_over_its_entries():
    rig, _ = arm()
    rng = np.random.default_rng(5)
    ell, theta = rng.uniform(-0.05, 0.05, 5), rng.uniform(-0.5, 0.5, (len(PARENTS), 3))
    world = world_matrices(rig.parents, local_matrices(rig, ell[None], theta[None], np.zeros((1, 3))))
    active, below = fitting.active_joints(PARENTS), fitting.subtree_mask(PARENTS)
    jac = fitting._jacobian(rig, world, active, below)[0]
    step = 1e-6
    for a in range(1, 5):
        delta = np.zeros(5)
        delta[a] = step
        numeric = (build_joints(rig, ell + delta, theta) - build_joints(rig, ell - delta, theta)) / (2 * step)
        # Measured 1.2e-10: central differences of a linear map, rounding only.
        assert np.abs(jac[:, a] - numeric.ravel()).max() < 1e-9


SPREAD = ("upperarm", "lowerarm", "upperleg", "lowerleg")


def test_the_models_lengths_spread_over_their_segments(model):
    t, attrs = model.t, model.meta["skeletalAttributes"]
    start, joints = t["attributes.lengthStart"].astype(np.int64), t["attributes.lengthJoints"].astype(np.int64)
    d = t["attributes.lengthDirections"]
    assert start[0] == 0 and start[-1] == len(joints) == len(d) and np.all(np.diff(start) >= 0)
    assert joints.min() > 0 and joints.max() < len(model.parents)
    names = model.joint_names
    for a, attr in enumerate(attrs):
        mine = slice(start[a], start[a + 1])
        if attr["kind"] == "scale":
            assert start[a] == start[a + 1]
            continue
        end = attr["joint"]
        if attr["name"].split(".")[1] in SPREAD:
            twist = model.parents[end]
            assert names[twist].split(".")[0] in at.TWIST_JOINTS
            assert joints[mine].tolist() == [twist, end]
            # Shares sum to 1 (measured 6e-8: float32 directions) and follow the rest offsets.
            share = np.linalg.norm(d[mine], axis=1)
            assert abs(share.sum() - 1.0) < 1e-6
            lengths = np.linalg.norm(t["skeleton.restOffsets"][[twist, end]], axis=1)
            assert np.abs(share - lengths / lengths.sum()).max() < 1e-6
        else:
            assert joints[mine].tolist() == [end]
            assert abs(np.linalg.norm(d[mine]) - 1.0) < 1e-6
