/**
 * A motion clip as the export takes it: one set of joint angles per frame, sampled at a fixed rate. It
 * is plain data, so whatever makes clips (the pose engineer's CMU retargeting, a recorder) hands them
 * over without the export knowing about it.
 */
export interface PoseClip {
  /** Shown as the animation's name in the file (default `clip`). */
  name?: string;
  /** Frames per second, > 0. */
  fps: number;
  /** `[frames,J,3]` row-major XYZ Euler angles per joint and frame, radians (as `BodyParameters` takes them). */
  rotations: Float32Array;
  /** `[frames,3]` root translation per frame, metres; omitted: the body's own translation throughout. */
  translation?: Float32Array;
}

/** A clip that cannot be exported: what is wrong with it. */
export class ClipError extends Error {
  /** @param problem what is wrong, as a clause (`fps is 0; it must be above 0`) */
  constructor(problem: string) {
    super(`The clip cannot be exported: ${problem}`);
    this.name = 'ClipError';
  }
}

/**
 * Checks a clip against a model of `jointCount` joints.
 * @returns its frame count
 * @throws ClipError naming what is wrong (rate, lengths, a non-finite angle)
 */
export function checkClip(clip: PoseClip, jointCount: number): number {
  if (!(Number.isFinite(clip.fps) && clip.fps > 0)) throw new ClipError(`fps is ${clip.fps}; it must be above 0`);
  const perFrame = jointCount * 3;
  const frames = clip.rotations.length / perFrame;
  if (!Number.isInteger(frames) || frames < 1) {
    throw new ClipError(`${clip.rotations.length} rotation values are not whole frames of ${jointCount} joints × 3`);
  }
  if (clip.translation && clip.translation.length !== frames * 3) {
    throw new ClipError(`${clip.translation.length} translation values for ${frames} frames (need ${frames * 3})`);
  }
  const bad = clip.rotations.findIndex((v) => !Number.isFinite(v));
  if (bad >= 0) {
    const f = Math.floor(bad / perFrame);
    throw new ClipError(`frame ${f}, joint ${Math.floor((bad % perFrame) / 3)} has angle ${clip.rotations[bad]}`);
  }
  if (clip.translation?.some((v) => !Number.isFinite(v))) throw new ClipError('a translation is not finite');
  return frames;
}
