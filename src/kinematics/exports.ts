import type { CorrectiveBufferId, KeypointBufferId, MeshBufferId, RigBufferId } from './bufferIds';

/**
 * The raw `extern "C"` exports of the kinematics module (`wasm/src/ffi/`, one file per handle) and its
 * error codes. Pointers and sizes are plain numbers (byte offsets and element counts in wasm32 memory);
 * buffer ids are each handle's own type from the generated `bufferIds.ts`.
 */

/** Version of the ABI this wrapper speaks; must equal the crate's `ffi::ABI_VERSION`. */
export const ABI_VERSION = 4;

/** Messages of the crate's `KinematicsError::code()` values. */
export const ERROR_TEXT: Readonly<Record<number, string>> = {
  1: 'array length does not match its shape',
  2: 'a skinning influence names a joint that does not exist',
  3: 'input contains NaN or infinity',
  4: 'null pointer for a non-empty array',
  5: 'parents must list the root first and every parent before its children',
  6: 'a skeletal attribute has an unknown kind or names a missing joint',
  7: 'pose angle or skeletal attribute outside its limits',
  8: "a limit's minimum exceeds its maximum",
  9: 'skinning supports at most 256 joints',
  10: 'an index names a vertex or joint that does not exist',
  11: 'unknown buffer id, mode or option',
};

/** Named error codes, for `catch` blocks that branch on {@link KinematicsError.code}. */
export const ErrorCode = {
  LengthMismatch: 1,
  JointIndexOutOfRange: 2,
  NonFinite: 3,
  NullPointer: 4,
  InvalidParents: 5,
  InvalidAttribute: 6,
  OutOfRange: 7,
  InvalidLimits: 8,
  TooManyJoints: 9,
  IndexOutOfRange: 10,
  InvalidArgument: 11,
} as const;

/** A kinematics call failed; `code` is the crate's `KinematicsError::code()`. */
export class KinematicsError extends Error {
  /** Numeric error code from the wasm module (see {@link ErrorCode}). */
  readonly code: number;
  /**
   * @param call the operation that failed
   * @param code its status
   */
  constructor(call: string, code: number) {
    super(`${call}: ${ERROR_TEXT[code] ?? `error code ${code}`}`);
    this.name = 'KinematicsError';
    this.code = code;
  }
}

/** Throws a {@link KinematicsError} unless `code` is 0. */
export function check(call: string, code: number): void {
  if (code !== 0) throw new KinematicsError(call, code);
}

/** The module's exports. */
export interface KinematicsExports {
  memory: WebAssembly.Memory;
  atlas_abi_version(): number;
  atlas_alloc(bytes: number): number;
  atlas_free(ptr: number, bytes: number): void;
  atlas_skin_positions(
    rest: number,
    joints: number,
    weights: number,
    vertexCount: number,
    transforms: number,
    jointCount: number,
    out: number,
  ): number;
  atlas_rig_new(
    jointCount: number,
    parents: number,
    restRotations: number,
    restOffsets: number,
    attributeCount: number,
    kinds: number,
    attributeJoints: number,
    lengthStart: number,
    lengthEntryCount: number,
    lengthJoints: number,
    lengthDirections: number,
    componentCount: number,
    basis: number,
    mean: number,
    status: number,
  ): number;
  atlas_rig_free(rig: number): void;
  atlas_rig_buffer(rig: number, id: RigBufferId): number;
  atlas_rig_buffer_len(rig: number, id: RigBufferId): number;
  atlas_rig_set_limit_mode(rig: number, mode: number): number;
  atlas_rig_update(rig: number): number;
  atlas_rig_clamped_count(rig: number): number;
  atlas_keypoints_new(
    rig: number,
    keypointCount: number,
    indptr: number,
    indices: number,
    weights: number,
    vertexCount: number,
    rest: number,
    skinJoints: number,
    skinWeights: number,
    status: number,
  ): number;
  atlas_keypoints_free(set: number): void;
  atlas_keypoints_set_rest_vertices(set: number, rig: number, rest: number, vertexCount: number): number;
  atlas_keypoints_evaluate(set: number, rig: number, withJacobian: number): number;
  atlas_keypoints_output(set: number, which: KeypointBufferId): number;
  atlas_keypoints_output_len(set: number, which: KeypointBufferId): number;
  atlas_keypoints_size(set: number, which: number): number;
  atlas_mesh_new(
    vertexCount: number,
    surfaceCount: number,
    expressionCount: number,
    expressionVertexCount: number,
    faceCount: number,
    stencilEntryCount: number,
    status: number,
  ): number;
  atlas_mesh_free(mesh: number): void;
  atlas_mesh_add_correctives(
    mesh: number,
    groupCount: number,
    neighbourCount: number,
    hiddenWidth: number,
    outputWidth: number,
    vertexEntryCount: number,
    activation: number,
  ): number;
  atlas_correctives_new(
    groupCount: number,
    neighbourCount: number,
    hiddenWidth: number,
    outputWidth: number,
    vertexEntryCount: number,
    activation: number,
    status: number,
  ): number;
  atlas_correctives_free(set: number): void;
  atlas_correctives_buffer(set: number, id: CorrectiveBufferId): number;
  atlas_correctives_buffer_len(set: number, id: CorrectiveBufferId): number;
  atlas_correctives_evaluate_mlp(set: number, rig: number): number;
  atlas_mesh_buffer(mesh: number, id: MeshBufferId): number;
  atlas_mesh_buffer_len(mesh: number, id: MeshBufferId): number;
  atlas_mesh_correctives_buffer(mesh: number, id: CorrectiveBufferId): number;
  atlas_mesh_correctives_buffer_len(mesh: number, id: CorrectiveBufferId): number;
  atlas_mesh_validate(mesh: number): number;
  atlas_mesh_evaluate(mesh: number, rig: number, source: number, flags: number): number;
  /** Only in the benchmark build (`--features synthetic`). */
  atlas_synthetic_rig?(seed: number): number;
  /** Only in the benchmark build (`--features synthetic`). */
  atlas_synthetic_levels?(rig: number, level: number, seed: number, out: number): number;
}
