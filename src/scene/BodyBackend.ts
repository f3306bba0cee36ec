import type { Box3, BufferGeometry, Material, Mesh } from 'three/webgpu';
import type { OrtCorrectives } from '../gpu/loadOrtCorrectives';
import type { BodyParameters } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';

/** Where a body is evaluated: WGSL passes on the GPU, or the wasm reference evaluator on the CPU. */
export type BodyBackendKind = 'webgpu' | 'cpu';

/** What runs the correctives' MLP: the crate (wasm, the default), or onnxruntime-web on an EP. */
export type CorrectiveRunner = 'crate' | 'onnxruntime-web (wasm)' | 'onnxruntime-web (webgpu)';

/**
 * What a {@link Body} asks of the evaluator behind it; the GPU ({@link GpuBodyBackend}) and CPU
 * ({@link CpuBodyBackend}) paths implement it. A backend reads {@link BodyParameters} and its
 * per-group revisions itself and reruns only the stages a changed group reaches; it keeps no copy of
 * the parameters, so a level switch rebuilds from them.
 */
export interface BodyBackend {
  /** Which path this is. */
  readonly kind: BodyBackendKind;
  /** The three.js object that draws the body. */
  readonly mesh: Mesh<BufferGeometry, Material | Material[]>;
  /** The level of detail drawn. */
  readonly level: LevelName;
  /** Vertex count of the level drawn (its subdivided mesh, before the split at texture seams). */
  readonly vertexCount: number;
  /** `[J,3]` joint positions of the template skeleton (zero parameters), metres. */
  readonly restJointPositions: Float32Array;
  /** `[J,3]` joint world positions after the last update, metres (body-local). */
  readonly jointPositions: Float32Array;
  /** `[A]` the skeletal attributes ℓ used at the last update, after the PCA and clamping. */
  readonly attributes: Float32Array;
  /** `[J,4,4]` skinning transforms G after the last update, column-major (what the mesh is skinned with). */
  readonly skinningTransforms: Float32Array;
  /** `[J,4,4]` each joint's world transform after the last update, column-major, body-local (scale included). */
  readonly worldTransforms: Float32Array;
  /**
   * Called when the backend has something new to show outside {@link BodyBackend.update} (the GPU
   * backend: onnxruntime-web's correctives for a pose arrived), so that a viewer drawing on demand
   * draws again; `null` when nobody listens.
   */
  onAsyncChange: (() => void) | null;
  /**
   * The stages the last update that changed something ran, in order (GPU: `BodyEvaluator.lastStages`'
   * labels; CPU: `rest` for X̃ at the base, `subdivide-<level>`, `skin`, `normals`).
   */
  readonly lastStages: readonly string[];
  /**
   * Evaluates the groups of `params` that changed since the last call (and submits the GPU work).
   * @returns whether the body changed
   * @throws KinematicsError or Error where a value is rejected; the body keeps its last good shape
   */
  update(params: BodyParameters): boolean;
  /** Switches the level of detail; the next {@link BodyBackend.update} evaluates every group at it. */
  setLevel(level: LevelName): void;
  /** Sets the bounds three.js frames the body by (the backend may not know them: GPU vertices). */
  setBounds(box: Box3): void;
  /** What runs the correctives' MLP now. */
  readonly correctiveRunner: CorrectiveRunner;
  /**
   * Hands the correctives' MLP to onnxruntime-web (`loadOrtCorrectives`); the crate's MLP serves until
   * then and again if it fails. The backend owns `ort` from here on and disposes of it.
   * @returns false where this backend cannot take it (the CPU evaluator runs the crate's MLP inside)
   */
  handCorrectivesToOrt(ort: OrtCorrectives): boolean;
  /** Frees the backend's GPU or wasm buffers and its geometry. */
  dispose(): void;
}
