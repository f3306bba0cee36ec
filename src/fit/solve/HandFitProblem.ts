import type { KeypointEvaluator } from '../../kinematics/KeypointEvaluator';
import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import type { FitCamera } from './FitCamera';
import { gemanMcClure, gemanMcClureFactor } from './gemanMcClure';
import type { HandPoseSpace, HandSide } from './HandPoseSpace';
import type { KeypointObservations } from './KeypointFitProblem';
import type { LeastSquaresProblem, Linearisation } from './LevenbergMarquardt';

/** One hand's fitted state: the wrist's angle offsets and the hand space's coefficients. */
export interface HandState {
  /** `[3]` XYZ Euler offsets added to the wrist's stage-1 angles, radians. */
  wrist: Float64Array;
  /** `[K]` hand pose coefficients c (in standard deviations). */
  coefficients: Float64Array;
}

/** Stage 2 hand weights (docs/fitting.md, "Hands"). */
export interface HandWeights {
  /** σ_n as a fraction of the hand's size in pixels. */
  keypointNoise: number;
  /** Geman–McClure scale, fraction of the hand's size. */
  robustScale: number;
  /** σ of the wrist offsets' prior, radians. */
  wristSigma: number;
  /** Weight of ‖c‖². */
  coefficients: number;
}

/** Default hand weights. */
export const DEFAULT_HAND_WEIGHTS: Readonly<HandWeights> = Object.freeze({
  keypointNoise: 0.02,
  robustScale: 0.3,
  wristSigma: 0.5,
  coefficients: 1,
});

/** Wrist joints by side (the hand keypoint sets' first keypoint). */
export const WRIST = Object.freeze({ left: 19, right: 45 });

/**
 * Stage 2 for one hand, the body held at its stage-1 state: the hand's 21 keypoints against its
 * detections, E = Σ c_n ρ(‖e_n‖²) + λ_c‖c‖² + ‖Δθ_wrist‖²/σ_w², e_n = (π(q_n) − x_n)/(σ_n S_h), the same
 * Geman–McClure IRLS as stage 1. Parameters δ = [Δθ_wrist (3), δc (K)]; the keypoints' Jacobian is
 * the crate's (wrist and finger angle columns) chained with the hand space's ∂θ/∂c.
 */
export class HandFitProblem implements LeastSquaresProblem<HandState> {
  /** 3 + K. */
  readonly parameterCount: number;
  private readonly n: number;
  private readonly angles: Float64Array;
  private readonly dAngles: Float64Array;

  /**
   * @param offsets `[J,3]` angle offsets of everything else (the other hand), added to the body's
   */
  constructor(
    readonly model: BodyKeypointModel,
    readonly keypoints: KeypointEvaluator,
    readonly space: HandPoseSpace,
    readonly side: HandSide,
    readonly body: BodyState,
    readonly offsets: Float64Array,
    readonly camera: FitCamera,
    readonly observations: KeypointObservations,
    readonly weights: HandWeights = DEFAULT_HAND_WEIGHTS,
  ) {
    this.n = keypoints.count;
    this.parameterCount = 3 + space.componentCount;
    this.angles = new Float64Array(3 * space.joints(side).length);
    this.dAngles = new Float64Array(this.angles.length * space.componentCount);
  }

  /** `[J,3]` the offsets with this hand's state: its joints' angles and the wrist's offset. */
  offsetsOf(state: HandState, withJacobian = false): Float64Array {
    const out = this.offsets.slice();
    this.space.anglesOf(state.coefficients, this.side, this.angles, withJacobian ? this.dAngles : undefined);
    this.space.joints(this.side).forEach((j, i) => {
      for (let a = 0; a < 3; a++) out[3 * j + a] = this.angles[3 * i + a];
    });
    const w = WRIST[this.side];
    for (let a = 0; a < 3; a++) out[3 * w + a] += state.wrist[a];
    return out;
  }

  /** E and its terms. */
  energy(state: HandState): { energy: number; terms: Record<string, number> } {
    const lin = this.evaluate(state, false);
    return { energy: lin.energy, terms: lin.terms };
  }

  /** E, IRLS residuals, Jacobian. */
  linearise(state: HandState): Linearisation {
    return this.evaluate(state, true);
  }

