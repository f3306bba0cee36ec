import { KeypointBufferId, MeshBufferId } from './bufferIds';
import type { CpuMesh } from './CpuMesh';
import { check, type KinematicsExports } from './exports';
import type { Rig } from './Rig';
import { WasmBuffer } from './WasmBuffer';

/**
 * Keypoints as sparse rows over the points `[joints (J); vertices (V)]`, the model file's form
 * (`keypoints.<set>.indptr/indices/weights`): keypoint n = Σ_{e ∈ row n} weights[e] · point[indices[e]],
 * where an index below J is a joint's world position and J + i is skinned vertex i.
 */
export interface KeypointDefinition {
  /** `[N+1]` row offsets. */
  indptr: Uint32Array | Int32Array;
  /** `[nnz]` point per entry. */
  indices: Uint32Array | Int32Array;
  /** `[nnz]` weight per entry. */
  weights: Float32Array;
}

/**
 * Keypoint positions and their analytic Jacobian on one rig. Create with `Kinematics.createKeypoints`.
 * Call `rig.update()` first: {@link KeypointEvaluator.evaluate} reads the rig's last update.
 */
export class KeypointEvaluator {
  /** Keypoint count N. */
  readonly count: number;
  /** Jacobian columns P = 3J + 3 + K + A (see `Rig.parameterCount`). */
  readonly parameterCount: number;
  /** @internal the `*mut KeypointSet` handle */
  readonly handle: number;
  private readonly exports: KinematicsExports;
  private readonly positionBuffer: WasmBuffer<Float32Array>;
  private readonly jacobianBuffer: WasmBuffer<Float32Array>;
  private freed = false;

  /** @internal use `Kinematics.createKeypoints` */
  constructor(exports: KinematicsExports, handle: number) {
    this.exports = exports;
    this.handle = handle;
    this.count = exports.atlas_keypoints_size(handle, 0);
    this.parameterCount = exports.atlas_keypoints_size(handle, 1);
    const out = (id: KeypointBufferId) =>
      new WasmBuffer<Float32Array>(
        exports.memory,
        Float32Array,
        exports.atlas_keypoints_output(handle, id),
        exports.atlas_keypoints_output_len(handle, id),
      );
    this.positionBuffer = out(KeypointBufferId.positions);
    this.jacobianBuffer = out(KeypointBufferId.jacobian);
  }

  /** Output `[N,3]` world positions, metres. */
  get positions(): Float32Array {
    return this.positionBuffer.view;
  }

  /**
   * Output `[N,3,P]` row-major: ∂(keypoint n, axis c)/∂(parameter p) at `(n·3 + c)·P + p`; columns are
   * pose angles (joint-major x, y, z; radians), root translation, skeleton PCA coefficients, attribute
   * offsets. Clamped angles and attributes have zero columns.
   */
  get jacobian(): Float32Array {
    return this.jacobianBuffer.view;
  }

  /** Positions and (by default) the Jacobian at `rig`'s last update. @throws KinematicsError */
  evaluate(rig: Rig, withJacobian = true): void {
    check(
      'KeypointEvaluator.evaluate',
      this.exports.atlas_keypoints_evaluate(this.live(), rig.live(), withJacobian ? 1 : 0),
    );
  }

  /**
   * Re-attaches vertex keypoints to a new surface: `mesh`'s last X̃ (its `restVertices`), e.g. after
   * the surface coefficients changed. @throws KinematicsError when the vertex count differs
   */
  setRestVertices(rig: Rig, mesh: CpuMesh): void {
    const code = this.exports.atlas_keypoints_set_rest_vertices(
      this.live(),
      rig.live(),
      mesh.address(MeshBufferId.restVertices),
      mesh.sizes.vertexCount,
    );
    check('KeypointEvaluator.setRestVertices', code);
  }

  /** Frees the set's wasm memory. */
  dispose(): void {
    if (this.freed) return;
    this.freed = true;
    this.exports.atlas_keypoints_free(this.handle);
  }

  private live(): number {
    if (this.freed) throw new Error('KeypointEvaluator: used after dispose()');
    return this.handle;
  }
}
