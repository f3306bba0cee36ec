import { arr, int, type Json, listedFile, num, obj, str, unique } from './jsonFields';
import { type LearnedMeta, parseLearned } from './learnedMeta';
import { ModelFormatError } from './safetensors';

export type {
  HandPoseSpaceMeta,
  JointLimitsMeta,
  LearnedMeta,
  PoseCorrectivesMeta,
  PosePriorMeta,
} from './learnedMeta';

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

const DTYPES = new Set(['F32', 'F16', 'I32', 'U32', 'I16', 'U16', 'U8', 'I8']);

/** `tensors.<name>`: a listed file, a known dtype and a shape of non-negative integers. */
function parseTensorEntry(file: string, name: string, t: unknown, files: Json): void {
  const f = `tensors.${name}`;
  const o = obj(file, f, t);
  listedFile(file, `${f}.file`, o.file, files);
  if (typeof o.dtype !== 'string' || !DTYPES.has(o.dtype))
    throw new ModelFormatError(file, `${f}.dtype`, `unknown dtype ${JSON.stringify(o.dtype)}`);
  arr(file, `${f}.shape`, o.shape).forEach((d, i) => {
    int(file, `${f}.shape[${i}]`, d);
  });
}

/** `lods[i]`: a named level with its counts. */
function parseLod(file: string, i: number, raw: unknown): ModelMeta['lods'][number] {
  const f = `lods[${i}]`;
  const o = obj(file, f, raw);
  if (typeof o.stored !== 'boolean') throw new ModelFormatError(file, `${f}.stored`, 'must be true or false');
  return {
    name: str(file, `${f}.name`, o.name),
    subdivisions: int(file, `${f}.subdivisions`, o.subdivisions),
    vertices: int(file, `${f}.vertices`, o.vertices, 1),
    faces: int(file, `${f}.faces`, o.faces, 1),
    bodyVertices: int(file, `${f}.bodyVertices`, o.bodyVertices, 1),
    stored: o.stored,
  };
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
    if (joints[j.mirror].mirror !== i)
      throw new ModelFormatError(
        file,
        `joints[${i}].mirror`,
        `${j.mirror}'s twin is ${joints[j.mirror].mirror}, not ${i}`,
      );
  });
  unique(
    file,
    'joints',
    joints.map((j) => j.name),
  );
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
    const f = `skeletalAttributes[${i}].mirror`;
    if (a.mirror >= skeletalAttributes.length) throw new ModelFormatError(file, f, 'is not an attribute');
    const twin = skeletalAttributes[a.mirror];
    if (twin.mirror !== i || twin.kind !== a.kind)
      throw new ModelFormatError(file, f, `${a.mirror} (${twin.name}) is not this attribute's twin`);
  });
  unique(
    file,
    'skeletalAttributes',
    skeletalAttributes.map((a) => a.name),
  );
  if (m.maxInfluences !== 8)
    throw new ModelFormatError(file, 'maxInfluences', `${String(m.maxInfluences)}; this loader reads 8`);
  const tensors = obj(file, 'tensors', m.tensors);
  const files = obj(file, 'files', m.files);
  for (const [name, t] of Object.entries(tensors)) parseTensorEntry(file, name, t, files);
  for (const [name, f] of Object.entries(files)) {
    const o = obj(file, `files.${name}`, f);
    int(file, `files.${name}.bytes`, o.bytes, 8);
    if (typeof o.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(o.sha256))
      throw new ModelFormatError(
        file,
        `files.${name}.sha256`,
        `must be 64 hex digits, got ${JSON.stringify(o.sha256)}`,
      );
    if (name.includes('/') || name.includes('..'))
      throw new ModelFormatError(file, `files.${name}`, 'must be a plain file name');
  }
  const keypoints = obj(file, 'keypoints', m.keypoints);
  for (const [set, k] of Object.entries(keypoints)) {
    const o = obj(file, `keypoints.${set}`, k);
    const names = arr(file, `keypoints.${set}.names`, o.names).map((n, i) =>
      str(file, `keypoints.${set}.names[${i}]`, n),
    );
    unique(file, `keypoints.${set}.names`, names);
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
    expressions: unique(
      file,
      'expressions',
      arr(file, 'expressions', m.expressions).map((e, i) => str(file, `expressions[${i}]`, e)),
    ),
    maxInfluences: int(file, 'maxInfluences', m.maxInfluences, 1),
    lods: arr(file, 'lods', m.lods).map((l, i) => parseLod(file, i, l)),
    keypoints: keypoints as ModelMeta['keypoints'],
    faceMeshIndices,
    learned: parseLearned(file, m.learned, J, files),
    tensors: tensors as ModelMeta['tensors'],
    files: files as ModelMeta['files'],
    provenance: obj(file, 'provenance', m.provenance),
  };
}
