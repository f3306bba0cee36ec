import { type Expected, type ModelCounts, ModelValidator, type TensorValues } from './ModelValidator';
import type { ModelMeta } from './modelMeta';

export type { ModelCounts } from './ModelValidator';

import { ModelFormatError, parseSafetensors, type RawTensor, type TensorDtype } from './safetensors';

/** One keypoint set as a sparse matrix over `[J joints; V posed vertices]`. */
export interface KeypointSet {
  /** Landmark names in row order. */
  names: string[];
  /** `[N+1]` CSR row pointers. */
  indptr: Int32Array;
  /** `[nnz]` point index: `< J` a joint, else vertex `i − J`. */
  indices: Int32Array;
  /** `[nnz]` weights; rows sum to 1. */
  weights: Float32Array;
}

type Spec = { dtype: Expected; shape: (c: ModelCounts) => number[] };
const F32 = 'F32';
// Format version 2 stores these as F16 (docs/model-format.md, "Precision"); version 1 as F32.
const FLOAT = 'float';
const TENSORS: Record<string, Spec> = {
  'template.vertices': { dtype: F32, shape: (c) => [c.V, 3] },
  'mesh.faces': { dtype: 'U32', shape: (c) => [c.F, 4] },
  'mesh.uvs': { dtype: F32, shape: (c) => [c.NUV, 2] },
  'mesh.faceUvs': { dtype: 'U32', shape: (c) => [c.F, 4] },
  'mesh.mirror': { dtype: 'U32', shape: (c) => [c.V] },
  'skin.indices': { dtype: 'U16', shape: (c) => [c.V, 8] },
  'skin.weights': { dtype: F32, shape: (c) => [c.V, 8] },
  'skeleton.parents': { dtype: 'I32', shape: (c) => [c.J] },
  'skeleton.restRotations': { dtype: F32, shape: (c) => [c.J, 3] },
  'skeleton.restOffsets': { dtype: F32, shape: (c) => [c.J, 3] },
  'attributes.joint': { dtype: 'I32', shape: (c) => [c.A] },
  // Format version 2: a bone length moves one or more joints (CSR entries; docs/model-format.md).
  'attributes.lengthStart': { dtype: 'U32', shape: (c) => [c.A + 1] },
  'attributes.lengthJoints': { dtype: 'I32', shape: (c) => [c.Le] },
  'attributes.lengthDirections': { dtype: F32, shape: (c) => [c.Le, 3] },
  'skeleton.basis': { dtype: F32, shape: (c) => [c.K, c.A] },
  'shape.basis': { dtype: FLOAT, shape: (c) => [c.S, c.V, 3] },
  'expression.vertexIndices': { dtype: 'U32', shape: (c) => [c.Ve] },
  'expression.basis': { dtype: FLOAT, shape: (c) => [c.E, c.Ve, 3] },
};

/**
 * A loaded, validated ATLAS-format body model: `model.json` plus typed views of every tensor.
 * Construct with {@link AtlasModel.fromFiles} (or `loadModel`), which checks every count, shape,
 * dtype, index range and float, so a corrupt model fails at load with the file and field named.
 */
export class AtlasModel {
  /** The checked `model.json`. */
  readonly meta: ModelMeta;
  /** Counts the tensors were checked against. */
  readonly counts: ModelCounts;
  private readonly values = new Map<string, TensorValues>();
  private readonly others: Map<string, ArrayBuffer>;

  private constructor(meta: ModelMeta, counts: ModelCounts, others: Map<string, ArrayBuffer>) {
    this.meta = meta;
    this.counts = counts;
    this.others = others;
  }

  /**
   * Validates `meta`'s tensors in the given files and builds the model.
   * @param files every file `meta.files` lists, by name, as bytes: `.safetensors` files are parsed and
   *   checked, the others (ONNX graphs) are kept as they are for {@link AtlasModel.file}
   * @param skipped ONNX graphs deliberately not loaded (`loadModel`'s `graphs: false`)
   */
  static fromFiles(
    meta: ModelMeta,
    files: Map<string, ArrayBuffer>,
    skipped: ReadonlySet<string> = new Set(),
  ): AtlasModel {
    return AtlasModel.build(meta, files, skipped, new Map());
  }

  /**
   * The mean body of a model from its core file alone, to draw while the rest streams in: everything
   * `model.safetensors` holds (template, mesh, skin, skeleton, attributes, keypoints), no surface
   * components or expressions (S = E = Ve = 0, empty bases that move nothing) and no learned parts.
   * Its `meta` is `meta` with those counts, `learned` all `null` and only the core files listed.
   * @param meta the full model's `model.json`
   * @param files the core file, `model.safetensors` (every tensor but the bases and the learned ones);
   *   tensors of files not given are left out
   * @throws ModelFormatError as {@link AtlasModel.fromFiles}
   */
  static core(meta: ModelMeta, files: Map<string, ArrayBuffer>): AtlasModel {
    const V = meta.mesh.vertices;
    const empty: Record<string, { dtype: TensorDtype; shape: number[] }> = {
      'shape.basis': { dtype: F32, shape: [0, V, 3] },
      'expression.vertexIndices': { dtype: 'U32', shape: [0] },
      'expression.basis': { dtype: F32, shape: [0, 0, 3] },
    };
    const tensors: ModelMeta['tensors'] = {};
    for (const [name, where] of Object.entries(meta.tensors)) {
      if (!(name in empty) && files.has(where.file)) tensors[name] = where;
    }
    const standIns = new Map<string, RawTensor>();
    for (const [name, t] of Object.entries(empty)) {
      tensors[name] = { file: '(none)', ...t };
      standIns.set(name, { ...t, bytes: new Uint8Array(0) });
    }
    const coreMeta: ModelMeta = {
      ...meta,
      shapeComponents: 0,
      expressions: [],
      learned: { poseCorrectives: null, posePrior: null, handPoseSpace: null, jointLimits: null },
      tensors,
      files: Object.fromEntries(Object.entries(meta.files).filter(([name]) => files.has(name))),
    };
    return AtlasModel.build(coreMeta, files, new Set(), standIns);
  }

