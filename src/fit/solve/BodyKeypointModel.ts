import { CpuEvaluator } from '../../kinematics/CpuEvaluator';
import type { KeypointEvaluator } from '../../kinematics/KeypointEvaluator';
import type { Kinematics } from '../../kinematics/Kinematics';
import type { AtlasModel } from '../../model/AtlasModel';
import { toModelSource } from '../../model/toModelSource';
import { FaceExpressionModel } from './FaceExpressionModel';
import { HandPoseSpace, type HandSide } from './HandPoseSpace';
import { PoseDecoder } from './PoseDecoder';
import { matrixToEuler } from './rotation';

/**
 * The fitted body's state: root orientation, root translation τ, skeleton coefficients β^k and the
 * pose prior's latent z; the surface stays at its mean and the joints the decoder does not pose
 * (jaw, eyes, fingers) at zero.
 */
export interface BodyState {
  /** `[3,3]` row-major root rotation R(θ_root) (a matrix: updated by left-multiplied rotation vectors). */
  rootRotation: Float64Array;
  /** `[3]` root translation τ, metres. */
  translation: Float64Array;
  /** `[K]` β^k, in standard deviations. */
  skeleton: Float64Array;
  /** `[L]` latent z of the pose prior. */
  latent: Float64Array;
}

/** Offsets of each block in the solver's parameter vector `[δω (3), δτ (3), δβ^k (K), δz (L)]`. */
export interface ParameterLayout {
  /** Root rotation vector (world axes), radians. */
  rotation: number;
  /** Root translation, metres. */
  translation: number;
  /** Skeleton coefficients. */
  skeleton: number;
  /** Latent. */
  latent: number;
  /** Total P' = 6 + K + L. */
  count: number;
}

/**
 * The model's body keypoints as a function of a {@link BodyState}, with their Jacobian in the solver's
 * parameters: the crate's analytic keypoint Jacobian (docs/kinematics.md) chained with the decoder's
 * ∂θ/∂z, and ∂q/∂ω = −[q − p_root]× for the root (a world-frame rotation about the root joint, so the
 * global orientation has no gimbal lock). Joint limits apply as in the customizer (clamped angles
 * have zero columns). Vertex keypoints follow the pose correctives: {@link BodyKeypointModel.evaluate}
 * re-evaluates X̃ when asked (the Jacobian holds X̃ fixed, as the crate's does).
 */
export class BodyKeypointModel {
  /** The pose prior's decoder. */
  readonly decoder: PoseDecoder;
  /** Evaluator of the whole body at the base level (rig with the model's limits). */
  readonly evaluator: CpuEvaluator;
  /** The body keypoint set (33, BlazePose order). */
  readonly keypoints: KeypointEvaluator;
  /** The solver's parameter layout. */
  readonly layout: ParameterLayout;
  /** Keypoint count N. */
  readonly count: number;
  /** The hands' keypoint sets (21 each) and pose space, where the model has them (stage 2). */
  readonly hands: { space: HandPoseSpace; keypoints: Record<HandSide, KeypointEvaluator> } | null;
  /** The face keypoints' linear model in the expressions, where the model has both (stage 2). */
  readonly face: FaceExpressionModel | null;
  private readonly angles: Float64Array;
  private readonly dThetaDz: Float64Array;

  /** Use {@link BodyKeypointModel.create} (or a subclass's factory). */
  protected constructor(
    decoder: PoseDecoder,
    evaluator: CpuEvaluator,
    keypoints: KeypointEvaluator,
    hands: BodyKeypointModel['hands'],
    face: FaceExpressionModel | null,
  ) {
    this.hands = hands;
    this.face = face;
    this.decoder = decoder;
    this.evaluator = evaluator;
    this.keypoints = keypoints;
    this.count = keypoints.count;
    const K = evaluator.rig.componentCount;
    const L = decoder.latentSize;
    this.layout = { rotation: 0, translation: 3, skeleton: 6, latent: 6 + K, count: 6 + K + L };
    this.angles = new Float64Array(3 * decoder.joints.length);
    this.dThetaDz = new Float64Array(3 * decoder.joints.length * L);
  }

  /**
   * Builds the evaluator, the `body` keypoint set and the decoder of `model` (loaded with its graphs).
   * @throws Error when the model has no pose prior, no body keypoints, or its decoder graph is missing
   */
  static create(kinematics: Kinematics, model: AtlasModel): BodyKeypointModel {
    const prior = model.meta.learned.posePrior;
    if (!prior) throw new Error('BodyKeypointModel: the model has no pose prior (learned.posePrior)');
    const decoder = PoseDecoder.fromOnnx(model.file(prior.decoder), prior);
    const evaluator = CpuEvaluator.create(kinematics, toModelSource(model), 'base');
    const keypoints = kinematics.createKeypoints(evaluator.rig, model.keypointSet('body'), evaluator.top);
    const sets = model.meta.keypoints;
    const hands =
      model.meta.learned.handPoseSpace && sets.leftHand && sets.rightHand
        ? {
            space: HandPoseSpace.fromModel(model),
            keypoints: {
              left: kinematics.createKeypoints(evaluator.rig, model.keypointSet('leftHand'), evaluator.top),
              right: kinematics.createKeypoints(evaluator.rig, model.keypointSet('rightHand'), evaluator.top),
            },
          }
        : null;
    const face =
      sets.face && model.meta.expressions.length > 0 ? FaceExpressionModel.create(kinematics, model, evaluator) : null;
    return new BodyKeypointModel(decoder, evaluator, keypoints, hands, face);
  }

