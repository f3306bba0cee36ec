import { int, type Json, joints, listedFile, obj, str } from './jsonFields';
import { ModelFormatError } from './safetensors';

/** `learned.poseCorrectives`: sizes of the sparse non-linear correctives (paper §3.3). */
export interface PoseCorrectivesMeta {
  /** Hidden layer activation. */
  activation: 'relu' | 'tanh';
  /** G groups, one per joint with correctives. */
  groups: number;
  /** H hidden units per group. */
  hiddenWidth: number;
  /** C outputs per group (columns of P). */
  outputWidth: number;
  /** Σ n_g neighbour-joint entries (length of `poseCorrectives.groupJoints`). */
  neighbourEntries: number;
  /** Σ V_g vertex entries (rows of `poseCorrectives.P`). */
  vertexEntries: number;
  /** `[G]` the joint of each group (its first neighbour). */
  joints: number[];
  /** File of the MLP stage as ONNX (`poseFeatures` [N,J,6] → `h` [N,G,C]). */
  mlp: string;
}

/** `learned.posePrior`: the VAE over body pose features (paper §3.4). */
export interface PosePriorMeta {
  /** Latent size (32). */
  latent: number;
  /** `[B]` the joints whose features R_6d(θ) − R_6d(0) it covers, in input order. */
  joints: number[];
  /** ONNX file: `features` [N,6B] → `mean`, `logVariance` [N,latent]. */
  encoder: string;
  /** ONNX file: `latent` [N,latent] → `features` [N,6B], `rotations` [N,B,3,3]. */
  decoder: string;
}

/** `learned.handPoseSpace`: PCA over one hand's pose features (the other hand mirrored). */
export interface HandPoseSpaceMeta {
  /** `[n]` the left hand's joints, in feature order. */
  joints: number[];
  /** `[n]` the right hand's twins of `joints`. */
  mirrorJoints: number[];
  /** K components (rows of `handPose.components`). */
  components: number;
}

/** `learned.jointLimits`: names of the `[J,3]` lower and upper limit tensors (radians, XYZ Euler). */
export interface JointLimitsMeta {
  /** Tensor name of the lower limits. */
  lower: string;
  /** Tensor name of the upper limits. */
  upper: string;
}

/** The learned parts; each `null` where the model has none. */
export interface LearnedMeta {
  /** Sparse non-linear pose correctives. */
  poseCorrectives: PoseCorrectivesMeta | null;
  /** VAE pose prior. */
  posePrior: PosePriorMeta | null;
  /** Hand pose PCA. */
  handPoseSpace: HandPoseSpaceMeta | null;
  /** Per-DoF joint limits. */
  jointLimits: JointLimitsMeta | null;
}

/**
 * Checks the `learned` section: sizes, joint indices, referenced files (tensor shapes are checked
 * against these by {@link AtlasModel}). Unknown keys are ignored; a missing or `null` part is absent.
 */
export function parseLearned(file: string, raw: unknown, J: number, files: Json): LearnedMeta {
  const l = raw === undefined || raw === null ? {} : obj(file, 'learned', raw);
  const part = (key: string) => (l[key] === undefined || l[key] === null ? null : obj(file, `learned.${key}`, l[key]));
  const pc = part('poseCorrectives');
  const pp = part('posePrior');
  const hp = part('handPoseSpace');
  const jl = part('jointLimits');
  let poseCorrectives: PoseCorrectivesMeta | null = null;
  if (pc) {
    const f = 'learned.poseCorrectives';
    if (pc.activation !== 'relu' && pc.activation !== 'tanh')
      throw new ModelFormatError(
        file,
        `${f}.activation`,
        `must be "relu" or "tanh", got ${JSON.stringify(pc.activation)}`,
      );
    const groups = int(file, `${f}.groups`, pc.groups, 1);
    const groupJoints = joints(file, `${f}.joints`, pc.joints, J);
    if (groupJoints.length !== groups)
      throw new ModelFormatError(file, `${f}.joints`, `${groupJoints.length} entries for ${groups} groups`);
    poseCorrectives = {
      activation: pc.activation,
      groups,
      hiddenWidth: int(file, `${f}.hiddenWidth`, pc.hiddenWidth, 1),
      outputWidth: int(file, `${f}.outputWidth`, pc.outputWidth, 1),
      neighbourEntries: int(file, `${f}.neighbourEntries`, pc.neighbourEntries, groups),
      vertexEntries: int(file, `${f}.vertexEntries`, pc.vertexEntries),
      joints: groupJoints,
      mlp: listedFile(file, `${f}.mlp`, pc.mlp, files),
    };
  }
  let posePrior: PosePriorMeta | null = null;
  if (pp) {
    const f = 'learned.posePrior';
    posePrior = {
      latent: int(file, `${f}.latent`, pp.latent, 1),
      joints: joints(file, `${f}.joints`, pp.joints, J),
      encoder: listedFile(file, `${f}.encoder`, pp.encoder, files),
      decoder: listedFile(file, `${f}.decoder`, pp.decoder, files),
    };
  }
  let handPoseSpace: HandPoseSpaceMeta | null = null;
  if (hp) {
    const f = 'learned.handPoseSpace';
    const left = joints(file, `${f}.joints`, hp.joints, J);
    const right = joints(file, `${f}.mirrorJoints`, hp.mirrorJoints, J);
    if (right.length !== left.length)
      throw new ModelFormatError(file, `${f}.mirrorJoints`, `${right.length} entries, joints has ${left.length}`);
    handPoseSpace = { joints: left, mirrorJoints: right, components: int(file, `${f}.components`, hp.components, 1) };
  }
  const jointLimits = jl
    ? {
        lower: str(file, 'learned.jointLimits.lower', jl.lower),
        upper: str(file, 'learned.jointLimits.upper', jl.upper),
      }
    : null;
  return { poseCorrectives, posePrior, handPoseSpace, jointLimits };
}
