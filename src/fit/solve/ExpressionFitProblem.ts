import type { FitCamera } from './FitCamera';
import { gemanMcClure, gemanMcClureFactor } from './gemanMcClure';
import type { KeypointObservations } from './KeypointFitProblem';
import type { LeastSquaresProblem, Linearisation } from './LevenbergMarquardt';

/** The expression fit's weights (docs/fitting.md, "Expressions"). */
export interface ExpressionWeights {
  /** σ_n as a fraction of the face's size in pixels. */
  keypointNoise: number;
  /** Geman–McClure scale, fraction of the face's size. */
  robustScale: number;
  /** Weight of ‖β^f‖². */
  expression: number;
}

/** Default expression weights. */
export const DEFAULT_EXPRESSION_WEIGHTS: Readonly<ExpressionWeights> = Object.freeze({
  keypointNoise: 0.01,
  robustScale: 0.1,
  expression: 3,
});

/** A 2D similarity: x ↦ s·R(φ)·x + t. */
export interface Similarity2 {
  /** Scale. */
  scale: number;
  /** Angle, radians. */
  angle: number;
  /** `[2]` translation, pixels. */
  translation: [number, number];
}

/**
 * The similarity that best maps `p` onto `x` (both `[N,2]`) in weighted least squares (weights `[N]`):
 * centroids, then φ = atan2(Σc P×X, Σc P·X), s = |(Σc P·X, Σc P×X)| / Σc|P|², t = x̄ − sR p̄.
 */
export function alignSimilarity2(p: Float64Array, x: Float64Array, w: Float64Array): Similarity2 {
  let [sw, px, py, xx, xy] = [0, 0, 0, 0, 0];
  for (let n = 0; n < w.length; n++) {
    sw += w[n];
    px += w[n] * p[2 * n];
    py += w[n] * p[2 * n + 1];
    xx += w[n] * x[2 * n];
    xy += w[n] * x[2 * n + 1];
  }
  [px, py, xx, xy] = [px / sw, py / sw, xx / sw, xy / sw];
  let [dot, cross, pp] = [0, 0, 0];
  for (let n = 0; n < w.length; n++) {
    const [a, b] = [p[2 * n] - px, p[2 * n + 1] - py];
    const [c, d] = [x[2 * n] - xx, x[2 * n + 1] - xy];
    dot += w[n] * (a * c + b * d);
    cross += w[n] * (a * d - b * c);
    pp += w[n] * (a * a + b * b);
  }
  const angle = Math.atan2(cross, dot);
  const scale = Math.hypot(dot, cross) / pp;
  const [cs, sn] = [Math.cos(angle), Math.sin(angle)];
  return { scale, angle, translation: [xx - scale * (cs * px - sn * py), xy - scale * (sn * px + cs * py)] };
}

/**
 * The expressions the paper's way (§3.4): the face keypoints q = q₀ + Aβ^f (`FaceExpressionModel`)
 * projected, aligned to the detections by their optimal 2D similarity (rotation, translation and
 * scale, so that stage 1's head pose and distance errors do not become expression; optimal for the
 * robust term itself, see `align`), then
 * E = Σ_n c_n ρ(‖e_n‖²) + λ_f‖β^f‖², e_n = (sR π(q_n) + t − x_n)/(σ_n S_f), Geman–McClure IRLS as
 * in stage 1. The alignment is solved at every evaluation and held in the Jacobian (at the optimum
 * its own derivative does not change the gradient). β^f is kept in [0, 1] by clamping each step.
 */
export class ExpressionFitProblem implements LeastSquaresProblem<Float64Array> {
  /** E. */
  readonly parameterCount: number;
  private readonly n: number;

