/**
 * Every residual block of stage 1 against central differences: the camera's projection, the body
 * keypoints in the solver's parameters (root rotation vector, translation, β^k, the decoder's z,
 * through the crate's f32 Jacobian), the depth term's residuals (exact: linear in the depths), and
 * the IRLS gradient of the Geman–McClure term (J̃ᵀr̃ = ½∇E).
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { FitCamera } from '../../src/fit/solve/FitCamera';
import { observationsOf } from '../../src/fit/solve/fitBody';
import { DEFAULT_STAGE1_WEIGHTS, KeypointFitProblem } from '../../src/fit/solve/KeypointFitProblem';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { makeBody, normal, random } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';

describe('stage 1 Jacobians against central differences', () => {
  let model: BodyKeypointModel;
  let state: BodyState;
  let problem: KeypointFitProblem;
  const params = () => model.layout.count;
  const unit = (p: number, h: number) => {
    const d = new Float64Array(params());
    d[p] = h;
    return d;
  };
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
    const body = makeBody(model, 11);
    // A state away from the truth, so that every residual is non-zero.
    const n = normal(random(5));
    state = {
      ...body.truth,
      latent: body.truth.latent.map((v) => v + 0.3 * n()),
      skeleton: body.truth.skeleton.map((v) => v + 0.3 * n()),
      translation: body.truth.translation.map((v) => v + 0.05 * n()),
    };
    problem = new KeypointFitProblem(
      model,
      body.camera,
      observationsOf(body.input, model.count),
      DEFAULT_STAGE1_WEIGHTS,
      {
        correctives: false,
      },
    );
  });

  it('projects with a Jacobian within 1e-6 px/m of central differences (measured 5.9e-8, f64)', () => {
    const cam = FitCamera.fromFocal35mm(1080, 1440, 28);
    const u = random(1);
    const pts = Float64Array.from({ length: 30 }, (_, i) => (i % 3 === 2 ? -2 - 3 * u() : u() - 0.5));
    const jac = new Float64Array(60);
    cam.project(pts, new Float64Array(20), jac);
    let worst = 0;
    const h = 1e-6;
    for (let i = 0; i < pts.length; i++) {
      const [a, b] = [pts.slice(), pts.slice()];
      a[i] += h;
      b[i] -= h;
      const [ua, ub] = [new Float64Array(20), new Float64Array(20)];
      cam.project(a, ua);
      cam.project(b, ub);
      const n = Math.floor(i / 3);
      for (let r = 0; r < 2; r++) {
        const fd = (ua[2 * n + r] - ub[2 * n + r]) / (2 * h);
        worst = Math.max(worst, Math.abs(fd - jac[6 * n + 3 * r + (i % 3)]));
      }
    }
    console.log(`camera Jacobian: ${worst.toExponential(2)} px/m`);
    expect(worst).toBeLessThan(1e-6);
  });

  it('differentiates the keypoints in (ω, τ, β^k, z) within 3e-4 m of central differences (measured 3.1e-5, f32 crate, step 4e-3)', () => {
    const N = model.count;
    const q = new Float64Array(3 * N);
    const jac = new Float64Array(3 * N * params());
    model.evaluate(state, q, jac);
    const h = 4e-3;
    let worst = 0;
    const worstBy: Record<string, number> = {};
    const block = (p: number) =>
      p < 3 ? 'rotation' : p < 6 ? 'translation' : p < model.layout.latent ? 'skeleton' : 'latent';
    for (let p = 0; p < params(); p++) {
      const [qa, qb] = [new Float64Array(3 * N), new Float64Array(3 * N)];
      model.evaluate(problem.retract(state, unit(p, h)), qa);
      model.evaluate(problem.retract(state, unit(p, -h)), qb);
      for (let r = 0; r < 3 * N; r++) {
        const e = Math.abs((qa[r] - qb[r]) / (2 * h) - jac[r * params() + p]);
        worst = Math.max(worst, e);
        worstBy[block(p)] = Math.max(worstBy[block(p)] ?? 0, e);
      }
    }
    console.log(`keypoint Jacobian per block: ${JSON.stringify(worstBy)}`);
    expect(worst).toBeLessThan(3e-4);
  });

  it('gives depth residuals whose Jacobian is within 3e-3 of central differences (measured 3.3e-4 on entries up to 8.9; every other column) and removes scale and offset', () => {
    const lin = problem.linearise(state);
    const N = model.count;
    const rows = [2 * N, 3 * N];
    const h = 4e-3;
    let worst = 0;
    let largest = 0;
    for (let p = 0; p < params(); p += 2) {
      const a = problem.linearise(problem.retract(state, unit(p, h))).residuals;
      const b = problem.linearise(problem.retract(state, unit(p, -h))).residuals;
      for (let r = rows[0]; r < rows[1]; r++) {
        const j = lin.jacobian[r * params() + p];
        largest = Math.max(largest, Math.abs(j));
        worst = Math.max(worst, Math.abs((a[r] - b[r]) / (2 * h) - j));
      }
    }
    console.log(`depth Jacobian: ${worst.toExponential(2)} (largest entry ${largest.toFixed(1)})`);
    expect(worst).toBeLessThan(3e-3);
    // P annihilates any scale and offset of the detected depths: P(a·d + b) = 0.
    const o = problem.observations;
    const proj = KeypointFitProblem.depthProjector(o);
    let leak = 0;
    for (let i = 0; i < N; i++) {
      let s = 0;
      for (let k = 0; k < N; k++) s += proj[i * N + k] * (3.2 * (o.depth as Float64Array)[k] - 1.7);
      leak = Math.max(leak, Math.abs(s));
    }
    expect(leak).toBeLessThan(1e-10);
  });

  it('has an IRLS gradient 2·J̃ᵀr̃ of the Geman–McClure term within 1e-3 of directional central differences of E, relative to ‖∇E‖ (measured 9.1e-5)', () => {
    const lin = problem.linearise(state);
    const N = model.count;
    const g = new Float64Array(params());
    for (let p = 0; p < params(); p++)
      for (let r = 0; r < 2 * N; r++) g[p] += 2 * lin.jacobian[r * params() + p] * lin.residuals[r];
    // Directional derivatives along the gradient and along random directions (a whole-vector step
    // keeps the f32 rounding of the keypoints small against the change of E).
    const n = normal(random(9));
    const dirs = [Array.from(g), ...Array.from({ length: 6 }, () => Array.from(g, () => n()))];
    let worst = 0;
    for (const dir of dirs) {
      const norm = Math.hypot(...dir);
      const h = 2e-3;
      const step = (t: number) => Float64Array.from(dir, (v) => (t * v) / norm);
      const fd =
        (problem.energy(problem.retract(state, step(h))).terms.kps2d -
          problem.energy(problem.retract(state, step(-h))).terms.kps2d) /
        (2 * h);
      const an = dir.reduce((s, v, p) => s + (v / norm) * g[p], 0);
      worst = Math.max(worst, Math.abs(fd - an) / Math.hypot(...g));
    }
    console.log(`Geman–McClure gradient: relative ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-3);
  });
});
