/**
 * Pure functions on whole poses: `[J,3]` XYZ Euler angles in radians, joint-major (x, y, z of joint 0,
 * then joint 1, …), as `BodyParameters.rotations` holds them.
 */
import type { JointMeta } from '../modelMeta';
import type { PosePreset } from './PosePreset';

/** `[J,3]` lower and upper joint limits, radians (the model's `jointLimits.lower`/`upper` tensors). */
export interface JointLimits {
  /** `[J,3]` lower limits, radians. */
  lower: ArrayLike<number>;
  /** `[J,3]` upper limits, radians. */
  upper: ArrayLike<number>;
}

/** A preset or clip that does not fit the model: an unknown joint, a wrong length. */
export class PoseError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'PoseError';
  }
}

const RADIANS = Math.PI / 180;

/**
 * The `[J,3]` radians of `preset` for a model with joints `names` (unnamed joints 0).
 * @throws PoseError naming the first joint the model does not have, or an entry without 3 finite angles
 */
export function presetRotations(preset: PosePreset, names: readonly string[]): Float32Array {
  const index = new Map(names.map((n, j) => [n, j]));
  const out = new Float32Array(names.length * 3);
  for (const [name, degrees] of Object.entries(preset.degrees)) {
    const j = index.get(name);
    if (j === undefined) throw new PoseError(`pose "${preset.label}": the model has no joint "${name}"`);
    if (degrees.length !== 3 || !degrees.every(Number.isFinite)) {
      throw new PoseError(`pose "${preset.label}": joint "${name}" needs 3 finite angles, got [${degrees.join(', ')}]`);
    }
    for (let k = 0; k < 3; k++) out[j * 3 + k] = degrees[k] * RADIANS;
  }
  return out;
}

/**
 * The mirror image of a pose: each joint takes its left/right twin's angles as (θx, −θy, −θz)
 * (docs/model-format.md, "Skeleton": the right half's frames are the left's mirrored by x → −x), so that
 * the mirrored pose gives the mirrored body. Applying it twice gives the pose back exactly.
 * @param rotations `[J,3]` radians
 * @param joints the model's joints (their `mirror` twins)
 * @returns a new `[J,3]` array
 */
export function mirrorRotations(
  rotations: ArrayLike<number>,
  joints: readonly Pick<JointMeta, 'mirror'>[],
): Float32Array {
  if (rotations.length !== joints.length * 3) {
    throw new PoseError(`mirror: ${rotations.length} angles for ${joints.length} joints (needs ${joints.length * 3})`);
  }
  const out = new Float32Array(rotations.length);
  joints.forEach(({ mirror }, j) => {
    out[j * 3] = rotations[mirror * 3];
    out[j * 3 + 1] = -rotations[mirror * 3 + 1];
    out[j * 3 + 2] = -rotations[mirror * 3 + 2];
  });
  return out;
}

/** `[J,3]` `rotations` clamped into `limits`, in place; returns how many angles were outside. */
export function clampRotations(rotations: Float32Array | Float64Array, limits: JointLimits): number {
  let outside = 0;
  for (let i = 0; i < rotations.length; i++) {
    const v = Math.min(limits.upper[i], Math.max(limits.lower[i], rotations[i]));
    if (v !== rotations[i]) outside++;
    rotations[i] = v;
  }
  return outside;
}

/**
 * The angles of `rotations` `[J,3]` outside `limits` (by more than `tolerance` radians), as
 * `joint.axis` strings with their values in degrees; empty when the pose lies inside.
 */
export function anglesOutsideLimits(
  rotations: ArrayLike<number>,
  limits: JointLimits,
  names: readonly string[],
  tolerance = 0,
): string[] {
  const out: string[] = [];
  for (let i = 0; i < rotations.length; i++) {
    if (rotations[i] < limits.lower[i] - tolerance || rotations[i] > limits.upper[i] + tolerance) {
      const deg = (v: number) => (v / RADIANS).toFixed(2);
      out.push(
        `${names[Math.floor(i / 3)]}.${'xyz'[i % 3]} = ${deg(rotations[i])}° outside [${deg(limits.lower[i])}, ${deg(limits.upper[i])}]°`,
      );
    }
  }
  return out;
}
