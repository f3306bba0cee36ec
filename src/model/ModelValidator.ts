import type { ModelMeta } from './modelMeta';
import { ModelFormatError, type RawTensor, type TensorDtype, tensorValues } from './safetensors';

/** A tensor's expected element type: one dtype, or `float` for F32 or F16 (widened to F32 at load). */
export type Expected = TensorDtype | 'float';

/** Typed values of a checked tensor. */
export type TensorValues = ReturnType<typeof tensorValues>;

/** Counts every tensor shape is checked against (`docs/model-format.md`, "Conventions"). */
export interface ModelCounts {
  /** Template vertices. */
  V: number;
  /** Quads. */
  F: number;
  /** Texture coordinates. */
  NUV: number;
  /** Joints. */
  J: number;
  /** Skeletal attributes. */
  A: number;
  /** Surface components. */
  S: number;
  /** Skeleton components. */
  K: number;
  /** Expressions. */
  E: number;
  /** Vertices the expressions move. */
  Ve: number;
  /** Bone-length entries (`attributes.lengthStart[A]`, the length of `attributes.lengthJoints`). */
  Le: number;
}

const F32 = 'F32';
const FLOAT = 'float';

/**
 * Bounds no sound model comes near (metres; radians; per unit coefficient), so that a finite but absurd
 * value (a vertex at 3e38 m) fails at load, naming its tensor, instead of drawing nothing. The shipped
 * model's largest values are in the comments (`tools/atlas_build` output, format version 2).
 */
const BOUNDS: Record<string, number> = {
  // 0.878 m
  'template.vertices': 10,
  // 0.291 m
  'skeleton.restOffsets': 10,
  // 3.095 rad
  'skeleton.restRotations': 2 * Math.PI,
  // 0.088 (log2 or m per σ)
  'skeleton.basis': 10,
  // 0.019 m per σ
  'shape.basis': 1,
  // 0.034 m at weight 1
  'expression.basis': 1,
  // 0.0012 m per unit output
  'poseCorrectives.P': 1,
};

/** Skin and keypoint weights: each row sums to 1 within this (shipped: 5.1e-8). */
const WEIGHT_SUM_TOLERANCE = 1e-4;

/**
 * The checks {@link AtlasModel} makes at load: dtypes, shapes, finite values, index ranges,
 * cross-references with `model.json`, and plausible values. Every failure is a
 * {@link ModelFormatError} naming the file and the tensor.
 */
export class ModelValidator {
  private readonly meta: ModelMeta;
  private readonly counts: ModelCounts;
  private readonly values: Map<string, TensorValues>;

  /**
   * @param meta the checked `model.json`
   * @param counts the counts every shape is checked against
   * @param values where checked tensors' values go (the model's own map)
   */
  constructor(meta: ModelMeta, counts: ModelCounts, values: Map<string, TensorValues>) {
    this.meta = meta;
    this.counts = counts;
    this.values = values;
  }

  private get(name: string): TensorValues {
    const v = this.values.get(name);
    if (!v) throw new ModelFormatError('model.json', `tensors.${name}`, 'was not checked before use');
    return v;
  }

  private fileOf(name: string): string {
    return this.meta.tensors[name]?.file ?? '?';
  }

  /**
   * Checks a tensor's dtype, shape and (for floats) finiteness, and keeps its values.
   * @returns its values, typed by its dtype (F16 widened to F32)
   */
  check(name: string, t: RawTensor, dtype: Expected, shape: number[]): ReturnType<typeof tensorValues> {
    const file = this.meta.tensors[name]?.file ?? '?';
    const ok = dtype === 'float' ? t.dtype === 'F32' || t.dtype === 'F16' : t.dtype === dtype;
    if (!ok)
      throw new ModelFormatError(file, name, `dtype ${t.dtype}, expected ${dtype === 'float' ? 'F32 or F16' : dtype}`);
    if (t.shape.join(',') !== shape.join(',')) {
      throw new ModelFormatError(file, name, `shape [${t.shape}], expected [${shape}] from the counts in model.json`);
    }
    const values = tensorValues(file, name, t);
    if (values instanceof Float32Array) {
      for (let i = 0; i < values.length; i++) {
        if (!Number.isFinite(values[i])) throw new ModelFormatError(file, name, `element ${i} is ${values[i]}`);
      }
    }
    this.values.set(name, values);
    return values;
  }

  private below(name: string, limit: number, from = 0): void {
    const v = this.get(name);
    for (let i = 0; i < v.length; i++) {
      if (v[i] < from || v[i] >= limit) {
        throw new ModelFormatError(
          this.meta.tensors[name]?.file ?? '?',
          name,
          `element ${i} = ${v[i]} is outside [${from}, ${limit})`,
        );
      }
    }
  }

  /** A `[G+1]` start table: 0 first, non-decreasing, `total` last. */
  private monotone(name: string, total: number): void {
    const v = this.get(name);
    for (let i = 0; i + 1 < v.length; i++) {
      if (v[0] !== 0 || v[i + 1] < v[i] || v[v.length - 1] !== total) {
        const file = this.meta.tensors[name]?.file ?? '?';
        throw new ModelFormatError(file, name, `must rise from 0 to ${total} (entry ${i + 1} = ${v[i + 1]})`);
      }
    }
  }

