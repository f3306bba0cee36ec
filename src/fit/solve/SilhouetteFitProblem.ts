import type { DistanceField } from './DistanceField';
import type { FitCamera } from './FitCamera';
import type { LeastSquaresProblem, Linearisation } from './LevenbergMarquardt';
import type { PosedSurface } from './PosedSurface';

/** Stage 3's weights (docs/fitting.md, "Stage 3: surface from the silhouette"). */
export interface SilhouetteWeights {
  /** σ_m, the outline's noise as a fraction of the person's size in the mask. */
  outlineNoise: number;
  /** Total weight of the outline term (its sum is divided by the number of outline vertices). */
  outline: number;
  /** Geman–McClure scale where the model lies outside the mask, fraction of the person's size. */
  outsideScale: number;
  /** Weight, relative to outside, where the model's outline lies inside the mask (clothing widens it). */
  insideWeight: number;
  /** Geman–McClure scale where the model's outline lies inside the mask, fraction of the person's size. */
  insideScale: number;
  /** Total weight of the reverse term (mask outline → nearest model outline vertex); 0 turns it off. */
  reverse: number;
  /** Geman–McClure scale of the reverse term, fraction of the person's size. */
  reverseScale: number;
  /** Weight of ‖β^s‖² (β^s in standard deviations). */
  surface: number;
}

/** Default stage 3 weights. */
export const DEFAULT_SILHOUETTE_WEIGHTS: Readonly<SilhouetteWeights> = Object.freeze({
  outlineNoise: 0.005,
  outline: 800,
  outsideScale: 0.02,
  insideWeight: 0.3,
  insideScale: 0.002,
  reverse: 50,
  reverseScale: 0.003,
  surface: 1,
});

/** What one round of stage 3 holds fixed: the model's outline vertices and the reverse pairs. */
export interface SilhouetteCorrespondences {
  /** `[n]` outline vertex indices. */
  outline: Int32Array;
  /** `[m,2]` row-major mask outline points, mask pixels. */
  maskPoints: Float64Array;
  /** `[m]` the outline vertex nearest each mask point. */
  maskVertices: Int32Array;
}

/**
 * Stage 3's energy over β^s `[S]`, with skeleton, pose and camera held and the round's outline vertices
 * O and reverse pairs fixed:
 * E = (λ_o/|O|) Σ_{v∈O} κ_v ρ_v((D(π(x_v))/σ)²) + (λ_r/|B|) Σ_{(p,v)∈B} ρ_r(‖π(x_v) − p‖²/σ²) + λ_s‖β^s‖²,
 * D the mask's signed distance (positive outside), σ = σ_m·S_mask, ρ Geman–McClure with the outside
 * scale and κ = 1 where D > 0, the inside scale and κ = insideWeight where D < 0 (so a mask widened by
 * clothing pulls the model out weakly and saturates), IRLS residuals as in stage 1.
 */
export class SilhouetteFitProblem implements LeastSquaresProblem<Float64Array> {
  /** S. */
  readonly parameterCount: number;
  private readonly sigma: number;
  private readonly sx: number;
  private readonly sy: number;

  /**
   * @param surface the posed mesh's linear model in β^s
   * @param camera the fitted camera (photo pixels; the mask maps onto the photo by its size)
   * @param field the mask's signed distance
   * @param correspondences the round's outline vertices and reverse pairs
   */
  constructor(
    readonly surface: PosedSurface,
    readonly camera: FitCamera,
    readonly field: DistanceField,
    readonly correspondences: SilhouetteCorrespondences,
    readonly weights: SilhouetteWeights = DEFAULT_SILHOUETTE_WEIGHTS,
  ) {
    this.parameterCount = surface.componentCount;
    this.sigma = weights.outlineNoise * field.personSize;
    this.sx = field.width / camera.width;
    this.sy = field.height / camera.height;
  }

  /** E and its terms. */
  energy(state: Float64Array): { energy: number; terms: Record<string, number> } {
    const lin = this.evaluate(state, false);
    return { energy: lin.energy, terms: lin.terms };
  }

  /** E, IRLS residuals, Jacobian. */
  linearise(state: Float64Array): Linearisation {
    return this.evaluate(state, true);
  }

  /** β^s + δ. */
  retract(state: Float64Array, delta: Float64Array): Float64Array {
    return state.map((v, i) => v + delta[i]);
  }