  /** A state at the template: identity rotation, zero translation, β^k = 0, z = 0. */
  createState(): BodyState {
    return {
      rootRotation: Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1),
      translation: new Float64Array(3),
      skeleton: new Float64Array(this.evaluator.rig.componentCount),
      latent: new Float64Array(this.decoder.latentSize),
    };
  }

  /**
   * The body's shape at `state` in the model's own coefficients: `skeleton` `[K]` β^k and `surface`
   * `[S]` β^s, or null where the state leaves the surface at its mean (this model: `state.skeleton`
   * is β^k; a vertex-centric variant maps its shape coefficients onto both).
   */
  shapeOf(state: BodyState): { skeleton: Float64Array; surface: Float64Array | null } {
    return { skeleton: state.skeleton, surface: null };
  }

  /**
   * `[J,3]` the rig's Euler angles of `state` (root from its matrix, decoded joints, zeros elsewhere),
   * plus `offsets` `[J,3]` when given (later stages' hand and wrist angles).
   */
  rotationsOf(state: BodyState, offsets: Float64Array | null = null, latentJacobian = false): Float64Array {
    const J = this.evaluator.rig.jointCount;
    const out = new Float64Array(3 * J);
    out.set(matrixToEuler(state.rootRotation), 0);
    this.decoder.decode(state.latent, this.angles, latentJacobian ? this.dThetaDz : undefined);
    this.decoder.joints.forEach((j, b) => {
      out.set(this.angles.subarray(3 * b, 3 * b + 3), 3 * j);
    });
    if (offsets) for (let i = 0; i < out.length; i++) out[i] += offsets[i];
    return out;
  }

  /**
   * Writes `state` (and angle `offsets` `[J,3]`, added) into the rig and updates it; with `rest` the
   * whole base mesh too (X̃ with the pose correctives, for vertex keypoints).
   * @throws KinematicsError on non-finite parameters
   */
  poseRig(
    state: BodyState,
    offsets: Float64Array | null = null,
    options: { rest?: boolean; latentJacobian?: boolean } = {},
  ): void {
    const rig = this.evaluator.rig;
    rig.rotations.set(this.rotationsOf(state, offsets, options.latentJacobian));
    rig.translation.set(state.translation);
    rig.skeletonCoefficients.set(this.shapeOf(state).skeleton);
    rig.attributeOffsets.fill(0);
    if (options.rest) this.evaluator.evaluate();
    else rig.update();
  }

  /**
   * Evaluates the keypoints at `state`.
   * @param positions out `[N,3]` world = camera-frame positions, metres
   * @param jacobian out (optional) `[N·3, P']` row-major ∂q/∂(δω, δτ, δβ^k, δz)
   * @param options `rest: true` re-evaluates X̃ (pose correctives) for the vertex keypoints first;
   *   `latent: false` leaves the z columns zero (cheaper, for fits that hold the pose); `offsets`
   *   `[J,3]` angles added to the state's (hands)
   * @throws KinematicsError on non-finite parameters
   */
  evaluate(
    state: BodyState,
    positions: Float64Array,
    jacobian?: Float64Array,
    options: { rest?: boolean; latent?: boolean; offsets?: Float64Array } = {},
  ): void {
    const rig = this.evaluator.rig;
    const J = rig.jointCount;
    const K = rig.componentCount;
    const L = this.decoder.latentSize;
    const withLatent = jacobian !== undefined && options.latent !== false;
    this.poseRig(state, options.offsets ?? null, { rest: options.rest, latentJacobian: withLatent });
    if (options.rest) this.keypoints.setRestVertices(rig, this.evaluator.top);
    this.keypoints.evaluate(rig, jacobian !== undefined);
    const q = this.keypoints.positions;
    positions.set(q);
    if (!jacobian) return;
    const crate = this.keypoints.jacobian;
    const P = this.keypoints.parameterCount;
    const Pf = this.layout.count;
    const root = rig.jointPositions;
    const dz = this.dThetaDz;
    jacobian.fill(0);
    for (let n = 0; n < this.count; n++) {
      const rel = [q[3 * n] - root[0], q[3 * n + 1] - root[1], q[3 * n + 2] - root[2]];
      for (let c = 0; c < 3; c++) {
        const row = (3 * n + c) * P;
        const out = (3 * n + c) * Pf;
        // ∂q/∂ω_k = e_k × (q − p_root): row c of −[rel]×.
        const skew = [
          [0, rel[2], -rel[1]],
          [-rel[2], 0, rel[0]],
          [rel[1], -rel[0], 0],
        ][c];
        for (let k = 0; k < 3; k++) jacobian[out + k] = skew[k];
        for (let k = 0; k < 3; k++) jacobian[out + 3 + k] = crate[row + 3 * J + k];
        for (let k = 0; k < K; k++) jacobian[out + 6 + k] = crate[row + 3 * J + 3 + k];
        const lat = out + 6 + K;
        if (!withLatent) continue;
        this.decoder.joints.forEach((j, b) => {
          for (let a = 0; a < 3; a++) {
            const col = crate[row + 3 * j + a];
            if (col === 0) continue;
            const dRow = (3 * b + a) * L;
            for (let k = 0; k < L; k++) jacobian[lat + k] += col * dz[dRow + k];
          }
        });
      }
    }
  }

  /** Frees the wasm rig, meshes and keypoint set. */
  dispose(): void {
    this.face?.dispose();
    this.hands?.keypoints.left.dispose();
    this.hands?.keypoints.right.dispose();
    this.keypoints.dispose();
    this.evaluator.dispose();
  }
}
