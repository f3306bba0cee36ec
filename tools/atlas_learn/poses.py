"""The pose sets: retargeted CMU clips split into training and held-out clips, mirrored and clamped to
the joint limits; random poses within the limits; hand poses from the hand set for the fingers."""
import numpy as np

from .masks import EXCLUDED

HELD_OUT_CLIPS = ("01_09", "02_05", "03_02")  # swing/hang, punching, uneven-terrain walk
RANDOM_RANGE = 0.6  # random poses: uniform within the limits scaled by 0.6 about the rest pose


def split_clips(clips, mirror, lower, upper):
    """(train [N,J,3], held-out [M,J,3]) frames, each with its mirror image, clamped to the limits;
    and the share of retargeted joint values that needed clamping."""
    def gather(ids):
        frames = np.concatenate([clips[c] for c in ids])
        both = np.concatenate([frames, frames[:, mirror] * np.array([1.0, -1.0, -1.0])])
        return both
    train = gather([c for c in clips if c not in HELD_OUT_CLIPS])
    held = gather([c for c in clips if c in HELD_OUT_CLIPS])
    everything = np.concatenate([train, held])[:, 1:]
    clamped = float(np.mean((everything < lower[1:]) | (everything > upper[1:])))
    return np.clip(train, lower, upper), np.clip(held, lower, upper), clamped


def random_poses(count, names, lower, upper, rng):
    """[N,J,3] uniform within RANDOM_RANGE × the limits; the root and eyes stay 0."""
    theta = rng.uniform(RANDOM_RANGE * lower, RANDOM_RANGE * upper, (count,) + lower.shape)
    theta[:, [names.index(n) for n in EXCLUDED]] = 0
    return theta


def with_hands(poses, hand_set, left, right, mirror, rng):
    """Poses with both hands replaced by random members of the hand set (the right one mirrored)."""
    out = poses.copy()
    a = hand_set[rng.integers(0, len(hand_set), len(poses))]
    b = hand_set[rng.integers(0, len(hand_set), len(poses))][:, mirror] * np.array([1.0, -1.0, -1.0])
    out[:, left] = a[:, left]
    out[:, right] = b[:, right]
    return out


def subsample(poses, count, rng):
    """``count`` poses drawn without replacement (all if fewer)."""
    if len(poses) <= count:
        return poses
    return poses[np.sort(rng.choice(len(poses), count, replace=False))]
