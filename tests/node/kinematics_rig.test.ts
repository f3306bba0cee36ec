/**
 * The TypeScript wrapper of the rig and keypoints on the default model: limits, bad input, views
 * across memory growth, and the Jacobian of real keypoint sets against finite differences through the
 * f32 interface (the exact checks of every column are in `cargo test`).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { ErrorCode, Kinematics } from '../../src/kinematics/Kinematics';
import type { Rig } from '../../src/kinematics/Rig';
import type { AtlasModel } from '../../src/model/AtlasModel';
import type { SkeletonDescription } from '../../src/model/ModelSource';
import { toModelSource } from '../../src/model/toModelSource';
import { codeOf, loadDefaultModel } from './kinematicsModel';

describe('Rig and KeypointEvaluator wrappers', () => {
  let k: Kinematics;
  let model: AtlasModel;
  let skeleton: SkeletonDescription;
  beforeAll(async () => {
    k = await Kinematics.load();
    model = await loadDefaultModel();
    skeleton = toModelSource(model).skeleton;
  });

  it('sizes the rig from the description and starts at the template', () => {
    const rig = k.createRig(skeleton);
    expect([rig.jointCount, rig.attributeCount, rig.componentCount]).toEqual([79, 76, 16]);
    expect(rig.parameterCount).toBe(3 * 79 + 3 + 16 + 76);
    const g = rig.skinningTransforms;
    // Measured 2.2e-16 (f64 rounding left in off-diagonal zeros before the f32 cast); 10x margin.
    for (let i = 0; i < g.length; i++) expect(Math.abs(g[i] - ((i % 16) % 5 === 0 ? 1 : 0))).toBeLessThan(2.2e-15);
    rig.dispose();
  });

  it('clamps to upper and lower limits and reports, or rejects in error mode without changing outputs', () => {
    const rig = k.createRig(skeleton);
    rig.rotationMax[40] = 0.2;
    rig.rotations[40] = 0.5;
    rig.rotationMin[41] = -0.3;
    rig.rotations[41] = -0.7;
    rig.rotationMin[42] = -0.3;
    rig.rotations[42] = -0.1;
    rig.attributeMax[3] = 0.01;
    rig.attributeOffsets[3] = 0.05;
    rig.attributeMin[4] = -0.02;
    rig.attributeOffsets[4] = -0.04;
    expect(rig.update()).toBe(4);
    // Clamped to the limits as stored (f32), exactly; a value within its limits is kept.
    expect(rig.effectiveRotations[40]).toBe(Math.fround(0.2));
    expect(rig.effectiveRotations[41]).toBe(Math.fround(-0.3));
    expect(rig.effectiveRotations[42]).toBe(Math.fround(-0.1));
    expect(rig.attributes[3]).toBe(Math.fround(0.01));
    expect(rig.attributes[4]).toBe(Math.fround(-0.02));
    const before = rig.worldTransforms.slice();
    rig.setLimitMode('error');
    expect(codeOf(() => rig.update())).toBe(ErrorCode.OutOfRange);
    expect(rig.worldTransforms).toEqual(before);
    rig.rotations[40] = 0.2;
    rig.attributeOffsets[3] = 0.01;
    expect(
      codeOf(() => rig.update()),
      'still below the lower limits',
    ).toBe(ErrorCode.OutOfRange);
    rig.rotations[41] = -0.3;
    rig.attributeOffsets[4] = -0.02;
    expect(rig.update()).toBe(0);
    rig.dispose();
  });

  it('rejects NaN and infinite inputs with a named error and keeps the last skeleton', () => {
    const rig = k.createRig(skeleton);
    rig.rotations.fill(0.1);
    rig.update();
    const before = rig.jointPositions.slice();
    rig.rotations[7] = Number.NaN;
    expect(() => rig.update()).toThrow(/NaN or infinity/);
    rig.rotations[7] = 0.1;
    rig.translation[1] = Number.POSITIVE_INFINITY;
    expect(codeOf(() => rig.update())).toBe(ErrorCode.NonFinite);
    expect(rig.jointPositions).toEqual(before);
    rig.dispose();
  });

  it('rejects bad skeleton descriptions', () => {
    const parents = skeleton.parents.slice();
    parents[5] = 9;
    expect(codeOf(() => k.createRig({ ...skeleton, parents }))).toBe(ErrorCode.InvalidParents);
    expect(codeOf(() => k.createRig({ ...skeleton, restOffsets: skeleton.restOffsets.subarray(3) }))).toBe(
      ErrorCode.LengthMismatch,
    );
    const joints = skeleton.attributeJoints.slice();
    joints[0] = 79;
    expect(codeOf(() => k.createRig({ ...skeleton, attributeJoints: joints }))).toBe(ErrorCode.InvalidAttribute);
  });

  it('keeps its views valid when wasm memory grows and refuses use after dispose', () => {
    const rig = k.createRig(skeleton);
    rig.rotations[0] = 0.25;
    const mesh = k.createMesh({
      vertexCount: 1 << 20,
      surfaceCount: 4,
      expressionCount: 0,
      expressionVertexCount: 0,
      faceCount: 0,
      stencilEntryCount: 0,
    });
    expect(rig.rotations[0]).toBe(0.25);
    mesh.dispose();
    rig.dispose();
    expect(() => rig.update()).toThrow(/after dispose/);
  });

  it('differentiates keypoints on joints and skinned vertices within 7e-5 of central differences in f32', () => {
    const evaluator = CpuEvaluator.create(k, toModelSource(model), 'base');
    const rig: Rig = evaluator.rig;
    for (let i = 0; i < rig.rotations.length; i++) rig.rotations[i] = 0.3 * Math.sin(i);
    evaluator.setParams({ surface: [1, -0.5, 0.3], skeleton: { coefficients: [0.5, -0.3] } });
    evaluator.evaluate();
    const set = 'body';
    const kp = k.createKeypoints(rig, model.keypointSet(set), evaluator.top);
    kp.evaluate(rig);
    const jac = kp.jacobian.slice();
    const P = kp.parameterCount;
    const J = rig.jointCount;
    // Upper-arm and forearm angles, the root translation, two PCA coefficients, the body scale and a hip length.
    const columns = [
      3 * 15,
      3 * 16 + 1,
      3 * 18 + 2,
      3 * J,
      3 * J + 2,
      3 * J + 3,
      3 * J + 4,
      3 * J + 19,
      3 * J + 19 + 30,
    ];
    const inputs = (p: number): [Float32Array, number] => {
      if (p < 3 * J) return [rig.rotations, p];
      if (p < 3 * J + 3) return [rig.translation, p - 3 * J];
      if (p < 3 * J + 3 + 16) return [rig.skeletonCoefficients, p - 3 * J - 3];
      return [rig.attributeOffsets, p - 3 * J - 19];
    };
    let moved = 0;
    for (const p of columns) {
      const [buffer, i] = inputs(p);
      const x0 = buffer[i];
      // f32 rounding of the positions gives ~ulp/h, truncation ~h²: measured worst 1.4e-5 at
      // h = 2e-3, 7.0e-6 at 4e-3, 5.7e-6 at 8e-3, 2.2e-5 at 1.6e-2.
      const h = 4e-3;
      const at = (x: number) => {
        buffer[i] = x;
        rig.update();
        kp.evaluate(rig, false);
        return kp.positions.slice();
      };
      const plus = at(x0 + h);
      const minus = at(x0 - h);
      buffer[i] = x0;
      for (let r = 0; r < kp.count * 3; r++) {
        const fd = (plus[r] - minus[r]) / (Math.fround(x0 + h) - Math.fround(x0 - h));
        // Measured worst 7.0e-6 over these columns; 10x margin.
        expect(Math.abs(jac[r * P + p] - fd), `column ${p}, row ${r}`).toBeLessThan(7e-5);
        if (Math.abs(fd) > 1e-2) moved++;
      }
    }
    expect(moved, 'the columns checked are not all zero').toBeGreaterThan(50);
    kp.dispose();
    evaluator.dispose();
  });
});
