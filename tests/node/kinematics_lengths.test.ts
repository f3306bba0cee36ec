/**
 * Bone lengths with several entries (format version 2) through the TypeScript wrapper, on a hand-made
 * skeleton that needs no model: a length spread over a straight segment moves the twist joint by its
 * share and the end joint by the whole length along the bone, its Jacobian column is the sum over its
 * entries, and a bad entry table is refused with the crate's error. The exact checks on the
 * 79-joint synthetic skeleton are in `cargo test` (`wasm/src/tests/lengths.rs`).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { ErrorCode, Kinematics } from '../../src/kinematics/Kinematics';
import type { SkeletonDescription } from '../../src/model/ModelSource';
import { codeOf } from './kinematicsModel';

/**
 * root → start → twist → end, the segment straight along −y of start's (rotated) frame, bones of
 * 0.125 and 0.375 m; attribute 0 a length spread 1/4, 3/4 over twist and end (exact in f32), attribute 1
 * a scale on the start joint.
 */
function segment(): SkeletonDescription {
  return {
    parents: Int32Array.from([-1, 0, 1, 2]),
    restRotations: Float32Array.from([0, 0, 0, 0.3, -0.2, 0.5, 0, 0, 0, 0, 0, 0]),
    restOffsets: Float32Array.from([0, 0.9, 0, 0.1, 0, 0, 0, -0.125, 0, 0, -0.375, 0]),
    attributeKinds: Uint32Array.from([1, 0]),
    attributeJoints: Uint32Array.from([3, 1]),
    lengthStart: Uint32Array.from([0, 2, 2]),
    lengthJoints: Uint32Array.from([2, 3]),
    lengthDirections: Float32Array.from([0, -0.25, 0, 0, -0.75, 0]),
    skeletonBasis: new Float32Array(0),
  };
}

const joint = (p: Float32Array, j: number) => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]];

describe('bone lengths over several joints (wasm via TypeScript)', () => {
  let k: Kinematics;
  beforeAll(async () => {
    k = await Kinematics.load();
  });

  it('moves the twist joint by its share and the end joint by the length along the bone', () => {
    const rig = k.createRig(segment());
    rig.rotations.set([0.2, 0.1, -0.3, 0.7, -0.4, 0.9]);
    rig.update();
    const before = rig.jointPositions.slice();
    const [s, e] = [joint(before, 1), joint(before, 3)];
    const bone = e.map((x, c) => x - s[c]);
    const unit = bone.map((x) => x / Math.hypot(...bone));
    rig.attributeOffsets[0] = 0.0625;
    rig.update();
    const after = rig.jointPositions;
    let worst = 0;
    for (let c = 0; c < 3; c++) {
      worst = Math.max(worst, Math.abs(after[6 + c] - before[6 + c] - 0.25 * 0.0625 * unit[c]));
      worst = Math.max(worst, Math.abs(after[9 + c] - before[9 + c] - 0.0625 * unit[c]));
    }
    // Measured 3.0e-8 m: f32 joint positions near 1 m, differenced.
    expect(worst).toBeLessThan(3e-7);
    expect(Array.from(after.subarray(3, 6))).toEqual(Array.from(before.subarray(3, 6)));
    rig.dispose();
  });

  it('differentiates a spread length as the sum over its entries', () => {
    const rig = k.createRig(segment());
    rig.rotations.set([0.2, 0.1, -0.3, 0.7, -0.4, 0.9, 0.1, 0.2, 0.3]);
    rig.update();
    const set = k.createKeypoints(rig, {
      indptr: Uint32Array.from([0, 1, 2]),
      indices: Uint32Array.from([2, 3]),
      weights: Float32Array.from([1, 1]),
    });
    set.evaluate(rig);
    const P = set.parameterCount;
    const column = 3 * 4 + 3 + 0 + 0;
    const analytic = [0, 1, 2, 3, 4, 5].map((r) => set.jacobian[r * P + column]);
    const h = 1e-3;
    const at = (x: number) => {
      rig.attributeOffsets[0] = x;
      rig.update();
      return [...joint(rig.jointPositions, 2), ...joint(rig.jointPositions, 3)];
    };
    const [plus, minus] = [at(h), at(-h)];
    const step = Math.fround(h) - Math.fround(-h);
    const worst = Math.max(...analytic.map((a, r) => Math.abs(a - (plus[r] - minus[r]) / step)));
    // Measured 1.5e-5: central differences of f32 positions near 1 m over a 2e-3 step.
    expect(worst).toBeLessThan(1.5e-4);
    // The twist joint moves by its quarter share (measured 1.7e-9 off), the end joint (posed twist: a bent
    // segment) by both entries (measured 0.990).
    expect(Math.hypot(...analytic.slice(0, 3))).toBeCloseTo(0.25, 6);
    expect(Math.hypot(...analytic.slice(3, 6))).toBeGreaterThan(0.9);
    set.dispose();
    rig.dispose();
  });

  it('refuses a bad entry table', () => {
    const d = segment();
    const rigWith = (patch: Partial<SkeletonDescription>) => codeOf(() => k.createRig({ ...d, ...patch }));
    expect(rigWith({ lengthStart: Uint32Array.from([0, 2]) }), '[A+1] starts').toBe(ErrorCode.LengthMismatch);
    expect(rigWith({ lengthStart: Uint32Array.from([0, 2, 1]) }), 'rises to E').toBe(ErrorCode.LengthMismatch);
    expect(rigWith({ lengthDirections: d.lengthDirections.subarray(3) }), '[E,3]').toBe(ErrorCode.LengthMismatch);
    expect(rigWith({ lengthJoints: Uint32Array.from([2, 4]) }), 'joint < J').toBe(ErrorCode.InvalidAttribute);
    expect(rigWith({ lengthJoints: Uint32Array.from([0, 3]) }), 'not the root').toBe(ErrorCode.InvalidAttribute);
    expect(rigWith({ lengthStart: Uint32Array.from([0, 1, 2]) }), 'a scale with an entry').toBe(
      ErrorCode.InvalidAttribute,
    );
    expect(
      rigWith({
        lengthStart: Uint32Array.from([0, 0, 0]),
        lengthJoints: new Uint32Array(0),
        lengthDirections: new Float32Array(0),
      }),
      'a length without entries',
    ).toBe(ErrorCode.InvalidAttribute);
    expect(codeOf(() => k.createRig(d).dispose())).toBeUndefined();
  });
});
