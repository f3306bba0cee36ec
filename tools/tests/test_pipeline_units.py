"""Unit tests of the build's own stages on small synthetic data (no wheel needed). Bounds are ~10x the
largest difference measured; where that is 0, a few float64 steps."""
import numpy as np

from tools.atlas_build import phenotype as ph
from tools.atlas_build.kinematics import rig_from_model, skin, skinning_transforms, unskin, world_matrices, local_matrices
from tools.atlas_build.pca import pca, project
from tools.atlas_build.rotations import euler_xyz_to_matrix, matrix_to_euler_xyz, matrix_to_rotvec, rotvec_to_matrix
from tools.atlas_build.skinning import top_influences
from tools.atlas_ref import forward as fw


def test_euler_round_trip_and_order():
    theta = np.random.default_rng(0).uniform(-1.5, 1.5, (500, 3))
    # Measured 6.7e-16 rad and 5.6e-17.
    assert np.abs(matrix_to_euler_xyz(euler_xyz_to_matrix(theta)) - theta).max() < 7e-15
    rx, ry, rz = (euler_xyz_to_matrix(np.eye(3)[k] * 0.4) for k in range(3))
    assert np.abs(euler_xyz_to_matrix([0.4, 0.4, 0.4]) - rx @ ry @ rz).max() < 1e-15


def test_rotvec_round_trip():
    v = np.random.default_rng(1).normal(0, 0.8, (200, 3))
    # Measured 6.2e-15 rad.
    assert np.abs(matrix_to_rotvec(rotvec_to_matrix(v)) - v).max() < 6e-14


def test_batched_kinematics_match_the_reference(model):
    t = model.t
    rig = rig_from_model(model)
    rng = np.random.default_rng(2)
    p = fw.identity_params(model)
    p["attribute_offsets"] = rng.normal(0, 0.05, 76)
    p["rotations"] = rng.normal(0, 0.3, p["rotations"].shape)
    p["translation"] = rng.normal(0, 0.1, 3)
    ref = fw.forward(model, p)
    world = world_matrices(rig.parents, local_matrices(rig, p["attribute_offsets"][None], p["rotations"][None], p["translation"][None]))[0]
    # Measured 0, 0 and 3.1e-16 m: the same float64 steps batched; 1e-14 m allows another order.
    assert np.abs(world - ref["world"]).max() < 1e-14
    g = skinning_transforms(rig, p["attribute_offsets"][None], p["rotations"][None], p["translation"][None])
    # the reference's rest surface X̃ (with the pose correctives when the model has them), skinned here
    posed = skin(t["skin.indices"], t["skin.weights"], g, ref["restVertices"])[0]
    assert np.abs(posed - ref["vertices"]).max() < 1e-14
    back = unskin(t["skin.indices"], t["skin.weights"], g, posed[None])[0]
    assert np.abs(back - ref["restVertices"]).max() < 3e-15


def test_interpolation_coefficients_are_hat_functions():
    anchors = ph.ANCHORS["age"]
    c = ph.interpolation_coefficients(np.array([-1.0, -1 / 3, 0.1, 2 / 3, 0.9, 2.0]), anchors)
    # Measured 0 for both.
    assert np.abs(c.sum(axis=1) - 1.0).max() < 1e-15
    assert np.abs(c @ anchors - np.clip([-1.0, -1 / 3, 0.1, 2 / 3, 0.9, 2.0], anchors[0], anchors[-1])).max() < 1e-15


def test_macro_weights_of_a_block_sum_to_one():
    rng = np.random.default_rng(3)
    phen = {k: rng.uniform(size=20) for k in ph.INTERPOLATED + ph.VARIATIONS["race"]}
    weights = ph.variation_weights(phen)
    total = sum(np.prod([weights[k] for k in (g, a, m, w)], axis=0)
                for g in ph.VARIATIONS["gender"] for a in ph.VARIATIONS["age"]
                for m in ph.VARIATIONS["muscle"] for w in ph.VARIATIONS["weight"])
    # Measured 2.2e-16.
    assert np.abs(total - 1.0).max() < 2e-15


def test_top_influences_keep_the_largest_and_renormalise():
    dense = np.array([[0.5, 0.0, 0.2, 0.3], [0.1, 0.1, 0.1, 0.7]])
    idx, w, lost = top_influences(dense, count=2)
    assert idx.tolist() == [[0, 3], [3, 0]]
    # Measured 5.6e-17 for both.
    assert np.abs(w - [[0.625, 0.375], [0.875, 0.125]]).max() < 5e-16
    assert np.abs(lost - [0.2, 0.2]).max() < 5e-16


def test_pca_reconstructs_and_whitens():
    rng = np.random.default_rng(4)
    data = rng.normal(size=(60, 4)) @ np.diag([5.0, 2.0, 1.0, 0.5]) @ rng.normal(size=(4, 30)) + 3.0
    mean, comps, ratio = pca(data, 4)
    coeffs = project(data, mean, comps)
    # Measured 6.7e-16 and 1.4e-14 (data of magnitude ~10).
    assert np.abs(coeffs.std(axis=0) - 1.0).max() < 7e-15
    assert np.abs(mean + coeffs @ comps - data).max() < 1.5e-13
    assert np.all(np.diff(ratio[:4]) <= 0)
