/**
 * Poses for comparing evaluators of the corrective MLP (the crate's against onnxruntime-web's): the
 * four poses of `tests/fixtures/learned/correctives.json` (shared with the numpy reference), then
 * seeded random ones over every joint but the root. Works in Node and in the browser (JSON import).
 */
import fixture from '../fixtures/learned/correctives.json';
import { makeRandom } from './syntheticSkin';

/**
 * `[J*3]` rotations per pose, radians (XYZ Euler, the rig's `rotations`).
 * @param jointCount J of the model
 * @param random how many random poses to add after the fixture's
 */
export function correctivePoses(jointCount: number, random = 8): Float32Array[] {
  const poses = (fixture.cases as { rotations: number[][] }[]).map((c) => Float32Array.from(c.rotations.flat()));
  for (const p of poses) if (p.length !== jointCount * 3) throw new Error(`fixture pose has ${p.length / 3} joints`);
  const rnd = makeRandom(11);
  for (let k = 0; k < random; k++) {
    const r = new Float32Array(jointCount * 3);
    // Up to ±0.6 rad per angle: well inside most joint limits, far from the rest pose.
    for (let i = 3; i < r.length; i++) r[i] = (rnd() - 0.5) * 1.2;
    poses.push(r);
  }
  return poses;
}
