/**
 * The vertex-centric baseline (`VertexCentricModel`, the SMPLify-X analog of docs/fitting.md): its
 * shape components against the rest mesh they come from, its keypoint regressor against the model's
 * own keypoints, its Jacobian in the solver's parameters against central differences, and the
 * symmetric eigen-solver under its PCA.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { observationsOf } from '../../src/fit/solve/fitBody';
import { DEFAULT_STAGE1_WEIGHTS, KeypointFitProblem } from '../../src/fit/solve/KeypointFitProblem';
import { symmetricEigen } from '../../src/fit/solve/linalg';
import { VertexCentricModel } from '../../src/fit/solve/VertexCentricModel';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { makeBody, normal, random } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';

describe('symmetricEigen', () => {
  it('decomposes a random symmetric 12×12 matrix: A·u = λu within 1e-10, orthonormal, decreasing', () => {
    const n = 12;
    const u = normal(random(3));
    const b = Float64Array.from({ length: n * n }, () => u());
    const a = new Float64Array(n * n);
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) a[i * n + j] = b[i * n + j] + b[j * n + i];
    const { values, vectors } = symmetricEigen(a, n);
    let worst = 0;
    let ortho = 0;
    for (let c = 0; c < n; c++) {
      for (let r = 0; r < n; r++) {
        let s = 0;
        for (let k = 0; k < n; k++) s += a[r * n + k] * vectors[k * n + c];
        worst = Math.max(worst, Math.abs(s - values[c] * vectors[r * n + c]));
      }
      for (let d = 0; d < n; d++) {
        let s = 0;
        for (let k = 0; k < n; k++) s += vectors[k * n + c] * vectors[k * n + d];
        ortho = Math.max(ortho, Math.abs(s - (c === d ? 1 : 0)));
      }
      if (c > 0) expect(values[c]).toBeLessThanOrEqual(values[c - 1]);
    }
    console.log(`eigen residual ${worst.toExponential(2)}, orthonormality ${ortho.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-10);
    expect(ortho).toBeLessThan(1e-10);
  });
});

describe('VertexCentricModel', () => {
  let model: VertexCentricModel;
  let ours: BodyKeypointModel;
  beforeAll(async () => {
    const [kinematics, atlas] = [await Kinematics.load(), await loadDefaultModel()];
    model = VertexCentricModel.createVertexCentric(kinematics, atlas);
    ours = BodyKeypointModel.create(kinematics, atlas);
  }, 120_000);

  it('has orthonormal shape directions whose variances decrease; on bodies from the priors each is a skeleton or a surface direction (measured: 10 and 6 of 16)', () => {
    const K = model.evaluator.rig.componentCount;
    const n = model.shapeBasis.length / K;
    let ortho = 0;
    for (let c = 0; c < K; c++) {
      for (let d = 0; d < K; d++) {
        let s = 0;
        for (let r = 0; r < n; r++) s += model.shapeBasis[r * K + c] * model.shapeBasis[r * K + d];
        ortho = Math.max(ortho, Math.abs(s - (c === d ? 1 : 0)));
      }
      if (c > 0) expect(model.variances[c]).toBeLessThanOrEqual(model.variances[c - 1]);
    }
    expect(ortho).toBeLessThan(1e-9);
    // The share of each direction in the skeleton's coefficients: neither block alone.
    const shares = Array.from({ length: K }, (_, c) => {
      let s = 0;
      for (let r = 0; r < K; r++) s += model.shapeBasis[r * K + c] ** 2;
      return s;
    });
    console.log(`skeleton share per component: ${shares.map((s) => s.toFixed(2)).join(' ')}`);
    console.log(`variances m²: ${Array.from(model.variances, (v) => v.toExponential(2)).join(' ')}`);
    // The surface basis is orthogonal to the skeleton's vertex motion, so the raw-vertex PCA does not mix them.
    expect(shares.every((s) => s < 0.05 || s > 0.95)).toBe(true);
    expect(shares.filter((s) => s > 0.95).length).toBeGreaterThan(0);
    expect(shares.filter((s) => s < 0.05).length).toBeGreaterThan(0);
  });

  it('regresses the model’s 33 keypoints from vertices: within 30 mm of the model’s own on average on posed bodies from the priors (measured mean 3.2 mm, worst 28 mm)', () => {
    const K = model.evaluator.rig.componentCount;
    const n = normal(random(17));
    const [q, t] = [new Float64Array(3 * model.count), new Float64Array(3 * model.count)];
    let [worst, sum, count] = [0, 0, 0];
    for (let b = 0; b < 5; b++) {
      const state: BodyState = {
        ...model.createState(),
        skeleton: Float64Array.from({ length: K }, () => n()),
        latent: Float64Array.from({ length: model.decoder.latentSize }, () => n()),
      };
      model.evaluate(state, q);
      // The model's own keypoints at the same (β^k, β^s) and pose: the regressor's target.
      const shape = model.shapeOf(state);
      ours.evaluator.meshes[0].surfaceCoefficients.set(shape.surface);
      ours.evaluate({ ...state, skeleton: Float64Array.from(shape.skeleton) }, t, undefined, { rest: true });
      for (let k = 0; k < model.count; k++) {
        const d = Math.hypot(q[3 * k] - t[3 * k], q[3 * k + 1] - t[3 * k + 1], q[3 * k + 2] - t[3 * k + 2]);
        worst = Math.max(worst, d);
        sum += d;
        count++;
      }
    }
    console.log(
      `regressed keypoints: mean ${((1000 * sum) / count).toFixed(2)} mm, worst ${(1000 * worst).toFixed(2)} mm`,
    );
    expect(sum / count).toBeLessThan(0.03);
  });

  it('differentiates its keypoints in the shape b within 3e-4 m of central differences (measured 3.0e-5; ω, τ, z within 3e-3, measured 1.3e-4, 2.8e-5, 8.8e-4 with the correctives’ X̃ held, as ours)', () => {
    const body = makeBody(model, 11);
    const u = normal(random(5));
    const state: BodyState = {
      ...body.truth,
      latent: body.truth.latent.map((v) => v + 0.3 * u()),
      skeleton: body.truth.skeleton.map((v) => v + 0.3 * u()),
    };
    const problem = new KeypointFitProblem(
      model,
      body.camera,
      observationsOf(body.input, model.count),
      DEFAULT_STAGE1_WEIGHTS,
    );
    const N = model.count;
    const P = model.layout.count;
    const q = new Float64Array(3 * N);
    const jac = new Float64Array(3 * N * P);
    model.evaluate(state, q, jac);
    const h = 4e-3;
    const worstBy: Record<string, number> = {};
    const block = (p: number) =>
      p < 3 ? 'rotation' : p < 6 ? 'translation' : p < model.layout.latent ? 'shape' : 'latent';
    let largestShape = 0;
    for (let p = 0; p < P; p++) {
      const d = new Float64Array(P);
      d[p] = h;
      const [qa, qb] = [new Float64Array(3 * N), new Float64Array(3 * N)];
      model.evaluate(problem.retract(state, d), qa);
      d[p] = -h;
      model.evaluate(problem.retract(state, d), qb);
      for (let r = 0; r < 3 * N; r++) {
        const e = Math.abs((qa[r] - qb[r]) / (2 * h) - jac[r * P + p]);
        worstBy[block(p)] = Math.max(worstBy[block(p)] ?? 0, e);
        if (block(p) === 'shape') largestShape = Math.max(largestShape, Math.abs(jac[r * P + p]));
      }
    }
    console.log(
      `vertex-centric Jacobian per block: ${JSON.stringify(worstBy)}; largest shape entry ${largestShape.toFixed(4)} m`,
    );
    expect(worstBy.shape).toBeLessThan(3e-4);
    for (const e of Object.values(worstBy)) expect(e).toBeLessThan(3e-3);
  });
});
