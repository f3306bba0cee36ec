import type { PosePriorMeta } from '../../model/modelMeta';
import { readOnnxInitializers } from './onnxInitializers';
import { sixDToEuler } from './sixD';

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
  private readonly layers: { w: Float32Array; wt: Float64Array; b: Float32Array; inputs: number; outputs: number }[];

  /**
   * @param layers per layer `w` `[in,out]` row-major and `b` `[out]` (the graph's `dN.W`, `dN.b`)
   * @param joints `[B]` model joints of the outputs
   */
  constructor(layers: { w: Float32Array; b: Float32Array }[], joints: readonly number[]) {
    this.joints = joints;
    this.layers = layers.map(({ w, b }) => {
      const [inputs, outputs] = [w.length / b.length, b.length];
      // Wᵀ `[out,in]` in float64: the tangents' products become contiguous dot products.
      const wt = new Float64Array(w.length);
      for (let i = 0; i < inputs; i++) for (let o = 0; o < outputs; o++) wt[o * inputs + i] = w[i * outputs + o];
      return { w, wt, b, inputs, outputs };
    });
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
    // Tangents ∂h/∂z, forward mode, direction-major `[L, units]`.
    let t: Float64Array | null = null;
    if (jacobian) {
      t = new Float64Array(L * L);
      for (let i = 0; i < L; i++) t[i * L + i] = 1;
    }
    this.layers.forEach(({ w, wt, b, inputs, outputs }, l) => {
      const hidden = l < this.layers.length - 1;
      const out = Float64Array.from(b);
      for (let i = 0; i < inputs; i++) {
        const hi = h[i];
        const row = i * outputs;
        for (let o = 0; o < outputs; o++) out[o] += hi * w[row + o];
      }
      if (t) {
        const nt = new Float64Array(L * outputs);
        for (let k = 0; k < L; k++) {
          const tk = k * inputs;
          for (let o = 0; o < outputs; o++) {
            const wo = o * inputs;
            let acc = 0;
            for (let i = 0; i < inputs; i++) acc += wt[wo + i] * t[tk + i];
            nt[k * outputs + o] = hidden && out[o] < 0 ? SLOPE * acc : acc;
          }
        }
        t = nt;
      }
      if (hidden) for (let o = 0; o < outputs; o++) if (out[o] < 0) out[o] *= SLOPE;
      h = out;
    });
    // sixDToEuler reads unit-major tangents `[units, L]`.
    let tangents: Float64Array | null = null;
    if (t) {
      const units = h.length;
      tangents = new Float64Array(units * L);
      for (let k = 0; k < L; k++) for (let u = 0; u < units; u++) tangents[u * L + k] = t[k * units + u];
    }
    const R = rotations ? new Float64Array(9) : undefined;
    for (let j = 0; j < this.joints.length; j++) {
      sixDToEuler(h, 6 * j, tangents, L, angles, 3 * j, jacobian ?? null, R);
      if (R && rotations) rotations.set(R, 9 * j);
    }
  }
}
