import type { QuadMesh } from './catmullClark';
import type { BlendBasis, SkinInfluences } from './meshData';

/**
 * A skeleton as the model file describes it (supplement §B–C). J joints, A attributes, E length
 * entries, K components.
 */
export interface SkeletonDescription {
  /** `[J]` parent of each joint: -1 for joint 0 (the root), else an index below the joint's own. */
  parents: Int32Array;
  /** `[J,3]` rest rotations θ̄, XYZ Euler (R = Rx·Ry·Rz), radians. */
  restRotations: Float32Array;
  /** `[J,3]` rest offsets t̄ in the parent's frame (the root's in world space), metres. */
  restOffsets: Float32Array;
  /** `[A]` attribute kinds: 0 scale (log2), 1 bone length (metres). */
  attributeKinds: Uint32Array;
  /** `[A]` joint each attribute names: the joint a scale scales, a length's segment end joint. */
  attributeJoints: Uint32Array;
  /**
   * `[A+1]` CSR starts of the length entries: attribute a owns entries `lengthStart[a]` ..
   * `lengthStart[a+1]−1`; 0 first, non-decreasing, E last; scales own none, lengths at least one.
   */
  lengthStart: Uint32Array;
  /** `[E]` joint whose rest offset each length entry moves (0 < joint < J). */
  lengthJoints: Uint32Array;
  /**
   * `[E,3]` each entry's displacement per metre of its attribute, in its joint's parent frame:
   * t̄_j ← t̄_j + Σ_e ℓ_a·d_e (docs/kinematics.md, "Bone lengths over a segment").
   */
  lengthDirections: Float32Array;
  /** `[K,A]` skeleton PCA basis, row n = K_n (K may be 0). */
  skeletonBasis: Float32Array;
  /** `[A]` mean attributes; zero when absent. */
  skeletonMean?: Float32Array;
}

/** Sizes of a pose-corrective set (layout in docs/kinematics.md, "Pose correctives"). */
export interface CorrectiveSizes {
  /** G groups (one per joint with correctives). */
  groupCount: number;
  /** Σ n_g neighbour-joint entries. */
  neighbourCount: number;
  /** H hidden units per group. */
  hiddenWidth: number;
  /** C outputs per group. */
  outputWidth: number;
  /** Σ V_g vertex entries. */
  vertexEntryCount: number;
}

/**
 * Sparse non-linear pose correctives in the crate's layout (docs/kinematics.md, "Pose correctives"):
 * G groups, hidden width H, output width C, Σn_g neighbour and ΣV_g vertex entries.
 */
export interface CorrectiveSet {
  /** The five sizes. */
  sizes: CorrectiveSizes;
  /** Hidden layer activation. */
  activation: 'relu' | 'tanh';
  /** `[G+1]` start of each group's neighbours in `groupJoints`. */
  groupJointStart: Uint32Array;
  /** `[Σn_g]` neighbour joints. */
  groupJoints: Uint32Array;
  /** `[Σ H·6·n_g]` group g's `[H, 6·n_g]` row-major block at `H·6·groupJointStart[g]`. */
  w1: Float32Array;
  /** `[G,H]` */
  b1: Float32Array;
  /** `[G,C,H]` */
  w2: Float32Array;
  /** `[G,C]` */
  b2: Float32Array;
  /** `[G+1]` start of each group's vertices in `groupVertices`. */
  groupVertexStart: Uint32Array;
  /** `[ΣV_g]` the vertices each group moves. */
  groupVertices: Uint32Array;
  /** `[ΣV_g,3,C]` P_j with the mask φ(A_j) folded in. */
  p: Float32Array;
}

/** The arrays of a {@link CorrectiveSet}, in the crate's buffer order. */
export const CORRECTIVE_ARRAYS = [
  'groupJointStart',
  'groupJoints',
  'w1',
  'b1',
  'w2',
  'b2',
  'groupVertexStart',
  'groupVertices',
  'p',
] as const;

/** What the mesh stages (blend shapes, correctives, subdivision, skinning) need of a model, at base resolution. */
export interface MeshSource {
  /** Joint count J. */
  jointCount: number;
  /** `[V,3]` template X̄, metres. */
  template: Float32Array;
  /** Surface basis S over all V vertices (rows 0..V−1). */
  surface: BlendBasis;
  /** Expression basis F over the vertices it moves, or `null` where the model has none. */
  expressions: BlendBasis | null;
  /** Base quad mesh with texture coordinates. */
  baseMesh: QuadMesh;
  /** Base skin weights. */
  influences: SkinInfluences;
  /** Contiguous face ranges at base resolution drawn with their own material (e.g. body, eyes). */
  parts?: { name: string; faceStart: number; faceCount: number }[];
  /** Pose correctives added at base resolution before subdivision; none when absent. */
  correctives?: CorrectiveSet;
}

/** A whole model as the evaluators take it: the mesh stages' data plus the skeleton and the limits. */
export interface ModelSource extends MeshSource {
  /** Template skeleton, attributes and skeleton PCA. */
  skeleton: SkeletonDescription;
  /** `[A]` lower attribute limits (the model's `skeletalAttributes[].min`); unlimited when absent. */
  attributeMin?: Float32Array;
  /** `[A]` upper attribute limits. */
  attributeMax?: Float32Array;
  /** `[J,3]` lower rotation limits, radians (the model's `learned.jointLimits`); unlimited when absent. */
  rotationMin?: Float32Array;
  /** `[J,3]` upper rotation limits. */
  rotationMax?: Float32Array;
  /** Pose correctives added to the base level's X̃; none when absent. */
  correctives?: CorrectiveSet;
}
