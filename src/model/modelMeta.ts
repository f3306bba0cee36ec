import { ModelFormatError } from './safetensors';

/** A joint of `model.json`. */
export interface JointMeta {
  /** Joint name (MakeHuman's; `.L`/`.R` for the body's left/right). */
  name: string;
  /** Parent's index, −1 for the root. Parents precede children. */
  parent: number;
  /** Index of the left/right twin (itself on the midline). */
  mirror: number;
}

/** A skeletal attribute of `model.json` (paper §3.2, supplement §B). */
export interface AttributeMeta {
  /** Attribute name, e.g. `scale.head`, `length.upperarm.L`. */
  name: string;
  /** `scale`: σ in log2 units; `boneLength`: t in metres. */
  kind: 'scale' | 'boneLength';
  /** Joint it acts on. */
  joint: number;
  /** Slider range. */
  min: number;
  /** Slider range. */
  max: number;
  /** Index of the left/right twin attribute. */
  mirror: number;
  /** `log2` or `meters`. */
  units: string;
}

/** A mesh part: a contiguous range of vertices and faces with its own material. */
export interface MeshPart {
  /** `body` or `eyes`. */
  name: string;
  /** First vertex. */
  vertexStart: number;
  /** Vertex count. */
  vertexCount: number;
  /** First face. */
  faceStart: number;
  /** Face count. */
  faceCount: number;
}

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

/** The parsed, checked `model.json` (`docs/model-format.md`). */
export interface ModelMeta {
  /** Always `atlas-web-model`. */
  format: 'atlas-web-model';
  /** Format version (2). */
  version: number;
  /** Model name. */
  name: string;
  /** Mesh counts and parts. */
  mesh: { vertices: number; faces: number; uvs: number; parts: MeshPart[] };
  /** J joints. */
  joints: JointMeta[];
  /** A skeletal attributes. */
  skeletalAttributes: AttributeMeta[];
  /** S surface components. */
  shapeComponents: number;
  /** K skeleton components. */
  skeletonComponents: number;
  /** E expression names (ARKit). */
  expressions: string[];
  /** Influences per vertex (8). */
  maxInfluences: number;
  /** Levels of detail. */
  lods: {
    name: string;
    subdivisions: number;
    vertices: number;
    faces: number;
    bodyVertices: number;
    stored: boolean;
  }[];
  /** Keypoint sets, names in tensor row order. */
  keypoints: Record<string, { names: string[]; count: number }>;
  /** For the `face` keypoints that have one, the MediaPipe Face Mesh (468-point) index of the same point. */
  faceMeshIndices: Record<string, number>;
  /** Learned parts; `null` where absent. */
  learned: LearnedMeta;
  /** Where every tensor is: file, dtype, shape. */
  tensors: Record<string, { file: string; dtype: string; shape: number[] }>;
  /** Every file's size and sha256. */
  files: Record<string, { bytes: number; sha256: string }>;
  /** Sources and licenses. */
  provenance: Record<string, unknown>;
}

/**
 * Format versions this loader reads: 2 (F16 bases and correctives' P; docs/model-format.md, "Versions").
 * Version 1 files are refused rather than read, so that an old model folder is rebuilt, not half-used.
 */
export const SUPPORTED_VERSIONS = [2];

type Json = Record<string, unknown>;

function obj(file: string, field: string, v: unknown): Json {
  if (v === null || typeof v !== 'object' || Array.isArray(v))
    throw new ModelFormatError(file, field, 'must be an object');
  return v as Json;
}

function int(file: string, field: string, v: unknown, min = 0): number {
  if (typeof v !== 'number' || !Number.isInteger(v) || v < min) {
    throw new ModelFormatError(file, field, `must be an integer ≥ ${min}, got ${JSON.stringify(v)}`);
  }
  return v;
}

function num(file: string, field: string, v: unknown): number {
  if (typeof v !== 'number' || !Number.isFinite(v))
    throw new ModelFormatError(file, field, `must be a finite number, got ${JSON.stringify(v)}`);
  return v;
}

function str(file: string, field: string, v: unknown): string {
  if (typeof v !== 'string') throw new ModelFormatError(file, field, `must be a string, got ${JSON.stringify(v)}`);
  return v;
}

