import type { PosePriorMeta } from '../../model/modelMeta';
import { readOnnxInitializers } from './onnxInitializers';
import { eulerRateInverse, matrixToEuler } from './rotation';

const SLOPE = 0.2;

/**
 * The VAE pose prior's decoder (`pose_prior_decoder.onnx`, docs/model-format.md "Pose prior") in
 * TypeScript from the graph's own weights: z → MLP (LeakyReLU 0.2, two hidden layers) → 6D per joint
 * (+ the identity's) → Gram-Schmidt → R_j → XYZ Euler angles θ_j, with the exact forward-mode
 * Jacobian ∂θ/∂z. Analytic rather than finite differences through onnxruntime: one decode with its
 * Jacobian is a few milliseconds, synchronous, and exact to rounding.
 */
export class PoseDecoder {
  /** Latent size (32). */
  readonly latentSize: number;
  /** `[B]` the model joints the decoder poses, in output order. */
  readonly joints: readonly number[];
  private readonly layers: { w: Float32Array; b: Float32Array; inputs: number; outputs: number }[];

  /**
   * @param layers per layer `w` `[in,out]` row-major and `b` `[out]` (the graph's `dN.W`, `dN.b`)
   * @param joints `[B]` model joints of the outputs
   */
  constructor(layers: { w: Float32Array; b: Float32Array }[], joints: readonly number[]) {
    this.joints = joints;
    this.layers = layers.map(({ w, b }) => ({ w, b, inputs: w.length / b.length, outputs: b.length }));
    for (let l = 1; l < this.layers.length; l++) {
      if (this.layers[l].inputs !== this.layers[l - 1].outputs)
        throw new Error(`PoseDecoder: layer ${l} sizes disagree`);
    }
    this.latentSize = this.layers[0].inputs;
    const last = this.layers[this.layers.length - 1].outputs;
    if (last !== 6 * joints.length) {
      throw new Error(
        `PoseDecoder: the last layer gives ${last} values, ${joints.length} joints need ${6 * joints.length}`,
      );
    }
  }

