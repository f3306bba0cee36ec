import type { AtlasModel } from '../../model/AtlasModel';
import { sixDToEuler } from './sixD';

/** Which hand. */
export type HandSide = 'left' | 'right';

/**
 * The model's hand pose PCA (`learned.handPoseSpace`, docs/model-format.md "Hand pose space"): the
 * left hand's 19 joints' 6D features f = mean + Σ_k c_k std_k components_k with c ~ N(0, 1), then
 * Gram-Schmidt to XYZ Euler angles; the right hand takes the mirrored angles (θx, −θy, −θz) of each
 * twin. Angles and their exact Jacobian ∂θ/∂c.
 */
export class HandPoseSpace {
  /** Component count K. */
  readonly componentCount: number;
  /** `[n]` the left hand's joints, in feature order. */
  readonly leftJoints: readonly number[];
  /** `[n]` their right twins. */
  readonly rightJoints: readonly number[];
  private readonly mean: Float32Array;
  private readonly scaled: Float64Array;

  /**
   * @param mean `[6n]` mean features
   * @param components `[K,6n]` row-major
   * @param std `[K]` standard deviation along each
   */
  constructor(
    mean: Float32Array,
    components: Float32Array,
    std: Float32Array,
    leftJoints: number[],
    rightJoints: number[],
  ) {
    const K = std.length;
    const F = mean.length;
    if (F !== 6 * leftJoints.length || components.length !== K * F || rightJoints.length !== leftJoints.length) {
      throw new Error(
        `HandPoseSpace: sizes disagree (${F} features, ${components.length / F} components, ${leftJoints.length} joints)`,
      );
    }
    this.componentCount = K;
    this.leftJoints = leftJoints;
    this.rightJoints = rightJoints;
    this.mean = mean;
    // Tangents ∂f/∂c `[F,K]`: std_k · components[k, i].
    this.scaled = new Float64Array(F * K);
    for (let k = 0; k < K; k++) for (let i = 0; i < F; i++) this.scaled[i * K + k] = std[k] * components[k * F + i];
  }

  /** The space of `model`. @throws Error when it has none */
  static fromModel(model: AtlasModel): HandPoseSpace {
    const meta = model.meta.learned.handPoseSpace;
    if (!meta) throw new Error('HandPoseSpace: the model has no hand pose space (learned.handPoseSpace)');
    return new HandPoseSpace(
      model.f32('handPose.mean'),
      model.f32('handPose.components'),
      model.f32('handPose.std'),
      meta.joints,
      meta.mirrorJoints,
    );
  }

  /** The joints of `side`. */
  joints(side: HandSide): readonly number[] {
    return side === 'left' ? this.leftJoints : this.rightJoints;
  }

  /**
   * Angles of `side`'s joints for coefficients `c` `[K]`.
   * @param angles out `[n,3]` XYZ Euler, radians, in {@link HandPoseSpace.joints} order
   * @param jacobian out (optional) `[n·3, K]` row-major ∂θ/∂c
   */
  anglesOf(c: ArrayLike<number>, side: HandSide, angles: Float64Array, jacobian?: Float64Array): void {
    const K = this.componentCount;
    if (c.length !== K) throw new Error(`HandPoseSpace.anglesOf: ${c.length} coefficients, expected ${K}`);
    const F = this.mean.length;
    const f = Float64Array.from(this.mean);
    for (let i = 0; i < F; i++) for (let k = 0; k < K; k++) f[i] += this.scaled[i * K + k] * c[k];
    for (let j = 0; j < F / 6; j++) {
      sixDToEuler(f, 6 * j, jacobian ? this.scaled : null, K, angles, 3 * j, jacobian ?? null);
    }
    if (side === 'right') {
      for (let j = 0; j < F / 6; j++) {
        for (const a of [1, 2]) {
          angles[3 * j + a] = -angles[3 * j + a];
          if (jacobian) for (let k = 0; k < K; k++) jacobian[(3 * j + a) * K + k] *= -1;
        }
      }
    }
  }
}
