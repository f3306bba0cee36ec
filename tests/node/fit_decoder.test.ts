/**
 * The pose prior's decoder in TypeScript (`src/fit/solve/PoseDecoder.ts`) against Python
 * onnxruntime's outputs of the same graph (`tests/fixtures/learned/onnx.json`), and its Jacobian ∂θ/∂z
 * against central differences; the rotation helpers against each other.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { PoseDecoder } from '../../src/fit/solve/PoseDecoder';
import { eulerRateInverse, eulerToMatrix, matrixToEuler, rotationVectorToMatrix } from '../../src/fit/solve/rotation';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadDefaultModel } from './kinematicsModel';

interface Tensor {
  dims: number[];
  data: number[];
}
const fixture = JSON.parse(readFileSync(new URL('../fixtures/learned/onnx.json', import.meta.url), 'utf8')) as {
  cases: { file: string; inputs: Record<string, Tensor>; outputs: Record<string, Tensor> }[];
};

/** A seeded uniform generator (mulberry32). */
function random(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

describe('PoseDecoder (the VAE decoder in TypeScript)', () => {
  let model: AtlasModel;
  let decoder: PoseDecoder;
  beforeAll(async () => {
    model = await loadDefaultModel();
    const meta = model.meta.learned.posePrior;
    if (!meta) throw new Error('the default model has no pose prior');
    decoder = PoseDecoder.fromOnnx(model.file(meta.decoder), meta);
  });

  it('decodes the rotations Python onnxruntime gave within 3e-6 (measured 2.3e-7)', () => {
    const c = fixture.cases.find((x) => x.file === 'pose_prior_decoder.onnx');
    if (!c) throw new Error('no decoder case in the fixture');
    const [N, L] = c.inputs.latent.dims;
    const B = decoder.joints.length;
    const angles = new Float64Array(3 * B);
    const rotations = new Float64Array(9 * B);
    let worst = 0;
    let worstEuler = 0;
    for (let n = 0; n < N; n++) {
      decoder.decode(c.inputs.latent.data.slice(n * L, n * L + L), angles, undefined, rotations);
      const want = c.outputs.rotations.data.slice(n * 9 * B, (n + 1) * 9 * B);
      for (let i = 0; i < want.length; i++) worst = Math.max(worst, Math.abs(rotations[i] - want[i]));
      for (let j = 0; j < B; j++) {
        const m = eulerToMatrix(angles[3 * j], angles[3 * j + 1], angles[3 * j + 2]);
        for (let i = 0; i < 9; i++) worstEuler = Math.max(worstEuler, Math.abs(m[i] - want[9 * j + i]));
      }
    }
    console.log(
      `decoder vs onnxruntime: rotations ${worst.toExponential(2)}, via Euler ${worstEuler.toExponential(2)}`,
    );
    expect(worst).toBeLessThan(3e-6);
    expect(worstEuler).toBeLessThan(3e-6);
  });

  it('differentiates θ(z) within 1e-9 of central differences (measured 8.3e-11, step 1e-5)', () => {
    const L = decoder.latentSize;
    const B = decoder.joints.length;
    const rand = random(7);
    let worst = 0;
    for (let trial = 0; trial < 3; trial++) {
      const z = Float64Array.from({ length: L }, () => 2 * rand() - 1);
      const angles = new Float64Array(3 * B);
      const jac = new Float64Array(3 * B * L);
      decoder.decode(z, angles, jac);
      const h = 1e-5;
      const plus = new Float64Array(3 * B);
      const minus = new Float64Array(3 * B);
      for (let k = 0; k < L; k++) {
        const zp = z.slice();
        zp[k] += h;
        decoder.decode(zp, plus);
        zp[k] -= 2 * h;
        decoder.decode(zp, minus);
        for (let r = 0; r < 3 * B; r++)
          worst = Math.max(worst, Math.abs((plus[r] - minus[r]) / (2 * h) - jac[r * L + k]));
      }
    }
    console.log(`decoder Jacobian vs central differences: ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-9);
  });

  it('rotation helpers agree: Euler round trip, E⁻¹ against the Euler rates, Rodrigues orthonormal, within 1e-8', () => {
    const rand = random(3);
    let worst = 0;
    for (let t = 0; t < 50; t++) {
      const e = [3 * rand() - 1.5, 2.8 * rand() - 1.4, 3 * rand() - 1.5];
      const back = matrixToEuler(eulerToMatrix(e[0], e[1], e[2]));
      for (let i = 0; i < 3; i++) worst = Math.max(worst, Math.abs(back[i] - e[i]));
      // ω from a small Euler step (dR·Rᵀ) mapped back by E⁻¹ gives the step.
      const h = 1e-6;
      const R = eulerToMatrix(e[0], e[1], e[2]);
      const Einv = eulerRateInverse(e[0], e[1]);
      for (let k = 0; k < 3; k++) {
        const ep = [...e];
        ep[k] += h;
        const Rp = eulerToMatrix(ep[0], ep[1], ep[2]);
        const S = (r: number, s: number) =>
          [0, 1, 2].reduce((acc, c) => acc + ((Rp[3 * r + c] - R[3 * r + c]) / h) * R[3 * s + c], 0);
        const w = [S(2, 1), S(0, 2), S(1, 0)];
        for (let c = 0; c < 3; c++) {
          const rate = Einv[3 * c] * w[0] + Einv[3 * c + 1] * w[1] + Einv[3 * c + 2] * w[2];
          worst = Math.max(worst, Math.abs(rate - (c === k ? 1 : 0)) * 1e-3);
        }
      }
      const Q = rotationVectorToMatrix([rand() - 0.5, rand() - 0.5, rand() - 0.5]);
      for (let i = 0; i < 3; i++)
        for (let j = 0; j < 3; j++) {
          const d = Q[i] * Q[j] + Q[3 + i] * Q[3 + j] + Q[6 + i] * Q[6 + j] - (i === j ? 1 : 0);
          worst = Math.max(worst, Math.abs(d));
        }
    }
    expect(worst).toBeLessThan(1e-8);
  });
});
