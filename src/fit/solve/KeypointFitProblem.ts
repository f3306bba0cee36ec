import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import type { FitCamera } from './FitCamera';
import { gemanMcClure, gemanMcClureFactor } from './gemanMcClure';
import type { LeastSquaresProblem, Linearisation } from './LevenbergMarquardt';
import { multiply3, rotationVectorToMatrix } from './rotation';

/** The detections stage 1 fits, after weighting (see `fitBody`). */
export interface KeypointObservations {
  /** `[N,2]` row-major keypoints, pixels. */
  points: Float64Array;
  /** `[N]` weight c_n ≥ 0 of each keypoint (from its visibility; 0 leaves it to the prior). */
  weights: Float64Array;
  /** `[N]` relative depths (MediaPipe's z: any scale and offset), or null. */
  depth: Float64Array | null;
  /** The person's size S in pixels (largest side of the weighted keypoints' box): 2D errors are in S. */
  scale: number;
}

/** The energy's weights (docs/fitting.md, "Energies"). */
export interface Stage1Weights {
  /** σ_n, the detections' noise as a fraction of S: E_kps2d counts errors in σ_n·S. */
  keypointNoise: number;
  /** Geman–McClure scale as a fraction of S: errors beyond it count less and less. */
  robustScale: number;
  /** σ_d, metres: the depth residual's noise after its scale and offset are fitted. */
  depthNoise: number;
  /** Weight of ‖z‖² (1: the VAE's standard normal prior). */
  latent: number;
  /** Weight of ‖β^k‖² (1: β^k in standard deviations). */
  skeleton: number;
  /**
   * `[N]` optional: each keypoint's noise as a multiple of σ_n (its own detection error relative to
   * the others'; the Geman–McClure scale stays `robustScale`·S for every keypoint). Absent: all 1.
   */
  keypointNoiseScale?: readonly number[];
}

/** Default weights, chosen on the synthetic set (docs/fitting.md). */
export const DEFAULT_STAGE1_WEIGHTS: Readonly<Stage1Weights> = Object.freeze({
  keypointNoise: 0.005,
  robustScale: 0.1,
  depthNoise: 0.1,
  latent: 1,
  skeleton: 1,
});

/**
 * Stage 1's energy over {@link BodyState} as a least-squares problem:
 * E = Σ_n c_n ρ(‖e_n‖²) + Σ_n c_n (P Z)_n² / σ_d² + λ_z‖z‖² + λ_β‖β^k‖² with
 * e_n = (π(q_n) − x_n) / (σ_n S), ρ(s) = τ² s / (τ² + s) (Geman–McClure, τ = robustScale / σ_n), Z the
 * keypoints' camera depths and P = I − A(AᵀCA)⁻¹AᵀC the projection that removes the best scale and
 * offset of the detected depths A = [d, 1] (so the residual is linear in Z). The robust term is
 * reweighted (IRLS): r̃_n = √(c_n ρ'(s_n)) e_n, whose J̃ᵀr̃ is the exact half gradient.
 */
export class KeypointFitProblem implements LeastSquaresProblem<BodyState> {
  /** Parameter count (the model's layout). */
  readonly parameterCount: number;
  private readonly n: number;
  private readonly q: Float64Array;
  private readonly dq: Float64Array;
  private readonly uv: Float64Array;
  private readonly duv: Float64Array;
  private readonly depthProjector: Float64Array | null;

  /**
   * @param model the body model
   * @param camera the camera
   * @param observations the detections (N = the model's keypoint count)
   * @param weights the energy's weights
   * @param options `correctives`: re-evaluate the vertex keypoints' X̃ at every evaluation (default
   *   true); `latent: false`: no z columns (a fit that holds the pose)
   */
  constructor(
    readonly model: BodyKeypointModel,
    readonly camera: FitCamera,
    readonly observations: KeypointObservations,
    readonly weights: Stage1Weights = DEFAULT_STAGE1_WEIGHTS,
    readonly options: { correctives?: boolean; latent?: boolean } = {},
  ) {
    this.n = model.count;
    this.parameterCount = model.layout.count;
    this.q = new Float64Array(3 * this.n);
    this.dq = new Float64Array(3 * this.n * this.parameterCount);
    this.uv = new Float64Array(2 * this.n);
    this.duv = new Float64Array(6 * this.n);
    this.depthProjector = observations.depth ? KeypointFitProblem.depthProjector(observations) : null;
  }

  /**
   * `[N,N]` row-major P = I − A(AᵀCA)⁻¹AᵀC, A = [d, 1], C = diag(c) over keypoints with a weight (rows
   * and columns of the others zero); A = [1] alone when the depths are all equal.
   */
  static depthProjector(o: KeypointObservations): Float64Array {
    const N = o.weights.length;
    const d = o.depth as Float64Array;
    const c = o.weights;
    let [s0, s1, s2] = [0, 0, 0];
    for (let i = 0; i < N; i++) {
      s0 += c[i];
      s1 += c[i] * d[i];
      s2 += c[i] * d[i] * d[i];
    }
    const det = s0 * s2 - s1 * s1;
    const p = new Float64Array(N * N);
    const flat = !(det > 1e-12 * Math.max(s0 * s2, 1e-300));
    for (let i = 0; i < N; i++) {
      if (c[i] === 0) continue;
      for (let j = 0; j < N; j++) {
        if (c[j] === 0) continue;
        // H_ij = a_iᵀ (AᵀCA)⁻¹ a_j c_j with a = (d, 1).
        const h = flat ? c[j] / s0 : ((d[i] * (s0 * d[j] - s1) + (s2 - s1 * d[j])) / det) * c[j];
        p[i * N + j] = (i === j ? 1 : 0) - h;
      }
    }
    return p;
  }