  private static build(
    meta: ModelMeta,
    files: Map<string, ArrayBuffer>,
    skipped: ReadonlySet<string>,
    standIns: ReadonlyMap<string, RawTensor>,
  ): AtlasModel {
    const parsed = new Map<string, Map<string, RawTensor>>();
    const others = new Map<string, ArrayBuffer>();
    for (const [name, info] of Object.entries(meta.files)) {
      if (skipped.has(name) && !name.endsWith('.safetensors')) continue;
      const bytes = files.get(name);
      if (!bytes) throw new ModelFormatError(name, '(file)', 'is missing');
      if (bytes.byteLength !== info.bytes) {
        throw new ModelFormatError(
          name,
          '(file)',
          `is ${bytes.byteLength} bytes, model.json says ${info.bytes} (truncated or replaced?)`,
        );
      }
      if (name.endsWith('.safetensors')) parsed.set(name, parseSafetensors(name, bytes));
      else others.set(name, bytes);
    }
    const raw = (name: string): RawTensor => {
      const where = meta.tensors[name];
      if (!where) throw new ModelFormatError('model.json', `tensors.${name}`, 'is missing');
      const t = parsed.get(where.file)?.get(name) ?? standIns.get(name);
      if (!t) throw new ModelFormatError(where.file, name, 'is missing from the file');
      if (t.dtype !== where.dtype || t.shape.join(',') !== where.shape.join(',')) {
        throw new ModelFormatError(
          where.file,
          name,
          `is ${t.dtype}[${t.shape}] but model.json says ${where.dtype}[${where.shape}]`,
        );
      }
      return t;
    };
    const counts: ModelCounts = {
      V: meta.mesh.vertices,
      F: meta.mesh.faces,
      NUV: meta.mesh.uvs,
      J: meta.joints.length,
      A: meta.skeletalAttributes.length,
      S: meta.shapeComponents,
      K: meta.skeletonComponents,
      E: meta.expressions.length,
      Ve: raw('expression.vertexIndices').shape[0] ?? 0,
      Le: raw('attributes.lengthJoints').shape[0] ?? 0,
    };
    const model = new AtlasModel(meta, counts, others);
    const validator = new ModelValidator(meta, counts, model.values);
    for (const [name, spec] of Object.entries(TENSORS))
      validator.check(name, raw(name), spec.dtype, spec.shape(counts));
    for (const [set, k] of Object.entries(meta.keypoints)) {
      const indptr = validator.check(`keypoints.${set}.indptr`, raw(`keypoints.${set}.indptr`), 'I32', [k.count + 1]);
      const nnz = indptr[k.count];
      validator.check(`keypoints.${set}.indices`, raw(`keypoints.${set}.indices`), 'I32', [nnz]);
      validator.check(`keypoints.${set}.weights`, raw(`keypoints.${set}.weights`), 'F32', [nnz]);
    }
    validator.checkRanges();
    validator.checkLearned(raw);
    validator.checkValues();
    validator.checkUnlisted(parsed);
    return model;
  }

  /** The bytes of a listed file that is not safetensors (an ONNX graph of the learned parts). */
  file(name: string): ArrayBuffer {
    const bytes = this.others.get(name);
    if (!bytes) {
      const listed = name in this.meta.files;
      throw new Error(
        `AtlasModel: ${listed ? `${name} was not loaded (loadModel with graphs: false)` : `no file ${name}`}`,
      );
    }
    return bytes;
  }

  /** A tensor's values, typed by its dtype (F16 widened to F32). */
  tensor(name: string): TensorValues {
    const v = this.values.get(name);
    if (!v) throw new Error(`AtlasModel: no tensor ${name}`);
    return v;
  }

  /** A float tensor. */
  f32(name: string): Float32Array {
    const v = this.tensor(name);
    if (!(v instanceof Float32Array)) throw new Error(`AtlasModel: ${name} is not a float tensor`);
    return v;
  }

  /** `[V,3]` template X̄. */
  get template(): Float32Array {
    return this.f32('template.vertices');
  }

  /** `[F,4]` quads. */
  get faces(): Uint32Array {
    return this.tensor('mesh.faces') as Uint32Array;
  }

  /** Keypoint set `name` (`body`, `leftHand`, `rightHand`, `face`). */
  keypointSet(name: string): KeypointSet {
    const k = this.meta.keypoints[name];
    if (!k) throw new Error(`AtlasModel: no keypoint set ${name}`);
    return {
      names: k.names,
      indptr: this.tensor(`keypoints.${name}.indptr`) as Int32Array,
      indices: this.tensor(`keypoints.${name}.indices`) as Int32Array,
      weights: this.f32(`keypoints.${name}.weights`),
    };
  }
}
