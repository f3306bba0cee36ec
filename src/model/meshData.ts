// The arrays the evaluation stages read, as plain typed arrays: the CPU evaluator, the GPU passes and
// the level-of-detail builder share these shapes (docs/model-format.md names the tensors behind them).

/** A linear basis over some or all of a mesh's vertices. */
export interface BlendBasis {
  /** `[N,K,3]` f32 basis vectors, component-major. */
  basis: Float32Array;
  /** `[K]` vertex index of each row, distinct. */
  rows: Uint32Array;
  /** Component count N. */
  componentCount: number;
}

/** Skin weights of a mesh: 8 influences per vertex. */
export interface SkinInfluences {
  /** `[V,8]` joint index per influence, one byte each. */
  joints: Uint8Array;
  /** `[V,8]` weight per influence, summing to 1 per vertex. */
  weights: Float32Array;
  /** Joint count J. */
  jointCount: number;
}

/** A linear subdivision step as a CSR matrix from coarse to fine vertices. */
export interface SubdivisionStencil {
  /** Fine vertex count R. */
  rowCount: number;
  /** Coarse vertex count C. */
  colCount: number;
  /** `[R+1]` row offsets. */
  rowOffsets: Uint32Array;
  /** `[nnz]` coarse vertex per entry, each below C. */
  cols: Uint32Array;
  /** `[nnz]` weight per entry. */
  weights: Float32Array;
}