  /**
   * Reads the decoder's weights from its ONNX bytes (initialisers `d1.W`, `d1.b`, …).
   * @throws Error when a layer is missing or its shape disagrees with `meta`
   */
  static fromOnnx(bytes: ArrayBuffer | Uint8Array, meta: PosePriorMeta): PoseDecoder {
    const init = readOnnxInitializers(bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes));
    const layers: { w: Float32Array; b: Float32Array }[] = [];
    for (let l = 1; init.has(`d${l}.W`); l++) {
      const w = init.get(`d${l}.W`);
      const b = init.get(`d${l}.b`);
      if (!w || !b || w.dims.length !== 2 || w.dims[1] !== b.values.length) {
        throw new Error(`PoseDecoder: d${l}.W / d${l}.b missing or of inconsistent shape`);
      }
      layers.push({ w: w.values, b: b.values });
    }
    if (layers.length === 0) throw new Error('PoseDecoder: no layer d1.W in the decoder graph');
    const decoder = new PoseDecoder(layers, meta.joints);
    if (decoder.latentSize !== meta.latent) {
      throw new Error(`PoseDecoder: the graph takes ${decoder.latentSize} latents, model.json says ${meta.latent}`);
    }
    return decoder;
  }

  /**
   * Decodes `z` `[L]`.
   * @param angles out `[B,3]` XYZ Euler angles per joint of {@link PoseDecoder.joints}, radians
   * @param jacobian out (optional) `[B·3, L]` row-major ∂θ/∂z
   * @param rotations out (optional) `[B,3,3]` row-major R_j (columns are the Gram-Schmidt x, y, z)
   */
  decode(z: ArrayLike<number>, angles: Float64Array, jacobian?: Float64Array, rotations?: Float64Array): void {
    const L = this.latentSize;
    if (z.length !== L) throw new Error(`PoseDecoder.decode: z has ${z.length} values, expected ${L}`);
    let h = Float64Array.from(z);
    // Tangents [units, L]: ∂h/∂z, forward mode.
    let t: Float64Array | null = null;
    if (jacobian) {
      t = new Float64Array(L * L);
      for (let i = 0; i < L; i++) t[i * L + i] = 1;
    }
    this.layers.forEach(({ w, b, inputs, outputs }, l) => {
      const hidden = l < this.layers.length - 1;
      const out = Float64Array.from(b);
      for (let i = 0; i < inputs; i++) {
        const hi = h[i];
        const row = i * outputs;
        for (let o = 0; o < outputs; o++) out[o] += hi * w[row + o];
      }
      if (t) {
        const nt = new Float64Array(outputs * L);
        for (let i = 0; i < inputs; i++) {
          const ti = t.subarray(i * L, i * L + L);
          const row = i * outputs;
          for (let o = 0; o < outputs; o++) {
            const wio = w[row + o];
            if (wio === 0) continue;
            const base = o * L;
            for (let k = 0; k < L; k++) nt[base + k] += wio * ti[k];
          }
        }
        if (hidden) {
          for (let o = 0; o < outputs; o++) {
            if (out[o] < 0) for (let k = 0; k < L; k++) nt[o * L + k] *= SLOPE;
          }
        }
        t = nt;
      }
      if (hidden) for (let o = 0; o < outputs; o++) if (out[o] < 0) out[o] *= SLOPE;
      h = out;
    });
    const R = new Float64Array(9);
    const theta = new Float64Array(3);
    const da = new Float64Array(3);
    const db = new Float64Array(3);
    for (let j = 0; j < this.joints.length; j++) {
      const f = 6 * j;
      const a = [h[f] + 1, h[f + 1], h[f + 2]];
      const b = [h[f + 3], h[f + 4] + 1, h[f + 5]];
      const an = Math.hypot(a[0], a[1], a[2]);
      const x = a.map((v) => v / an);
      const p = x[0] * b[0] + x[1] * b[1] + x[2] * b[2];
      const yu = b.map((v, i) => v - p * x[i]);
      const yn = Math.hypot(yu[0], yu[1], yu[2]);
      const y = yu.map((v) => v / yn);
      const zc = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
      for (let r = 0; r < 3; r++) {
        R[3 * r] = x[r];
        R[3 * r + 1] = y[r];
        R[3 * r + 2] = zc[r];
      }
      rotations?.set(R, 9 * j);
      matrixToEuler(R, theta);
      angles.set(theta, 3 * j);
      if (!jacobian || !t) continue;
      const Einv = eulerRateInverse(theta[0], theta[1]);
      for (let k = 0; k < L; k++) {
        for (let c = 0; c < 3; c++) {
          da[c] = t[(f + c) * L + k];
          db[c] = t[(f + 3 + c) * L + k];
        }
        const xa = x[0] * da[0] + x[1] * da[1] + x[2] * da[2];
        const dx = [0, 1, 2].map((c) => (da[c] - x[c] * xa) / an);
        const dp = dx[0] * b[0] + dx[1] * b[1] + dx[2] * b[2] + x[0] * db[0] + x[1] * db[1] + x[2] * db[2];
        const dyu = [0, 1, 2].map((c) => db[c] - dp * x[c] - p * dx[c]);
        const yd = y[0] * dyu[0] + y[1] * dyu[1] + y[2] * dyu[2];
        const dy = [0, 1, 2].map((c) => (dyu[c] - y[c] * yd) / yn);
        const dz = [
          dx[1] * y[2] - dx[2] * y[1] + x[1] * dy[2] - x[2] * dy[1],
          dx[2] * y[0] - dx[0] * y[2] + x[2] * dy[0] - x[0] * dy[2],
          dx[0] * y[1] - dx[1] * y[0] + x[0] * dy[1] - x[1] * dy[0],
        ];
        // dR·Rᵀ = Σ_c dR[:,c] R[:,c]ᵀ is skew; its axial vector is the angular velocity ω (parent frame).
        const cols = [dx, dy, dz];
        const cr = [x, y, zc];
        const S = (r: number, s: number) => cols[0][r] * cr[0][s] + cols[1][r] * cr[1][s] + cols[2][r] * cr[2][s];
        const w0 = 0.5 * (S(2, 1) - S(1, 2));
        const w1 = 0.5 * (S(0, 2) - S(2, 0));
        const w2 = 0.5 * (S(1, 0) - S(0, 1));
        for (let c = 0; c < 3; c++) {
          jacobian[(3 * j + c) * L + k] = Einv[3 * c] * w0 + Einv[3 * c + 1] * w1 + Einv[3 * c + 2] * w2;
        }
      }
    }
  }
}