  /**
   * @param q0 `[N,3]` face keypoints at β^f = 0, metres
   * @param a `[N·3, E]` row-major ∂q/∂β^f
   */
  constructor(
    readonly q0: Float64Array,
    readonly a: Float64Array,
    readonly camera: FitCamera,
    readonly observations: KeypointObservations,
    readonly weights: ExpressionWeights = DEFAULT_EXPRESSION_WEIGHTS,
  ) {
    this.n = q0.length / 3;
    this.parameterCount = a.length / q0.length;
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

  /** β^f + δ, clamped to [0, 1]. */
  retract(state: Float64Array, delta: Float64Array): Float64Array {
    return state.map((v, i) => Math.min(1, Math.max(0, v + delta[i])));
  }

  /** `[N,2]` the projected face keypoints after their alignment, pixels. */
  aligned(state: Float64Array): Float64Array {
    const { uv } = this.project(state, false);
    return this.apply(this.align(uv), uv);
  }

  /**
   * The similarity minimising E_kps2d itself: weighted Procrustes reweighted by c_n ρ'(s_n) (IRLS, 10
   * rounds), so that at the optimum the alignment's own derivative drops out of ∇E (envelope theorem).
   */
  private align(uv: Float64Array): Similarity2 {
    const o = this.observations;
    const unit = this.weights.keypointNoise * o.scale;
    const tau2 = (this.weights.robustScale / this.weights.keypointNoise) ** 2;
    let sim = alignSimilarity2(uv, o.points, o.weights);
    const w = new Float64Array(this.n);
    for (let round = 0; round < 10; round++) {
      const p = this.apply(sim, uv);
      for (let k = 0; k < this.n; k++) {
        const s = ((p[2 * k] - o.points[2 * k]) ** 2 + (p[2 * k + 1] - o.points[2 * k + 1]) ** 2) / (unit * unit);
        w[k] = (o.weights[k] * tau2 * tau2) / (tau2 + s) ** 2;
      }
      sim = alignSimilarity2(uv, o.points, w);
    }
    return sim;
  }

  private project(state: Float64Array, withJacobian: boolean): { uv: Float64Array; duv: Float64Array } {
    const E = this.parameterCount;
    const q = this.q0.slice();
    for (let r = 0; r < q.length; r++) for (let i = 0; i < E; i++) q[r] += this.a[r * E + i] * state[i];
    const uv = new Float64Array(2 * this.n);
    const duv = new Float64Array(withJacobian ? 6 * this.n : 0);
    this.camera.project(q, uv, withJacobian ? duv : undefined);
    return { uv, duv };
  }

  private apply(sim: Similarity2, uv: Float64Array): Float64Array {
    const [cs, sn] = [sim.scale * Math.cos(sim.angle), sim.scale * Math.sin(sim.angle)];
    const out = new Float64Array(uv.length);
    for (let n = 0; n < this.n; n++) {
      out[2 * n] = cs * uv[2 * n] - sn * uv[2 * n + 1] + sim.translation[0];
      out[2 * n + 1] = sn * uv[2 * n] + cs * uv[2 * n + 1] + sim.translation[1];
    }
    return out;
  }

  private evaluate(state: Float64Array, withJacobian: boolean): Linearisation {
    const { n: N, parameterCount: E, weights: w, observations: o } = this;
    const { uv, duv } = this.project(state, withJacobian);
    const sim = this.align(uv);
    const p = this.apply(sim, uv);
    const [cs, sn] = [sim.scale * Math.cos(sim.angle), sim.scale * Math.sin(sim.angle)];
    const M = 2 * N + E;
    const r = new Float64Array(M);
    const jac = new Float64Array(withJacobian ? M * E : 0);
    const unit = w.keypointNoise * o.scale;
    const tau2 = (w.robustScale / w.keypointNoise) ** 2;
    let kps2d = 0;
    for (let k = 0; k < N; k++) {
      const c = o.weights[k];
      if (c === 0) continue;
      const ex = (p[2 * k] - o.points[2 * k]) / unit;
      const ey = (p[2 * k + 1] - o.points[2 * k + 1]) / unit;
      const s = ex * ex + ey * ey;
      kps2d += gemanMcClure(s, c, tau2);
      const root = gemanMcClureFactor(s, c, tau2);
      r[2 * k] = root * ex;
      r[2 * k + 1] = root * ey;
      if (!withJacobian) continue;
      // ∂p/∂q = sR · ∂π/∂q, then · A.
      const d = duv.subarray(6 * k, 6 * k + 6);
      const rows = [
        [cs * d[0] - sn * d[3], cs * d[1] - sn * d[4], cs * d[2] - sn * d[5]],
        [sn * d[0] + cs * d[3], sn * d[1] + cs * d[4], sn * d[2] + cs * d[5]],
      ];
      for (let axis = 0; axis < 2; axis++) {
        for (let b = 0; b < 3; b++) {
          const f = (root * rows[axis][b]) / unit;
          if (f === 0) continue;
          for (let i = 0; i < E; i++) jac[(2 * k + axis) * E + i] += f * this.a[(3 * k + b) * E + i];
        }
      }
    }
    let expression = 0;
    const sw = Math.sqrt(w.expression);
    for (let i = 0; i < E; i++) {
      r[2 * N + i] = sw * state[i];
      expression += r[2 * N + i] ** 2;
      if (withJacobian) jac[(2 * N + i) * E + i] = sw;
    }
    return { energy: kps2d + expression, terms: { kps2d, expression }, residuals: r, jacobian: jac };
  }
}