  /** Adds δ. */
  retract(state: HandState, delta: Float64Array): HandState {
    return {
      wrist: state.wrist.map((v, i) => v + delta[i]),
      coefficients: state.coefficients.map((v, k) => v + delta[3 + k]),
    };
  }

  /** The hand's keypoints `[21,2]` in pixels at `state`. */
  project(state: HandState): Float64Array {
    this.model.poseRig(this.body, this.offsetsOf(state));
    this.keypoints.evaluate(this.model.evaluator.rig, false);
    const uv = new Float64Array(2 * this.n);
    this.camera.project(this.keypoints.positions, uv);
    return uv;
  }

  private evaluate(state: HandState, withJacobian: boolean): Linearisation {
    const { n: N, parameterCount: P, weights: w, observations: o } = this;
    const rig = this.model.evaluator.rig;
    this.model.poseRig(this.body, this.offsetsOf(state, withJacobian));
    this.keypoints.evaluate(rig, withJacobian);
    const q = this.keypoints.positions;
    const K = this.space.componentCount;
    const M = 2 * N + 3 + K;
    // A trial step that puts a keypoint behind the camera is rejected (infinite energy), not an error.
    if (!withJacobian && !this.camera.seesAll(q)) {
      return {
        energy: Number.POSITIVE_INFINITY,
        terms: {},
        residuals: new Float64Array(M),
        jacobian: new Float64Array(0),
      };
    }
    const uv = new Float64Array(2 * N);
    const duv = new Float64Array(6 * N);
    this.camera.project(q, uv, withJacobian ? duv : undefined);
    const r = new Float64Array(M);
    const jac = new Float64Array(withJacobian ? M * P : 0);
    // ∂q/∂δ `[N·3, P]` from the crate's columns: wrist angles directly, c through ∂θ/∂c.
    const dq = new Float64Array(withJacobian ? 3 * N * P : 0);
    if (withJacobian) {
      const crate = this.keypoints.jacobian;
      const Pc = this.keypoints.parameterCount;
      const wj = WRIST[this.side];
      const joints = this.space.joints(this.side);
      for (let row = 0; row < 3 * N; row++) {
        for (let a = 0; a < 3; a++) dq[row * P + a] = crate[row * Pc + 3 * wj + a];
        joints.forEach((j, i) => {
          for (let a = 0; a < 3; a++) {
            const col = crate[row * Pc + 3 * j + a];
            if (col === 0) continue;
            for (let k = 0; k < K; k++) dq[row * P + 3 + k] += col * this.dAngles[(3 * i + a) * K + k];
          }
        });
      }
    }
    const unit = w.keypointNoise * o.scale;
    const tau2 = (w.robustScale / w.keypointNoise) ** 2;
    let kps2d = 0;
    for (let k = 0; k < N; k++) {
      const c = o.weights[k];
      if (c === 0) continue;
      const ex = (uv[2 * k] - o.points[2 * k]) / unit;
      const ey = (uv[2 * k + 1] - o.points[2 * k + 1]) / unit;
      const s = ex * ex + ey * ey;
      kps2d += gemanMcClure(s, c, tau2);
      const root = gemanMcClureFactor(s, c, tau2);
      r[2 * k] = root * ex;
      r[2 * k + 1] = root * ey;
      if (!withJacobian) continue;
      for (let a = 0; a < 2; a++) {
        for (let b = 0; b < 3; b++) {
          const f = (root * duv[6 * k + 3 * a + b]) / unit;
          if (f === 0) continue;
          for (let p = 0; p < P; p++) jac[(2 * k + a) * P + p] += f * dq[(3 * k + b) * P + p];
        }
      }
    }
    let wrist = 0;
    for (let a = 0; a < 3; a++) {
      r[2 * N + a] = state.wrist[a] / w.wristSigma;
      wrist += r[2 * N + a] ** 2;
      if (withJacobian) jac[(2 * N + a) * P + a] = 1 / w.wristSigma;
    }
    let coefficients = 0;
    const sw = Math.sqrt(w.coefficients);
    for (let k = 0; k < K; k++) {
      r[2 * N + 3 + k] = sw * state.coefficients[k];
      coefficients += r[2 * N + 3 + k] ** 2;
      if (withJacobian) jac[(2 * N + 3 + k) * P + 3 + k] = sw;
    }
    const terms = { kps2d, wrist, coefficients };
    return { energy: kps2d + wrist + coefficients, terms, residuals: r, jacobian: jac };
  }
}
