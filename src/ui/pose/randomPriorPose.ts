import type { PoseDecoder } from '../../fit/solve/PoseDecoder';
import { clampRotations, type JointLimits } from '../../model/poses/jointRotations';
import type { SeededRandom } from '../../model/poses/SeededRandom';

/**
 * A pose drawn from the VAE pose prior: z ~ N(0, I) through its decoder (`PoseDecoder`, the graph's own
 * weights), the decoded joints' angles written over `base` (the joints it does not cover — root, fingers,
 * jaw, eyes — keep theirs), and the whole pose clamped into the joint limits.
 * @param base `[J,3]` XYZ Euler radians to start from (the body's current pose)
 * @returns `rotations` `[J,3]` radians and how many angles the clamp moved
 */
export function randomPriorPose(
  decoder: PoseDecoder,
  random: SeededRandom,
  base: ArrayLike<number>,
  limits: JointLimits,
): { rotations: Float32Array; clamped: number } {
  const z = Array.from({ length: decoder.latentSize }, () => random.normal());
  const angles = new Float64Array(decoder.joints.length * 3);
  decoder.decode(z, angles);
  const rotations = Float32Array.from(base);
  decoder.joints.forEach((j, b) => {
    rotations.set(angles.subarray(b * 3, b * 3 + 3), j * 3);
  });
  return { rotations, clamped: clampRotations(rotations, limits) };
}
