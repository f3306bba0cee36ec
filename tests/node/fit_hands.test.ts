/**
 * Stage 2, hands: the hand space's Jacobian against central differences, and hands fitted on
 * synthetic bodies (each hand's c ~ N(0, 1), 21 keypoints with 1 px noise) against the mean hands
 * that stage 1 leaves.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import { HandFitProblem } from '../../src/fit/solve/HandFitProblem';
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

  it('has a hand-fit gradient 2·J̃ᵀr̃ within 1e-3 of directional central differences of E, relative to ‖∇E‖ (measured 3.0e-5, f32 crate)', () => {
    const hands = model.hands;
    if (!hands) throw new Error('the default model has hands');
    const body = makeBody(model, 2, { hands: true });
    const k = hands.keypoints.left.count;
    const points = Float64Array.from(body.input.leftHand?.keypoints ?? []);
    const us = Array.from({ length: k }, (_, i) => points[2 * i]);
    const vs = Array.from({ length: k }, (_, i) => points[2 * i + 1]);
    const scale = Math.max(Math.max(...us) - Math.min(...us), Math.max(...vs) - Math.min(...vs));
    const obs = { points, weights: new Float64Array(k).fill(1), depth: null, scale };
    const offsets = new Float64Array(3 * model.evaluator.rig.jointCount);
    const problem = new HandFitProblem(
      model,
      hands.keypoints.left,
      hands.space,
      'left',
      body.truth,
      offsets,
      body.camera,
      obs,
    );
    const n = normal(random(8));
    const state = {
      wrist: Float64Array.from([0.1, -0.1, 0.05]),
      coefficients: Float64Array.from({ length: hands.space.componentCount }, () => 0.5 * n()),
    };
    const lin = problem.linearise(state);
    const P = problem.parameterCount;
    const g = new Float64Array(P);
    for (let p = 0; p < P; p++)
      for (let r = 0; r < lin.residuals.length; r++) g[p] += 2 * lin.jacobian[r * P + p] * lin.residuals[r];
    let worst = 0;
    for (const dir of [Array.from(g), ...Array.from({ length: 6 }, () => Array.from(g, () => n()))]) {
      const norm = Math.hypot(...dir);
      const h = 2e-3;
      const step = (t: number) => Float64Array.from(dir, (v) => (t * v) / norm);
      const fd =
        (problem.energy(problem.retract(state, step(h))).energy -
          problem.energy(problem.retract(state, step(-h))).energy) /
        (2 * h);
      const an = dir.reduce((sum, v, p) => sum + (v / norm) * g[p], 0);
      worst = Math.max(worst, Math.abs(fd - an) / Math.hypot(...g));
    }
    console.log(`hand fit gradient: relative ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-3);
  });

  it('fits both hands of 5 bodies: 21 keypoints 8.6 mm from the truth with the wrists aligned and 2.3 px (mean hands of stage 1: 33.9 mm, 20.1 px), means measured', async () => {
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
    expect(mean('px2')).toBeLessThan(3.4);
    expect(mean('stage2')).toBeLessThan(mean('stage1') / 2);
  }, 120_000);
});
