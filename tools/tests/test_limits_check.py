"""The joint-limit penetration check (tools/atlas_check/limits.py) on the committed model: it sees nothing at
rest, it sees the issue's arm through the chest, and (the goal of issue 11, item 4) no sampled pose inside
the model's limits puts a limb through the torso."""
import numpy as np
import pytest

from tools.atlas_check import limits


def _pose(model, **degrees):
    theta = np.zeros((len(model.parents), 3))
    for name, value in degrees.items():
        theta[model.joint_names.index(name.replace("_", "."))] = np.radians(value)
    return theta


@pytest.mark.parametrize("chain", sorted(limits.CHAINS))
def test_the_rest_pose_has_no_limb_vertex_inside_the_torso(model, chain):
    # Measured: 0 inside, 0 mm at rest for both chains (a rim of 1 ring; with none, 27 and 155 are).
    figures = limits.Check(model, chain).measure(_pose(model))
    assert figures["inside"] == 0
    assert figures["stretch"] == pytest.approx(1.0)


def test_the_issue_arm_through_the_chest_is_seen(model):
    # The issue's pose, upperarm01.L x = 170 deg: measured 130 arm vertices inside, 71 mm deep, edges
    # stretched 5.3x; at 90 deg nothing is inside (stretch 2.6x).
    check = limits.Check(model, "shoulder")
    crossing = check.measure(_pose(model, upperarm01_L=(170, 0, 0)))
    assert crossing["inside"] > 50 and crossing["depthMm"] > 50
    assert check.measure(_pose(model, upperarm01_L=(90, 0, 0)))["inside"] == 0


@pytest.mark.xfail(strict=True, reason="boxes on Euler angles cannot express it without losing the CMU poses "
                   "(docs/kinematics.md, 'Limits'); the arm alone at z = -45 deg, a hanging arm, already puts "
                   "72 vertices 34 mm inside: needs swing-twist limits and skinning at the shoulder")
@pytest.mark.parametrize("chain", sorted(limits.CHAINS))
def test_no_pose_inside_the_limits_puts_a_limb_through_the_torso(model, chain):
    # A small sample of limits.chain_poses (corners, axis extremes, a 2^3 grid, random and chain combinations).
    check = limits.Check(model, chain)
    inside = [label for label, theta in limits.chain_poses(model, chain, grid=2, random=2, combos=6)
              if check.measure(theta)["inside"] > 0]
    assert inside == []
