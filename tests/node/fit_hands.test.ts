/**
 * Stage 2, hands: the hand space's Jacobian against central differences, and hands fitted on
 * synthetic bodies (each hand's c ~ N(0, 1), 21 keypoints with 1 px noise) against the mean hands
 * that stage 1 leaves.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import { eulerToMatrix } from '../../src/fit/solve/rotation';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { handErrorsOf, makeBody, normal, random } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';

function stateOf(r: BodyFitResult): BodyState {
  const rot = r.parameters.pose.rotations;
  return {
    rootRotation: eulerToMatrix(rot[0], rot[1], rot[2]),
    translation: Float64Array.from(r.parameters.pose.translation),
    skeleton: Float64Array.from(r.parameters.skeleton.coefficients),
    latent: Float64Array.from(r.latent),
  };
}

describe('stage 2: hands', () => {
  let model: BodyKeypointModel;
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
  });

  it('differentiates the hand angles in c within 1e-9 of central differences, both sides (measured 1.5e-11)', () => {
    const space = model.hands?.space;
    if (!space) throw new Error('the default model has a hand space');
    const K = space.componentCount;
    const n = normal(random(4));
    let worst = 0;
    for (const side of ['left', 'right'] as const) {
      const c = Float64Array.from({ length: K }, () => n());
      const B = 3 * space.joints(side).length;
      const [angles, jac, plus, minus] = [
        new Float64Array(B),
        new Float64Array(B * K),
        new Float64Array(B),
        new Float64Array(B),
      ];
      space.anglesOf(c, side, angles, jac);
      const h = 1e-5;
      for (let k = 0; k < K; k++) {
        const cp = c.slice();
        cp[k] += h;
        space.anglesOf(cp, side, plus);
        cp[k] -= 2 * h;
        space.anglesOf(cp, side, minus);
        for (let r = 0; r < B; r++) worst = Math.max(worst, Math.abs((plus[r] - minus[r]) / (2 * h) - jac[r * K + k]));
      }
    }
    console.log(`hand space Jacobian: ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-9);
  });

  it('fits both hands of 5 bodies: 21 keypoints 8.7 mm from the truth with the wrists aligned and 2.2 px (mean hands of stage 1: 34.5 mm, 20.3 px), means measured', async () => {
    const rows: { stage1: number; stage2: number; px1: number; px2: number }[] = [];
    for (const seed of [1, 2, 3, 4, 5]) {
      const body = makeBody(model, seed, { hands: true });
      const r = await fitBody(model, body.input);
      expect(r.energies.map((e) => `${e.stage}${e.side ?? ''}`)).toEqual([
        'initialise',
        'body',
        'handsleft',
        'handsright',
      ]);
      const fitted = stateOf(r);
      const offsets = Float64Array.from(r.parameters.pose.rotations).map((v, i) => v - model.rotationsOf(fitted)[i]);
      for (const side of ['left', 'right'] as const) {
        const before = handErrorsOf(model, body, fitted, null, side);
        const after = handErrorsOf(model, body, fitted, offsets, side);
        rows.push({ stage1: before.alignedMm, stage2: after.alignedMm, px1: before.px, px2: after.px });
        console.log(
          `seed ${seed} ${side}: ${before.alignedMm.toFixed(1)} → ${after.alignedMm.toFixed(1)} mm, ${before.px.toFixed(1)} → ${after.px.toFixed(1)} px`,
        );
      }
    }
    const mean = (k: keyof (typeof rows)[number]) => rows.reduce((s, r) => s + r[k], 0) / rows.length;
    console.log(
      `means: mm ${mean('stage1').toFixed(2)} → ${mean('stage2').toFixed(2)}, px ${mean('px1').toFixed(2)} → ${mean('px2').toFixed(2)}`,
    );
    // Deterministic fits: bounds ~1.5x the measured means (see fit_solver.test.ts).
    expect(mean('stage2')).toBeLessThan(13);
    expect(mean('px2')).toBeLessThan(3.3);
    expect(mean('stage2')).toBeLessThan(mean('stage1') / 2);
  }, 120_000);
});
