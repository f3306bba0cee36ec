/**
 * Host-side mirrors of the WGSL structs in `shaders/`. Each struct has one packing function and one
 * byte size, tested against the WGSL declaration in `tests/node/layouts.test.ts`.
 */

/** Byte size of WGSL `SkinParams` (`shaders/skin_lbs.wgsl`). */
export const SKIN_PARAMS_BYTES = 16;

/** Fields of WGSL `SkinParams`. */
export interface SkinParams {
  /** Vertex count V of the mesh being skinned. */
  vertexCount: number;
  /** Joint count J of the transform array. */
  jointCount: number;
}

/** Packs {@link SkinParams} into its uniform-buffer bytes. */
export function packSkinParams(p: SkinParams): ArrayBuffer {
  const bytes = new ArrayBuffer(SKIN_PARAMS_BYTES);
  const u32 = new Uint32Array(bytes);
  u32[0] = p.vertexCount;
  u32[1] = p.jointCount;
  return bytes;
}

/** Byte size of WGSL `SubdivideParams` (`shaders/subdivide.wgsl`). */
export const SUBDIVIDE_PARAMS_BYTES = 16;

/** Packs WGSL `SubdivideParams`: the stencil's output row count. */
export function packSubdivideParams(p: { rowCount: number }): ArrayBuffer {
  const bytes = new ArrayBuffer(SUBDIVIDE_PARAMS_BYTES);
  new Uint32Array(bytes)[0] = p.rowCount;
  return bytes;
}

/** Byte size of WGSL `NormalsParams` (`shaders/quad_normals.wgsl`). */
export const NORMALS_PARAMS_BYTES = 16;

/** Packs WGSL `NormalsParams`: the render vertex count. */
export function packNormalsParams(p: { renderCount: number }): ArrayBuffer {
  const bytes = new ArrayBuffer(NORMALS_PARAMS_BYTES);
  new Uint32Array(bytes)[0] = p.renderCount;
  return bytes;
}

/** Byte size of WGSL `BlendParams` (`shaders/blend_add.wgsl`). */
export const BLEND_PARAMS_BYTES = 16;

/** Packs WGSL `BlendParams`: rows K the basis touches and its component count rounded up to 4. */
export function packBlendParams(p: { rowCount: number; coefficientSlots: number }): ArrayBuffer {
  if (p.coefficientSlots % 4 !== 0)
    throw new Error(`packBlendParams: ${p.coefficientSlots} coefficient slots is not a multiple of 4`);
  const bytes = new ArrayBuffer(BLEND_PARAMS_BYTES);
  const u32 = new Uint32Array(bytes);
  u32[0] = p.rowCount;
  u32[1] = p.coefficientSlots;
  return bytes;
}

/** Byte size of WGSL `FaceNormalsParams` (`shaders/face_normals.wgsl`). */
export const FACE_NORMALS_PARAMS_BYTES = 16;

/** Packs WGSL `FaceNormalsParams`: the quad count. */
export function packFaceNormalsParams(p: { faceCount: number }): ArrayBuffer {
  const bytes = new ArrayBuffer(FACE_NORMALS_PARAMS_BYTES);
  new Uint32Array(bytes)[0] = p.faceCount;
  return bytes;
}

/** Byte size of WGSL `CorrectiveParams` (`shaders/corrective_add.wgsl`). */
export const CORRECTIVE_PARAMS_BYTES = 16;

/**
 * Packs WGSL `CorrectiveParams`: touched vertex count T and the MLP output width padded to a
 * multiple of 4 (the kernel reads vec4 rows).
 */
export function packCorrectiveParams(p: { touchedCount: number; paddedWidth: number }): ArrayBuffer {
  if (p.paddedWidth % 4 !== 0) throw new Error(`packCorrectiveParams: width ${p.paddedWidth} is not a multiple of 4`);
  const bytes = new ArrayBuffer(CORRECTIVE_PARAMS_BYTES);
  new Uint32Array(bytes).set([p.touchedCount, p.paddedWidth]);
  return bytes;
}
