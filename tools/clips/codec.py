"""The shipped clip format (docs/pose.md, "Clip files"): one ``<id>.bin`` per clip, little-endian int16,
``[F,C]`` frame-major angle codes of the C channels that move (a channel is one Euler axis of one joint,
``channels`` in the manifest as ``[joint, axis]``), then ``[F,3]`` root translation codes. An angle is
``code · ANGLE_STEP`` radians, a translation ``code · TRANSLATION_STEP`` metres; every other channel is 0.
"""
import numpy as np

ANGLE_STEP = np.pi / 32767.0  # radians per code: ±π spans the int16 range
TRANSLATION_STEP = 0.001  # metres per code: ±32.7 m
MOVED = 1e-4  # radians: a channel whose angle never leaves ±MOVED is not shipped


def moved_channels(theta):
    """[C,2] (joint, axis) of the channels of ``theta`` [F,J,3] that move, joint-major."""
    joints, axes = np.nonzero(np.abs(theta).max(axis=0) > MOVED)
    return np.stack([joints, axes], axis=1)


def encode(theta, translation):
    """(bytes, channels [C,2]) of ``theta`` [F,J,3] radians in (−π, π] and ``translation`` [F,3] metres."""
    channels = moved_channels(theta)
    angles = theta[:, channels[:, 0], channels[:, 1]]
    codes = np.round(angles / ANGLE_STEP)
    moves = np.round(translation / TRANSLATION_STEP)
    if np.abs(codes).max(initial=0) > 32767 or np.abs(moves).max(initial=0) > 32767:
        raise ValueError("clip values outside the int16 range (angles beyond ±π or translations beyond ±32.7 m)")
    body = np.concatenate([codes.astype("<i2").ravel(), moves.astype("<i2").ravel()])
    return body.tobytes(), channels


def decode(data, frames, channels, joints):
    """(theta [F,J,3] radians, translation [F,3] metres) of one clip's bytes."""
    channels = np.asarray(channels, dtype=np.int64).reshape(-1, 2)
    codes = np.frombuffer(data, dtype="<i2").astype(np.float64)
    count = len(channels)
    if codes.size != frames * (count + 3):
        raise ValueError(f"clip has {codes.size} codes, {frames} frames of {count} channels + 3 need "
                         f"{frames * (count + 3)}")
    theta = np.zeros((frames, joints, 3))
    theta[:, channels[:, 0], channels[:, 1]] = codes[: frames * count].reshape(frames, count) * ANGLE_STEP
    translation = codes[frames * count:].reshape(frames, 3) * TRANSLATION_STEP
    return theta, translation