function arr(file: string, field: string, v: unknown): unknown[] {
  if (!Array.isArray(v)) throw new ModelFormatError(file, field, 'must be an array');
  return v;
}

function joints(file: string, field: string, v: unknown, J: number): number[] {
  return arr(file, field, v).map((j, i) => {
    const k = int(file, `${field}[${i}]`, j);
    if (k >= J) throw new ModelFormatError(file, `${field}[${i}]`, `${k} is not a joint`);
    return k;
  });
}

function listedFile(file: string, field: string, v: unknown, files: Json): string {
  const name = str(file, field, v);
  if (!(name in files)) throw new ModelFormatError(file, field, `${name} is not listed in files`);
  return name;
}

/**
 * Checks the `learned` section: sizes, joint indices, referenced files (tensor shapes are checked
 * against these by {@link AtlasModel}). Unknown keys are ignored; a missing or `null` part is absent.
 */
function parseLearned(file: string, raw: unknown, J: number, files: Json): LearnedMeta {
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

/**
 * Checks `model.json`'s fields and cross-references (counts, indices, ranges) and returns it typed.
 * @param file the file's name, for errors
 * @throws ModelFormatError naming the file and the field
 */
export function parseModelMeta(file: string, raw: unknown): ModelMeta {
  const m = obj(file, '(root)', raw);
  if (m.format !== 'atlas-web-model')
    throw new ModelFormatError(file, 'format', `must be "atlas-web-model", got ${JSON.stringify(m.format)}`);
  const version = int(file, 'version', m.version, 1);
  if (!SUPPORTED_VERSIONS.includes(version)) {
    throw new ModelFormatError(
      file,
      'version',
      `${version} is not supported (this loader reads version ${SUPPORTED_VERSIONS.join(' or ')}; ` +
        'rebuild the model with tools/build_model.sh)',
    );
  }
  const mesh = obj(file, 'mesh', m.mesh);
  const V = int(file, 'mesh.vertices', mesh.vertices, 1);
  const F = int(file, 'mesh.faces', mesh.faces, 1);
  const parts = arr(file, 'mesh.parts', mesh.parts).map((p, i) => {
    const o = obj(file, `mesh.parts[${i}]`, p);
    const part = {
      name: str(file, `mesh.parts[${i}].name`, o.name),
      vertexStart: int(file, `mesh.parts[${i}].vertexStart`, o.vertexStart),
      vertexCount: int(file, `mesh.parts[${i}].vertexCount`, o.vertexCount),
      faceStart: int(file, `mesh.parts[${i}].faceStart`, o.faceStart),
      faceCount: int(file, `mesh.parts[${i}].faceCount`, o.faceCount),
    };
    if (part.vertexStart + part.vertexCount > V || part.faceStart + part.faceCount > F) {
      throw new ModelFormatError(file, `mesh.parts[${i}]`, 'reaches beyond the mesh');
    }
    return part;
  });
  const joints = arr(file, 'joints', m.joints).map((j, i) => {
    const o = obj(file, `joints[${i}]`, j);
    const parent = int(file, `joints[${i}].parent`, o.parent, -1);
    if ((i === 0) !== (parent === -1) || parent >= i) {
      throw new ModelFormatError(
        file,
        `joints[${i}].parent`,
        `${parent} must precede the joint (only joint 0 is the root)`,
      );
    }
    return { name: str(file, `joints[${i}].name`, o.name), parent, mirror: int(file, `joints[${i}].mirror`, o.mirror) };
  });
  const J = joints.length;
  if (J < 1 || J > 256) throw new ModelFormatError(file, 'joints', `${J} joints; 1..256 are supported`);
  joints.forEach((j, i) => {
    if (j.mirror >= J) throw new ModelFormatError(file, `joints[${i}].mirror`, `${j.mirror} is not a joint`);
  });
  const skeletalAttributes = arr(file, 'skeletalAttributes', m.skeletalAttributes).map((a, i) => {
    const f = `skeletalAttributes[${i}]`;
    const o = obj(file, f, a);
    const kind = o.kind;
    if (kind !== 'scale' && kind !== 'boneLength')
      throw new ModelFormatError(file, `${f}.kind`, `unknown kind ${JSON.stringify(kind)}`);
    const attr = {
      name: str(file, `${f}.name`, o.name),
      kind,
      joint: int(file, `${f}.joint`, o.joint),
      min: num(file, `${f}.min`, o.min),
      max: num(file, `${f}.max`, o.max),
      mirror: int(file, `${f}.mirror`, o.mirror),
      units: str(file, `${f}.units`, o.units),
    } satisfies AttributeMeta;
    if (attr.joint >= J) throw new ModelFormatError(file, `${f}.joint`, `${attr.joint} is not a joint`);
    if (!(attr.min < attr.max)) throw new ModelFormatError(file, `${f}.min`, 'must be below max');
    return attr;
  });
  skeletalAttributes.forEach((a, i) => {
    if (a.mirror >= skeletalAttributes.length)
      throw new ModelFormatError(file, `skeletalAttributes[${i}].mirror`, 'is not an attribute');
  });
  if (m.maxInfluences !== 8)
    throw new ModelFormatError(file, 'maxInfluences', `${String(m.maxInfluences)}; this loader reads 8`);
  const tensors = obj(file, 'tensors', m.tensors);
  const files = obj(file, 'files', m.files);
  for (const [name, t] of Object.entries(tensors)) {
    const o = obj(file, `tensors.${name}`, t);
    str(file, `tensors.${name}.file`, o.file);
    if (!(String(o.file) in files))
      throw new ModelFormatError(file, `tensors.${name}.file`, `${String(o.file)} is not listed in files`);
  }
  for (const [name, f] of Object.entries(files)) {
    int(file, `files.${name}.bytes`, obj(file, `files.${name}`, f).bytes, 8);
    if (name.includes('/') || name.includes('..'))
      throw new ModelFormatError(file, `files.${name}`, 'must be a plain file name');
  }
  const keypoints = obj(file, 'keypoints', m.keypoints);
  for (const [set, k] of Object.entries(keypoints)) {
    const o = obj(file, `keypoints.${set}`, k);
    const names = arr(file, `keypoints.${set}.names`, o.names);
    if (names.length !== int(file, `keypoints.${set}.count`, o.count)) {
      throw new ModelFormatError(file, `keypoints.${set}.count`, `${String(o.count)} but ${names.length} names`);
    }
  }
  const faceNames = new Set(
    keypoints.face ? (obj(file, 'keypoints.face', keypoints.face).names as string[]) : ([] as string[]),
  );
  const faceMeshIndices: Record<string, number> = {};
  for (const [name, index] of Object.entries(
    m.faceMeshIndices === undefined ? {} : obj(file, 'faceMeshIndices', m.faceMeshIndices),
  )) {
    if (!faceNames.has(name)) throw new ModelFormatError(file, `faceMeshIndices.${name}`, 'is not a face keypoint');
    const i = int(file, `faceMeshIndices.${name}`, index);
    if (i >= 468) throw new ModelFormatError(file, `faceMeshIndices.${name}`, `${i} is not a face mesh index (< 468)`);
    faceMeshIndices[name] = i;
  }
  return {
    format: 'atlas-web-model',
    version,
    name: str(file, 'name', m.name),
    mesh: { vertices: V, faces: F, uvs: int(file, 'mesh.uvs', mesh.uvs, 1), parts },
    joints,
    skeletalAttributes,
    shapeComponents: int(file, 'shapeComponents', m.shapeComponents),
    skeletonComponents: int(file, 'skeletonComponents', m.skeletonComponents),
    expressions: arr(file, 'expressions', m.expressions).map((e, i) => str(file, `expressions[${i}]`, e)),
    maxInfluences: int(file, 'maxInfluences', m.maxInfluences, 1),
    lods: arr(file, 'lods', m.lods) as ModelMeta['lods'],
    keypoints: keypoints as ModelMeta['keypoints'],
    faceMeshIndices,
    learned: parseLearned(file, m.learned, J, files),
    tensors: tensors as ModelMeta['tensors'],
    files: files as ModelMeta['files'],
    provenance: obj(file, 'provenance', m.provenance),
  };
}
