/**
 * Stage 2, expressions: the face keypoints' expression Jacobian A (TypeScript, from the basis, skin
 * and G) against the crate's mesh path (blend, skin, keypoints with β^f_i = 1: exact, the model is
 * linear in β^f), the 2D similarity alignment, and expressions fitted on synthetic bodies.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { alignSimilarity2, ExpressionFitProblem } from '../../src/fit/solve/ExpressionFitProblem';
import { type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import type { KeypointObservations } from '../../src/fit/solve/KeypointFitProblem';
import { eulerToMatrix } from '../../src/fit/solve/rotation';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { faceErrorsOf, makeBody, normal, random } from './fitSynthetic';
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

/** Face observations of weight 1, scaled by their box (as `fitBody` makes them). */
function partObservationsForTest(points: ArrayLike<number>, count: number): KeypointObservations {
  const p = Float64Array.from(points);
  const us = Array.from({ length: count }, (_, k) => p[2 * k]);
  const vs = Array.from({ length: count }, (_, k) => p[2 * k + 1]);
  const scale = Math.max(Math.max(...us) - Math.min(...us), Math.max(...vs) - Math.min(...vs));
  return { points: p, weights: new Float64Array(count).fill(1), depth: null, scale };
}

describe('stage 2: expressions', () => {
  let model: BodyKeypointModel;
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
  });

  it("gives the face keypoints' expression Jacobian within 2e-6 m of the crate's mesh path (measured 2.3e-7, f32, on displacements up to 37 mm)", () => {
    const face = model.face;
    if (!face) throw new Error('the default model has face keypoints and expressions');
    const body = makeBody(model, 3);
    const base = model.evaluator.meshes[0];
    base.expressionCoefficients.fill(0);
    model.poseRig(body.truth, null, { rest: true });
    const { q0, a } = face.linearise();
    const E = face.expressionCount;
    let worst = 0;
    let largest = 0;
    for (let i = 0; i < E; i++) {
      base.expressionCoefficients.fill(0);
      base.expressionCoefficients[i] = 1;
      model.evaluator.evaluate();
      face.keypoints.setRestVertices(model.evaluator.rig, model.evaluator.top);
      face.keypoints.evaluate(model.evaluator.rig, false);
      const q = face.keypoints.positions;
      for (let r = 0; r < q.length; r++) {
        largest = Math.max(largest, Math.abs(q[r] - q0[r]));
        worst = Math.max(worst, Math.abs(q[r] - q0[r] - a[r * E + i]));
      }
    }
    base.expressionCoefficients.fill(0);
    console.log(
      `expression Jacobian vs mesh path: ${worst.toExponential(2)} m (largest displacement ${largest.toFixed(4)} m)`,
    );
    expect(largest).toBeGreaterThan(1e-3);
    expect(worst).toBeLessThan(2e-6);
  });

  it('has a gradient 2·J̃ᵀr̃ within 3e-6 of directional central differences of E, relative to ‖∇E‖ (measured 2.8e-7: the alignment is optimal for E itself)', () => {
    const face = model.face;
    if (!face) throw new Error('the default model has face keypoints and expressions');
    const body = makeBody(model, 4, { expression: true });
    model.evaluator.meshes[0].expressionCoefficients.fill(0);
    model.poseRig(body.truth, null, { rest: true });
    const { q0, a } = face.linearise();
    const obs = partObservationsForTest(body.input.face?.keypoints ?? [], face.keypoints.count);
    const problem = new ExpressionFitProblem(q0, a, body.camera, obs);
    const state = Float64Array.from({ length: face.expressionCount }, (_, i) => 0.3 + 0.2 * Math.sin(i));
    const lin = problem.linearise(state);
    const E = face.expressionCount;
    const g = new Float64Array(E);
    for (let i = 0; i < E; i++)
      for (let r = 0; r < lin.residuals.length; r++) g[i] += 2 * lin.jacobian[r * E + i] * lin.residuals[r];
    const n = normal(random(6));
    let worst = 0;
    for (const dir of [Array.from(g), ...Array.from({ length: 6 }, () => Array.from(g, () => n()))]) {
      const norm = Math.hypot(...dir);
      const h = 1e-4;
      // Unclamped steps: the state is inside (0, 1).
      const at = (t: number) => state.map((v, i) => v + (t * dir[i]) / norm);
      const fd = (problem.energy(at(h)).energy - problem.energy(at(-h)).energy) / (2 * h);
      const an = dir.reduce((sum, v, i) => sum + (v / norm) * g[i], 0);
      worst = Math.max(worst, Math.abs(fd - an) / Math.hypot(...g));
    }
    console.log(`expression gradient: relative ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(3e-6);
  });

  it('aligns by the optimal 2D similarity: recovers a known one exactly', () => {
    const u = random(2);
    const p = Float64Array.from({ length: 44 }, () => 100 * u());
    const [s, phi, tx, ty] = [1.3, 0.4, 12, -7];
    const x = new Float64Array(44);
    for (let n = 0; n < 22; n++) {
      x[2 * n] = s * (Math.cos(phi) * p[2 * n] - Math.sin(phi) * p[2 * n + 1]) + tx;
      x[2 * n + 1] = s * (Math.sin(phi) * p[2 * n] + Math.cos(phi) * p[2 * n + 1]) + ty;
    }
    const sim = alignSimilarity2(p, x, new Float64Array(22).fill(1));
    expect(Math.abs(sim.scale - s)).toBeLessThan(1e-12);
    expect(Math.abs(sim.angle - phi)).toBeLessThan(1e-12);
    expect(Math.abs(sim.translation[0] - tx) + Math.abs(sim.translation[1] - ty)).toBeLessThan(1e-9);
  });

  it('fits the expressions of 5 bodies: face keypoints 0.90 mm from the truth after Procrustes (1.38 mm without expressions), coefficients 0.141 RMS (0.186 at zero), means measured', async () => {
    const rows: { before: number; after: number; coefficient: number; zero: number }[] = [];
    for (const seed of [1, 2, 3, 4, 5]) {
      const body = makeBody(model, seed, { expression: true });
      const r = await fitBody(model, body.input);
      expect(r.energies.map((e) => e.stage)).toEqual(['initialise', 'body', 'expression']);
      const fitted = stateOf(r);
      const offsets = Float64Array.from(r.parameters.pose.rotations).map((v, i) => v - model.rotationsOf(fitted)[i]);
      const before = faceErrorsOf(model, body, fitted, offsets, null);
      const after = faceErrorsOf(model, body, fitted, offsets, Float64Array.from(r.parameters.expression));
      rows.push({
        before: before.alignedMm,
        after: after.alignedMm,
        coefficient: after.coefficientRms,
        zero: before.coefficientRms,
      });
      console.log(
        `seed ${seed}: face ${before.alignedMm.toFixed(2)} → ${after.alignedMm.toFixed(2)} mm, coefficients RMS ${before.coefficientRms.toFixed(3)} → ${after.coefficientRms.toFixed(3)}`,
      );
    }
    const mean = (k: keyof (typeof rows)[number]) => rows.reduce((s, r) => s + r[k], 0) / rows.length;
    console.log(
      `means: face mm ${mean('before').toFixed(2)} → ${mean('after').toFixed(2)}, coefficients ${mean('zero').toFixed(3)} → ${mean('coefficient').toFixed(3)}`,
    );
    // Deterministic fits: the face error ~1.5x its measured mean; the coefficients must beat leaving them at zero.
    expect(mean('after')).toBeLessThan(1.3);
    expect(mean('after')).toBeLessThan(mean('before'));
    expect(mean('coefficient')).toBeLessThan(mean('zero'));
  }, 120_000);
});
