"""The template skeleton: built from the mean sampled body's rig, then re-centred until the
fitted attributes and rest-pose corrections of the training bodies average to zero, so that
zero parameters are the average body (as SMPL's template is its mean shape)."""
import numpy as np

from . import attributes as at
from . import skeleton as sk
from .fitting import fit_skeleton, residual_weights
from .kinematics import Rig, local_matrices, world_matrices

RECENTRE_ROUNDS = 2


def make_rig(names, parents, heads, frames, table):
    heads, frames = sk.symmetrize(names, heads, frames)
    theta_bar, t_bar = sk.rest_pose(parents, heads, frames)
    index = {n: i for i, n in enumerate(names)}
    start, joints, dirs = at.length_entries(table, names, parents, frames, t_bar)
    return Rig(
        parents=parents,
        theta_bar=theta_bar,
        t_bar=t_bar,
        attr_joint=np.array([index[row[2]] for row in table]),
        attr_is_scale=np.array([row[1] == "scale" for row in table]),
        length_start=start,
        length_joints=joints,
        length_dirs=dirs,
    )


def initial_rig(names, parents, points, mean_heads, mean_tails, table):
    frames = sk.world_frames(mean_heads, mean_tails, points.roll)
    heads = mean_heads
    return make_rig(names, parents, heads, frames, table)


def recentred_rig(rig, names, table, ell, theta, tau):
    """Template whose rest skeleton is the one the mean fitted parameters produce."""
    world = world_matrices(rig.parents, local_matrices(rig, ell.mean(0)[None], theta.mean(0)[None], tau.mean(0)[None]))[0]
    heads = world[:, :3, 3]
    u, _, vt = np.linalg.svd(world[:, :3, :3])
    return make_rig(names, rig.parents, heads, u @ vt, table)


def build_template_rig(names, parents, points, joints, tails, table, log=print):
    """Iterate fit -> re-centre from the mean training body's rig heads and tails [N,J,3].
    Returns the final rig and the training fit against it."""
    weights = residual_weights(names)
    rig = initial_rig(names, parents, points, joints.mean(0), tails.mean(0), table)
    for round_ in range(RECENTRE_ROUNDS + 1):
        ell, theta, tau, residual = fit_skeleton(rig, joints, weights)
        fitted = residual[:, weights > 0]
        log(f"  skeleton fit round {round_}: fitted-joint residual mean {fitted.mean() * 1e3:.3f} mm, "
            f"max {fitted.max() * 1e3:.3f} mm; |mean attribute| max {np.abs(ell.mean(0)).max():.2e}, "
            f"|mean rotation| max {np.abs(theta.mean(0)).max():.2e} rad")
        if round_ == RECENTRE_ROUNDS:
            return rig, (ell, theta, tau, residual)
        rig = recentred_rig(rig, names, table, ell, theta, tau)