  /** Shapes, dtypes, finite values and index ranges of the learned parts present in `model.json`. */
  checkLearned(raw: (name: string) => RawTensor): void {
    const { V, J } = this.counts;
    const { poseCorrectives: pc, jointLimits: jl, handPoseSpace: hp } = this.meta.learned;
    if (pc) {
      const { groups: G, hiddenWidth: H, outputWidth: C, neighbourEntries: N, vertexEntries: E } = pc;
      const specs: [string, Expected, number[]][] = [
        ['groupJointStart', 'U32', [G + 1]],
        ['groupJoints', 'U32', [N]],
        ['w1', F32, [H * 6 * N]],
        ['b1', F32, [G, H]],
        ['w2', F32, [G, C, H]],
        ['b2', F32, [G, C]],
        ['groupVertexStart', 'U32', [G + 1]],
        ['groupVertices', 'U32', [E]],
        ['P', FLOAT, [E, 3, C]],
      ];
      for (const [n, dtype, shape] of specs)
        this.check(`poseCorrectives.${n}`, raw(`poseCorrectives.${n}`), dtype, shape);
      this.below('poseCorrectives.groupJoints', J);
      this.below('poseCorrectives.groupVertices', V);
      this.monotone('poseCorrectives.groupJointStart', N);
      this.monotone('poseCorrectives.groupVertexStart', E);
      const start = this.get('poseCorrectives.groupJointStart');
      const gj = this.get('poseCorrectives.groupJoints');
      pc.joints.forEach((j, g) => {
        if (start[g + 1] === start[g] || gj[start[g]] !== j) {
          const file = this.meta.tensors['poseCorrectives.groupJoints']?.file ?? '?';
          throw new ModelFormatError(file, 'poseCorrectives.groupJoints', `group ${g} must start with joint ${j}`);
        }
      });
    }
    if (jl) {
      const lower = this.check(jl.lower, raw(jl.lower), F32, [J, 3]);
      const upper = this.check(jl.upper, raw(jl.upper), F32, [J, 3]);
      for (let i = 0; i < lower.length; i++) {
        if (!(lower[i] <= upper[i])) {
          const file = this.meta.tensors[jl.lower]?.file ?? '?';
          throw new ModelFormatError(file, jl.lower, `element ${i} = ${lower[i]} is above the upper limit ${upper[i]}`);
        }
      }
    }
    if (hp) {
      const n = 6 * hp.joints.length;
      this.check('handPose.mean', raw('handPose.mean'), F32, [n]);
      this.check('handPose.components', raw('handPose.components'), F32, [hp.components, n]);
      this.check('handPose.std', raw('handPose.std'), F32, [hp.components]);
    }
  }

  /** The length entries' CSR: rising from 0 to Le, none for a scale, some for a length, joints in 1..J. */
  private checkLengthEntries(): void {
    const { A, J, Le } = this.counts;
    this.monotone('attributes.lengthStart', Le);
    const start = this.get('attributes.lengthStart');
    if (A === 0 && (start[0] !== 0 || Le !== 0)) {
      throw new ModelFormatError('model.safetensors', 'attributes.lengthStart', 'must be [0] without attributes');
    }
    // The root's offset is in world space, not a parent's frame: no entry moves it.
    this.below('attributes.lengthJoints', J, 1);
    this.meta.skeletalAttributes.forEach((a, i) => {
      const entries = start[i + 1] - start[i];
      if ((a.kind === 'scale') !== (entries === 0)) {
        const what = a.kind === 'scale' ? `a scale with ${entries} length entries` : 'a bone length without entries';
        throw new ModelFormatError(
          'model.safetensors',
          'attributes.lengthStart',
          `attribute ${i} (${a.name}) is ${what}`,
        );
      }
    });
  }

  /** Index ranges and cross-references of the core tensors against `model.json`. */
  checkRanges(): void {
    const { V, J, NUV } = this.counts;
    const below = (name: string, limit: number) => this.below(name, limit);
    below('mesh.faces', V);
    below('mesh.faceUvs', NUV);
    below('mesh.mirror', V);
    below('skin.indices', J);
    below('attributes.joint', J);
    below('expression.vertexIndices', V);
    const parents = this.get('skeleton.parents');
    this.meta.joints.forEach((j, i) => {
      if (parents[i] !== j.parent) {
        throw new ModelFormatError(
          'model.safetensors',
          'skeleton.parents',
          `joint ${i} has parent ${parents[i]}, model.json says ${j.parent}`,
        );
      }
    });
    const attrJoint = this.get('attributes.joint');
    this.meta.skeletalAttributes.forEach((a, i) => {
      if (attrJoint[i] !== a.joint)
        throw new ModelFormatError('model.safetensors', 'attributes.joint', `attribute ${i} disagrees with model.json`);
    });
    this.checkLengthEntries();
    for (const set of Object.keys(this.meta.keypoints)) {
      below(`keypoints.${set}.indices`, J + V);
      const indptr = this.get(`keypoints.${set}.indptr`);
      for (let r = 0; r + 1 < indptr.length; r++) {
        if (indptr[r + 1] < indptr[r] || indptr[0] !== 0) {
          throw new ModelFormatError(
            'model.safetensors',
            `keypoints.${set}.indptr`,
            `row ${r} is not monotonic from 0`,
          );
        }
      }
    }
  }

