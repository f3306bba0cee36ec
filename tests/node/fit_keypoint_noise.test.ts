/**
 * Stage 1's per-keypoint noise (`Stage1Weights.keypointNoiseScale`, chosen on the validation renders:
 * docs/fitting.md) and the evaluation's body parts (`bench/fit/bodyParts.ts`): the term reduces to the
 * scalar one with all multipliers 1, its IRLS gradient is the energy's, a multiplier m scales the
 * keypoint's residual by 1/m, a wrong length is refused; every joint has a part, and the parts'
 * means average back to the PA-PVE.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { BODY_PARTS, partMeans, partOfJoint, vertexParts } from '../../bench/fit/bodyParts';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { observationsOf } from '../../src/fit/solve/fitBody';
import { DEFAULT_STAGE1_WEIGHTS, KeypointFitProblem } from '../../src/fit/solve/KeypointFitProblem';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { makeBody, normal, random, type SyntheticBody } from './fitSynthetic';
import { loadDefaultModel, MODEL_JSON } from './kinematicsModel';
import { procrustesDistances, procrustesError } from './procrustes';

describe('per-keypoint noise in E_kps2d', () => {
  let model: BodyKeypointModel;
  let body: SyntheticBody;
  let state: BodyState;
  const problemWith = (scale?: number[]) =>
    new KeypointFitProblem(
      model,
      body.camera,
      observationsOf(body.input, model.count),
      { ...DEFAULT_STAGE1_WEIGHTS, keypointNoise: 0.01, keypointNoiseScale: scale },
      { correctives: false },
    );
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
    body = makeBody(model, 12);
    const n = normal(random(4));
    state = { ...body.truth, latent: body.truth.latent.map((v) => v + 0.3 * n()) };
  });

  it('equals the scalar term with every multiplier 1, and a multiplier m divides that keypoint’s residual by m', () => {
    const ones = problemWith(new Array(model.count).fill(1)).linearise(state);
    const plain = problemWith().linearise(state);
    expect(ones.energy).toBe(plain.energy);
    const scale = new Array(model.count).fill(1);
    scale[11] = 2; // the left shoulder: a torso keypoint, never dropped by makeBody
    // Far below the Geman–McClure scale the residual is e/m (ρ'≈1), so the keypoint's two rows halve.
    const halved = problemWith(scale).linearise(body.truth);
    const base = problemWith().linearise(body.truth);
    for (const r of [22, 23]) {
      expect(Math.abs(base.residuals[r])).toBeGreaterThan(1e-3);
      expect(halved.residuals[r] / base.residuals[r]).toBeCloseTo(0.5, 2);
    }
    expect(halved.residuals[0]).toBe(base.residuals[0]);
  });

  it('has an IRLS gradient 2·J̃ᵀr̃ within 1e-3 of central differences of E relative to ‖∇E‖ with random multipliers (measured below)', () => {
    const u = random(8);
    const problem = problemWith(Array.from({ length: model.count }, () => 0.5 + u()));
    const lin = problem.linearise(state);
    const N = model.count;
    const P = model.layout.count;
    const g = new Float64Array(P);
    for (let p = 0; p < P; p++) for (let r = 0; r < 2 * N; r++) g[p] += 2 * lin.jacobian[r * P + p] * lin.residuals[r];
    const n = normal(random(9));
    const dirs = [Array.from(g), ...Array.from({ length: 4 }, () => Array.from(g, () => n()))];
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
    console.log(`per-keypoint Geman–McClure gradient: relative ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-3);
  });

  it('refuses multipliers of the wrong length, naming them', () => {
    expect(() => problemWith([1, 2, 3]).linearise(state)).toThrow('keypointNoiseScale has 3 values, expected 33');
  });
});

describe('body parts of the evaluation', () => {
  it('gives every joint of the default model a part, every part vertices, and part means that average back to the PA-PVE', async () => {
    const meta = JSON.parse(readFileSync(MODEL_JSON, 'utf8')) as { joints: { name: string }[] };
    const names = meta.joints.map((j) => j.name);
    for (const name of names) expect(BODY_PARTS).toContain(partOfJoint(name));
    expect(() => partOfJoint('tail01')).toThrow('joint "tail01" has no body part');
    const model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
    const parts = vertexParts(model, names);
    const counts = BODY_PARTS.map((_, i) => parts.filter((p) => p === i).length);
    console.log(`vertices per part: ${BODY_PARTS.map((p, i) => `${p} ${counts[i]}`).join(', ')}`);
    for (const c of counts) expect(c).toBeGreaterThan(100);
    expect(() => vertexParts(model, names.slice(1))).toThrow(
      `${names.length - 1} joint names for a rig of ${names.length}`,
    );
    // Two bodies: the per-vertex distances' mean is the PA-PVE; the parts' vertex-weighted means too.
    const u = normal(random(2));
    const a = Float64Array.from(model.evaluator.positions);
    const b = a.map((v) => v + 0.01 * u());
    const d = procrustesDistances(a, b);
    const means = partMeans(d, parts);
    const weighted = BODY_PARTS.reduce((s, p, i) => s + means[p] * counts[i], 0) / parts.length;
    expect(weighted).toBeCloseTo(procrustesError(a, b), 12);
    model.dispose();
  });
});