  /** `[n,2]` the projections of `vertices` at β^s, mask pixels, and `[n,2,3]` ∂/∂x; null when one is behind the camera. */
  project(
    vertices: Int32Array,
    state: Float64Array,
    withJacobian: boolean,
  ): { uv: Float64Array; duv: Float64Array } | null {
    const x = this.surface.positionsOf(vertices, state);
    if (!this.camera.seesAll(x)) return null;
    const uv = new Float64Array(2 * vertices.length);
    const duv = new Float64Array(withJacobian ? 6 * vertices.length : 0);
    this.camera.project(x, uv, withJacobian ? duv : undefined);
    for (let n = 0; n < vertices.length; n++) {
      uv[2 * n] *= this.sx;
      uv[2 * n + 1] *= this.sy;
      if (!withJacobian) continue;
      for (let c = 0; c < 3; c++) {
        duv[6 * n + c] *= this.sx;
        duv[6 * n + 3 + c] *= this.sy;
      }
    }
    return { uv, duv };
  }

  private evaluate(state: Float64Array, withJacobian: boolean): Linearisation {
    const { outline, maskPoints, maskVertices } = this.correspondences;
    const w = this.weights;
    const S = this.parameterCount;
    const [n, m] = [outline.length, maskVertices.length];
    const rows = n + 2 * m + S;
    const r = new Float64Array(rows);
    const jac = new Float64Array(withJacobian ? rows * S : 0);
    const fwd = this.project(outline, state, withJacobian);
    const rev = this.project(maskVertices, state, withJacobian);
    if (!fwd || !rev) {
      return { energy: Number.POSITIVE_INFINITY, terms: {}, residuals: r, jacobian: jac };
    }
    const size = this.field.personSize;
    const sigma = this.sigma;
    const tauOut2 = (w.outsideScale * size) ** 2 / sigma ** 2;
    const tauIn2 = (w.insideScale * size) ** 2 / sigma ** 2;
    const tauRev2 = (w.reverseScale * size) ** 2 / sigma ** 2;
    const dx = new Float64Array(3 * S);
    const grad = new Float64Array(2);
    const row = new Float64Array(3);
    let outlineEnergy = 0;
    for (let k = 0; k < n; k++) {
      const d = this.field.sample(fwd.uv[2 * k], fwd.uv[2 * k + 1], grad);
      const e = d / sigma;
      const s = e * e;
      const [c, tau2] = d > 0 ? [w.outline / n, tauOut2] : [(w.outline * w.insideWeight) / n, tauIn2];
      outlineEnergy += (c * tau2 * s) / (tau2 + s);
      const root = (Math.sqrt(c) * tau2) / (tau2 + s);
      r[k] = root * e;
      if (!withJacobian) continue;
      const j = fwd.duv.subarray(6 * k, 6 * k + 6);
      for (let b = 0; b < 3; b++) row[b] = (root * (grad[0] * j[b] + grad[1] * j[3 + b])) / sigma;
      this.surface.vertexJacobian(outline[k], dx);
      for (let b = 0; b < 3; b++) {
        if (row[b] === 0) continue;
        for (let i = 0; i < S; i++) jac[k * S + i] += row[b] * dx[b * S + i];
      }
    }
    let reverse = 0;
    for (let k = 0; k < m; k++) {
      const ex = (rev.uv[2 * k] - maskPoints[2 * k]) / sigma;
      const ey = (rev.uv[2 * k + 1] - maskPoints[2 * k + 1]) / sigma;
      const s = ex * ex + ey * ey;
      const c = w.reverse / m;
      reverse += (c * tauRev2 * s) / (tauRev2 + s);
      const root = (Math.sqrt(c) * tauRev2) / (tauRev2 + s);
      r[n + 2 * k] = root * ex;
      r[n + 2 * k + 1] = root * ey;
      if (!withJacobian) continue;
      this.surface.vertexJacobian(maskVertices[k], dx);
      const j = rev.duv.subarray(6 * k, 6 * k + 6);
      for (let axis = 0; axis < 2; axis++) {
        const out = (n + 2 * k + axis) * S;
        for (let b = 0; b < 3; b++) {
          const f = (root * j[3 * axis + b]) / sigma;
          if (f === 0) continue;
          for (let i = 0; i < S; i++) jac[out + i] += f * dx[b * S + i];
        }
      }
    }
    let surface = 0;
    const sw = Math.sqrt(w.surface);
    for (let i = 0; i < S; i++) {
      r[n + 2 * m + i] = sw * state[i];
      surface += r[n + 2 * m + i] ** 2;
      if (withJacobian) jac[(n + 2 * m + i) * S + i] = sw;
    }
    return {
      energy: outlineEnergy + reverse + surface,
      terms: { outline: outlineEnergy, reverse, surface },
      residuals: r,
      jacobian: jac,
    };
  }
}