  /**
   * Plausible values: coordinates and bases inside {@link BOUNDS}, skin and keypoint weights in [0, 1]
   * with rows summing to 1, a mirror map that is its own inverse, length directions no longer than the
   * length, positive hand-pose deviations, joint limits within ±2π.
   */
  checkValues(): void {
    for (const [name, bound] of Object.entries(BOUNDS)) {
      if (this.values.has(name)) this.bounded(name, bound);
    }
    this.rowsSumToOne('skin.weights', 8);
    for (const set of Object.keys(this.meta.keypoints)) this.csrRowsSumToOne(set);
    const mirror = this.get('mesh.mirror');
    for (let i = 0; i < mirror.length; i++) {
      if (mirror[mirror[i]] !== i) {
        throw new ModelFormatError(
          this.fileOf('mesh.mirror'),
          'mesh.mirror',
          `vertex ${i} mirrors to ${mirror[i]}, which mirrors to ${mirror[mirror[i]]}, not back`,
        );
      }
    }
    const directions = this.get('attributes.lengthDirections');
    for (let e = 0; e < directions.length / 3; e++) {
      const n = Math.hypot(directions[e * 3], directions[e * 3 + 1], directions[e * 3 + 2]);
      if (n > 1 + 1e-4) {
        throw new ModelFormatError(
          this.fileOf('attributes.lengthDirections'),
          'attributes.lengthDirections',
          `entry ${e} has norm ${n}: a joint cannot move further than the bone length`,
        );
      }
    }
    const jl = this.meta.learned.jointLimits;
    if (jl) for (const name of [jl.lower, jl.upper]) this.bounded(name, 2 * Math.PI);
    if (this.meta.learned.handPoseSpace) {
      const std = this.get('handPose.std');
      for (let i = 0; i < std.length; i++) {
        if (!(std[i] > 0)) {
          throw new ModelFormatError(
            this.fileOf('handPose.std'),
            'handPose.std',
            `element ${i} = ${std[i]} is not > 0`,
          );
        }
      }
    }
  }

  /**
   * Every tensor a file holds is listed in `model.json` and read by this loader: an extra tensor is a
   * builder's mistake or data from another model, and a listed one nobody reads is unchecked data.
   * @param parsed every parsed safetensors file's tensors, by file name
   */
  checkUnlisted(parsed: ReadonlyMap<string, ReadonlyMap<string, RawTensor>>): void {
    for (const [file, tensors] of parsed) {
      for (const name of tensors.keys()) {
        if (this.meta.tensors[name]?.file !== file) {
          throw new ModelFormatError(file, name, 'is not listed for this file in model.json');
        }
      }
    }
    for (const [name, where] of Object.entries(this.meta.tensors)) {
      if (parsed.has(where.file) && !this.values.has(name)) {
        throw new ModelFormatError('model.json', `tensors.${name}`, 'is not a tensor this loader reads');
      }
    }
  }

  private bounded(name: string, bound: number): void {
    const v = this.get(name);
    for (let i = 0; i < v.length; i++) {
      if (!(Math.abs(v[i]) <= bound)) {
        throw new ModelFormatError(this.fileOf(name), name, `element ${i} = ${v[i]} is beyond ±${bound}`);
      }
    }
  }

  private rowsSumToOne(name: string, width: number): void {
    const w = this.get(name);
    for (let r = 0; r < w.length / width; r++) {
      let sum = 0;
      for (let k = 0; k < width; k++) {
        const x = w[r * width + k];
        if (!(x >= 0 && x <= 1)) {
          throw new ModelFormatError(this.fileOf(name), name, `row ${r} has weight ${x}, outside [0, 1]`);
        }
        sum += x;
      }
      if (!(Math.abs(sum - 1) <= WEIGHT_SUM_TOLERANCE)) {
        throw new ModelFormatError(this.fileOf(name), name, `row ${r} sums to ${sum}, not 1`);
      }
    }
  }

  private csrRowsSumToOne(set: string): void {
    const name = `keypoints.${set}.weights`;
    const indptr = this.get(`keypoints.${set}.indptr`);
    const w = this.get(name);
    for (let r = 0; r + 1 < indptr.length; r++) {
      let sum = 0;
      for (let k = indptr[r]; k < indptr[r + 1]; k++) {
        if (!(w[k] >= 0 && w[k] <= 1)) {
          throw new ModelFormatError(this.fileOf(name), name, `keypoint ${r} has weight ${w[k]}, outside [0, 1]`);
        }
        sum += w[k];
      }
      if (!(Math.abs(sum - 1) <= WEIGHT_SUM_TOLERANCE)) {
        throw new ModelFormatError(this.fileOf(name), name, `keypoint ${r}'s weights sum to ${sum}, not 1`);
      }
    }
  }
}
