import { RigBufferId } from './bufferIds';
import { check, type KinematicsExports } from './exports';
import { WasmBuffer } from './WasmBuffer';

/** What to do with pose angles and attributes outside their limits (docs/kinematics.md, "Limits"). */
export type LimitMode = 'clamp' | 'error';

/**
 * A posable skeleton in wasm memory: write the inputs (typed arrays viewing wasm memory), call
 * {@link Rig.update}, read the outputs. Nothing is allocated per frame. Create with
 * `Kinematics.createRig`; free with {@link Rig.dispose}.
 *
 * Every view is re-created when wasm memory grows, so read the getters again after any call that may
 * allocate (creating rigs, meshes or keypoint sets), rather than keeping an array across it.
 */
export class Rig {
  /** Joint count J. */
  readonly jointCount: number;
  /** Skeletal attribute count A. */
  readonly attributeCount: number;
  /** Skeleton PCA component count K. */
  readonly componentCount: number;
  /** @internal the `*mut Rig` handle */
  readonly handle: number;
  private readonly exports: KinematicsExports;
  private readonly views = new Map<RigBufferId, WasmBuffer<Float32Array>>();
  private freed = false;

  /** @internal use `Kinematics.createRig` */
  constructor(exports: KinematicsExports, handle: number) {
    this.exports = exports;
    this.handle = handle;
    this.jointCount = exports.atlas_rig_buffer_len(handle, RigBufferId.rotations) / 3;
    this.attributeCount = exports.atlas_rig_buffer_len(handle, RigBufferId.attributeOffsets);
    this.componentCount = exports.atlas_rig_buffer_len(handle, RigBufferId.skeletonCoefficients);
  }

  /** Jacobian columns P = 3J + 3 + K + A: pose angles, root translation, PCA coefficients, attribute offsets. */
  get parameterCount(): number {
    return 3 * this.jointCount + 3 + this.componentCount + this.attributeCount;
  }

  /** Input `[J,3]` Euler angles θ per joint (XYZ, radians). */
  get rotations(): Float32Array {
    return this.view(RigBufferId.rotations);
  }
  /** Input `[3]` root translation τ, metres. */
  get translation(): Float32Array {
    return this.view(RigBufferId.translation);
  }
  /** Input `[K]` skeleton PCA coefficients β^k. */
  get skeletonCoefficients(): Float32Array {
    return this.view(RigBufferId.skeletonCoefficients);
  }
  /** Input `[A]` direct attribute offsets δℓ (what the UI's sliders set). */
  get attributeOffsets(): Float32Array {
    return this.view(RigBufferId.attributeOffsets);
  }
  /** Input `[J,3]` lower pose limits, radians (-∞ when unset). */
  get rotationMin(): Float32Array {
    return this.view(RigBufferId.rotationMin);
  }
  /** Input `[J,3]` upper pose limits, radians (+∞ when unset). */
  get rotationMax(): Float32Array {
    return this.view(RigBufferId.rotationMax);
  }
  /** Input `[A]` lower attribute limits (-∞ when unset). */
  get attributeMin(): Float32Array {
    return this.view(RigBufferId.attributeMin);
  }
  /** Input `[A]` upper attribute limits (+∞ when unset). */
  get attributeMax(): Float32Array {
    return this.view(RigBufferId.attributeMax);
  }
  /** Output `[J,3]` the angles used, after clamping. */
  get effectiveRotations(): Float32Array {
    return this.view(RigBufferId.effectiveRotations);
  }
  /** Output `[A]` ℓ = mean + Kᵀβ^k + δℓ, after clamping. */
  get attributes(): Float32Array {
    return this.view(RigBufferId.attributes);
  }
  /** Output `[J,4,4]` world transforms T_j, column-major. */
  get worldTransforms(): Float32Array {
    return this.view(RigBufferId.worldTransforms);
  }
  /** Output `[J,4,4]` skinning transforms G_j = T_j·T_j(0)^-1, column-major (what the GPU skins with). */
  get skinningTransforms(): Float32Array {
    return this.view(RigBufferId.skinningTransforms);
  }
  /** Output `[J,3]` joint world positions, metres. */
  get jointPositions(): Float32Array {
    return this.view(RigBufferId.jointPositions);
  }
  /** Output `[J,6]` pose features R_6d(θ_j) − R_6d(0): R's first two columns minus the identity's. */
  get poseFeatures(): Float32Array {
    return this.view(RigBufferId.poseFeatures);
  }

  /**
   * Sets the limit policy: `clamp` (default) clamps and counts out-of-range values; `error` makes
   * {@link Rig.update} throw instead.
   */
  setLimitMode(mode: LimitMode): void {
    check('Rig.setLimitMode', this.exports.atlas_rig_set_limit_mode(this.live(), mode === 'clamp' ? 0 : 1));
  }

  /**
   * ℓ, limits, forward kinematics, skinning transforms and pose features from the inputs.
   * @returns how many angles and attributes were clamped
   * @throws KinematicsError on NaN/∞ inputs, invalid limits, or (mode `error`) out-of-range values; the
   *   outputs then keep their previous values
   */
  update(): number {
    check('Rig.update', this.exports.atlas_rig_update(this.live()));
    return this.exports.atlas_rig_clamped_count(this.handle);
  }

  /** Frees the rig's wasm memory; the rig and its views are unusable afterwards. */
  dispose(): void {
    if (this.freed) return;
    this.freed = true;
    this.exports.atlas_rig_free(this.handle);
    this.views.clear();
  }

  /** @internal the handle, after checking the rig is alive */
  live(): number {
    if (this.freed) throw new Error('Rig: used after dispose()');
    return this.handle;
  }

  private view(id: RigBufferId): Float32Array {
    let b = this.views.get(id);
    if (!b) {
      const h = this.live();
      b = new WasmBuffer<Float32Array>(
        this.exports.memory,
        Float32Array,
        this.exports.atlas_rig_buffer(h, id),
        this.exports.atlas_rig_buffer_len(h, id),
      );
      this.views.set(id, b);
    }
    return b.view;
  }
}