  /** Residual count m. */
  get residualCount(): number {
    return (
      2 * this.n +
      (this.depthProjector ? this.n : 0) +
      this.model.decoder.latentSize +
      this.model.evaluator.rig.componentCount
    );
  }

  /** E and its terms at `state`. */
  energy(state: BodyState): { energy: number; terms: Record<string, number> } {
    const lin = this.evaluate(state, false);
    return { energy: lin.energy, terms: lin.terms };
  }

  /** E, IRLS residuals and their Jacobian at `state`. */
  linearise(state: BodyState): Linearisation {
    return this.evaluate(state, true);
  }

  /** `state` moved by δ: R ← exp([δω]×)·R, the rest added. */
  retract(state: BodyState, delta: Float64Array): BodyState {
    const { rotation: r, translation: t, skeleton: s, latent: l } = this.model.layout;
    return {
      rootRotation: multiply3(rotationVectorToMatrix(delta.subarray(r, r + 3)), state.rootRotation),
      translation: state.translation.map((v, i) => v + delta[t + i]),
      skeleton: state.skeleton.map((v, i) => v + delta[s + i]),
      latent: state.latent.map((v, i) => v + delta[l + i]),
    };
  }

  /** The model's keypoints `[N,2]` in pixels at `state`. */
  project(state: BodyState): Float64Array {
    this.model.evaluate(state, this.q, undefined, { rest: this.options.correctives ?? true });
    const uv = new Float64Array(2 * this.n);
    this.camera.project(this.q, uv);
    return uv;
  }

  private evaluate(state: BodyState, withJacobian: boolean): Linearisation {
    const { n: N, parameterCount: P, weights: w, observations: o } = this;
    this.model.evaluate(state, this.q, withJacobian ? this.dq : undefined, {
      rest: this.options.correctives ?? true,
      latent: this.options.latent,
    });
    const M = this.residualCount;
    // A trial step that puts a keypoint behind the camera is rejected (infinite energy), not an error.
    if (!withJacobian && !this.camera.seesAll(this.q)) {
      return {
        energy: Number.POSITIVE_INFINITY,
        terms: {},
        residuals: new Float64Array(M),
        jacobian: new Float64Array(0),
      };
    }
    this.camera.project(this.q, this.uv, withJacobian ? this.duv : undefined);
    const r = new Float64Array(M);
    const jac = withJacobian ? new Float64Array(M * P) : new Float64Array(0);
    const perPoint = w.keypointNoiseScale;
    if (perPoint && perPoint.length !== N) {
      throw new Error(`KeypointFitProblem: keypointNoiseScale has ${perPoint.length} values, expected ${N}`);
    }
    let kps2d = 0;
    for (let k = 0; k < N; k++) {
      const c = o.weights[k];
      if (c === 0) continue;
      const noise = w.keypointNoise * (perPoint ? perPoint[k] : 1);
      const unit = noise * o.scale;
      const tau2 = (w.robustScale / noise) ** 2;
      const ex = (this.uv[2 * k] - o.points[2 * k]) / unit;
      const ey = (this.uv[2 * k + 1] - o.points[2 * k + 1]) / unit;
      const s = ex * ex + ey * ey;
      kps2d += gemanMcClure(s, c, tau2);
      const root = gemanMcClureFactor(s, c, tau2);
      r[2 * k] = root * ex;
      r[2 * k + 1] = root * ey;
      if (!withJacobian) continue;
      for (let a = 0; a < 2; a++) {
        const out = (2 * k + a) * P;
        for (let b = 0; b < 3; b++) {
          const f = (root * this.duv[6 * k + 3 * a + b]) / unit;
          if (f === 0) continue;
          const src = (3 * k + b) * P;
          for (let p = 0; p < P; p++) jac[out + p] += f * this.dq[src + p];
        }
      }
    }
    let row = 2 * N;
    let depth = 0;
    const proj = this.depthProjector;
    if (proj) {
      for (let i = 0; i < N; i++) {
        const c = o.weights[i];
        if (c === 0) continue;
        const f = Math.sqrt(c) / w.depthNoise;
        let ri = 0;
        for (let j = 0; j < N; j++) {
          const pij = proj[i * N + j];
          if (pij === 0) continue;
          // Camera depth d = −z: ∂d/∂x = −∂z/∂x.
          ri -= pij * this.q[3 * j + 2];
          if (!withJacobian) continue;
          const src = (3 * j + 2) * P;
          const out = (row + i) * P;
          for (let p = 0; p < P; p++) jac[out + p] -= f * pij * this.dq[src + p];
        }
        r[row + i] = f * ri;
        depth += r[row + i] ** 2;
      }
      row += N;
    }
    const prior = (values: Float64Array, weight: number, offset: number): number => {
      const sw = Math.sqrt(weight);
      let e = 0;
      for (let i = 0; i < values.length; i++) {
        r[row + i] = sw * values[i];
        e += r[row + i] ** 2;
        if (withJacobian) jac[(row + i) * P + offset + i] = sw;
      }
      row += values.length;
      return e;
    };
    const latent = prior(state.latent, w.latent, this.model.layout.latent);
    const skeleton = prior(state.skeleton, w.skeleton, this.model.layout.skeleton);
    const terms = { kps2d, depth, latent, skeleton };
    return { energy: kps2d + depth + latent + skeleton, terms, residuals: r, jacobian: jac };
  }
}
