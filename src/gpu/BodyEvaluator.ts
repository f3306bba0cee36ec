import type { LevelName } from '../model/lod';
import type { BodyModelGpu, GpuDetailLevel } from './BodyModelGpu';
import type { NormalsBindings } from './NormalsPass';
import type { StageTimer } from './StageTimer';

/**
 * One body's evaluation on the GPU at one level of detail, as chained stages (paper eq. 1–2):
 *
 *   surfaced  = X̄ + Σ β^s_n S_n             (surface; on a surface change)
 *   expressed = surfaced + Σ β^f_n F_n        (expressions; on an expression change)
 *   corrected = expressed + Σ_j P_j h_j(θ)    (pose correctives, where the model has them; h uploaded
 *                                              from a CPU MLP stage or written on the GPU by
 *                                              onnxruntime-web; after either or a pose change)
 *   rest_l    = stencil_l × rest_{l−1}        (subdivision to the level; after any of these)
 *   skinned   = LBS(rest_L, G)                 (skinning; on pose change)
 *   drawn     = positions and normals per render vertex (after skinning)
 *
 * Only stages downstream of a change are recorded, and nothing is read back: `positions` and
 * `normals` are the vertex buffers three.js draws.
 */
export class BodyEvaluator {
  /** The shared model data and kernels. */
  readonly model: BodyModelGpu;
  /** The level evaluated. */
  readonly levelName: LevelName;
  /** `[R,3]` f32 drawn positions, `VERTEX | STORAGE`. */
  readonly positions: GPUBuffer;
  /** `[R,3]` f32 drawn unit normals, `VERTEX | STORAGE`. */
  readonly normals: GPUBuffer;
  private readonly levels: GpuDetailLevel[];
  private readonly surfaceCoefficients: GPUBuffer;
  private readonly expressionCoefficients: GPUBuffer | null;
  private readonly transforms: GPUBuffer;
  private readonly surfaced: GPUBuffer;
  private readonly expressed: GPUBuffer;
  /** `[V,3]` X̃ with correctives; the same buffer as `expressed` where the model has none. */
  private readonly corrected: GPUBuffer;
  private readonly correctiveOutputs: GPUBuffer | null;
  /** An external h buffer bound instead of {@link BodyEvaluator.correctiveOutputs}, if any. */
  private externalOutputs: GPUBuffer | null = null;
  private readonly levelRest: GPUBuffer[];
  private readonly skinned: GPUBuffer;
  private readonly owned: GPUBuffer[];
  private readonly bindings: {
    surface: [GPUBindGroup, GPUBindGroup];
    expressions: [GPUBindGroup, GPUBindGroup] | null;
    subdivide: [GPUBindGroup, GPUBindGroup][];
    correctives: [GPUBindGroup, GPUBindGroup] | null;
    skin: [GPUBindGroup, GPUBindGroup];
    normals: NormalsBindings;
  };
  private recorded: string[] = [];
  private surfaceDirty = true;
  private expressionDirty = true;
  private poseDirty = true;
  private correctiveDirty = true;

  /**
   * Allocates a body's buffers. Its surface, expression and pose start at zero/identity until set.
   * @param model the model on this device
   * @param levelName the level of detail to evaluate and draw
   * @param vertexUsage usages added to the drawn buffers (e.g. `COPY_SRC` for tests)
   */
  constructor(model: BodyModelGpu, levelName: LevelName, vertexUsage: GPUBufferUsageFlags = 0) {
    this.model = model;
    this.levelName = levelName;
    const d = model.device;
    const names = ['base', 'high', 'ultra'] as const;
    this.levels = names.slice(0, names.indexOf(levelName) + 1).map((n) => model.level(n));
    const top = this.levels[this.levels.length - 1];
    const storage = GPUBufferUsage.STORAGE;
    const buffer = (label: string, floats: number, usage: GPUBufferUsageFlags) =>
      d.createBuffer({ label: `body/${label}`, size: Math.max(16, floats * 4), usage });
    const V = model.vertexCount;
    const J = model.source.jointCount;
    this.surfaceCoefficients = buffer(
      'surfaceCoefficients',
      model.surface.coefficientSlots,
      storage | GPUBufferUsage.COPY_DST,
    );
    this.expressionCoefficients = model.expressions
      ? buffer('expressionCoefficients', model.expressions.coefficientSlots, storage | GPUBufferUsage.COPY_DST)
      : null;
    this.transforms = buffer('transforms', J * 16, storage | GPUBufferUsage.COPY_DST);
    const identityTransforms = new Float32Array(J * 16);
    for (let j = 0; j < J; j++) identityTransforms.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], j * 16);
    d.queue.writeBuffer(this.transforms, 0, identityTransforms);
    const copy = GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    this.surfaced = buffer('surfaced', V * 3, storage | copy);
    this.expressed = buffer('expressed', V * 3, storage | copy);
    const corr = model.correctives;
    this.corrected = corr ? buffer('corrected', V * 3, storage | copy) : this.expressed;
    this.correctiveOutputs = corr
      ? buffer('correctiveOutputs', corr.groupCount * corr.paddedWidth, storage | GPUBufferUsage.COPY_DST)
      : null;
    this.levelRest = this.levels
      .slice(1)
      .map((l) => buffer(`rest-${l.level.name}`, l.level.mesh.vertexCount * 3, storage));
    const rest = this.levelRest.length ? this.levelRest[this.levelRest.length - 1] : this.corrected;
    this.skinned = buffer('skinned', top.level.mesh.vertexCount * 3, storage);
    const drawn = storage | GPUBufferUsage.VERTEX | vertexUsage;
    this.positions = buffer('positions', top.topology.renderCount * 3, drawn);
    this.normals = buffer('normals', top.topology.renderCount * 3, drawn);
    this.owned = [
      this.surfaceCoefficients,
      ...(this.expressionCoefficients ? [this.expressionCoefficients] : []),
      this.transforms,
      this.surfaced,
      this.expressed,
      ...(corr && this.correctiveOutputs ? [this.corrected, this.correctiveOutputs] : []),
      ...this.levelRest,
      this.skinned,
    ];
    const chain = [this.corrected, ...this.levelRest];
    this.bindings = {
      surface: model.blend.bindBuffers(this.surfaceCoefficients, this.surfaced),
      expressions: this.expressionCoefficients
        ? model.blend.bindBuffers(this.expressionCoefficients, this.expressed)
        : null,
      subdivide: this.levelRest.map((fine, i) => model.subdivide.bindBuffers(chain[i], fine)),
      correctives:
        corr && this.correctiveOutputs
          ? corr.bindBuffers(this.correctiveOutputs, this.expressed, this.corrected)
          : null,
      skin: model.skin.bindBuffers(rest, this.transforms, this.skinned),
      normals: model.normals.bindBuffers(top.topology, this.skinned, this.positions, this.normals),
    };
  }

  /** Render vertex count R of the drawn buffers. */
  get renderCount(): number {
    return this.levels[this.levels.length - 1].topology.renderCount;
  }

  /**
   * The stages the last {@link BodyEvaluator.encode} recorded, in order, by the labels its passes
   * carry (and a {@link StageTimer} reports): `surface`, `expressions`, `correctives`,
   * `subdivide-<level>`, `skin`, `normals`; e.g. `['skin', 'normals']` after a pose-only change of a
   * model without correctives. Empty where that call had nothing to record.
   */
  get lastStages(): readonly string[] {
    return this.recorded;
  }

  /** Whether {@link BodyEvaluator.encode} has work to record. */
  get dirty(): boolean {
    return this.surfaceDirty || this.expressionDirty || this.poseDirty || this.correctiveDirty;
  }

  /**
   * Sets the pose correctives' MLP outputs h `[G,C]` for the current pose (`CorrectiveMlp.outputs`);
   * ignored where the model has no correctives. Goes to this body's own buffer, which is read unless
   * an external one is bound ({@link BodyEvaluator.bindCorrectiveOutputBuffer}).
   */
  setCorrectiveOutputs(h: Float32Array): void {
    const corr = this.model.correctives;
    if (!corr || !this.correctiveOutputs) return;
    this.write(this.correctiveOutputs, corr.padOutputs(h), corr.groupCount * corr.paddedWidth, 'corrective output');
    this.correctiveDirty = true;
  }

  /**
   * Reads the correctives' h from `buffer` (`[G,C4]` f32 with `STORAGE`, e.g. `OrtGpuCorrectiveMlp.output`)
   * instead of this body's own upload buffer, until called with `null`. The buffer stays its owner's;
   * after each write into it call {@link BodyEvaluator.correctiveOutputsWritten}. Ignored where the model
   * has no correctives.
   * @throws Error where `buffer` is too small for `[G,C4]`
   */
  bindCorrectiveOutputBuffer(buffer: GPUBuffer | null): void {
    const corr = this.model.correctives;
    if (!corr || !this.correctiveOutputs || buffer === this.externalOutputs) return;
    this.bindings.correctives = corr.bindBuffers(buffer ?? this.correctiveOutputs, this.expressed, this.corrected);
    this.externalOutputs = buffer;
    this.correctiveDirty = true;
  }

  /** Marks the external h buffer as rewritten, so that the next encode reruns the correctives. */
  correctiveOutputsWritten(): void {
    if (this.externalOutputs) this.correctiveDirty = true;
  }

  /** Sets surface coefficients β^s `[N_s]` (shorter arrays leave the rest at zero). */
  setSurface(coefficients: Float32Array): void {
    this.write(this.surfaceCoefficients, coefficients, this.model.surface.componentCount, 'surface');
    this.surfaceDirty = true;
  }

  /** Sets expression coefficients β^f `[N_f]`. */
  setExpressions(coefficients: Float32Array): void {
    if (!this.expressionCoefficients || !this.model.expressions) {
      if (coefficients.some((c) => c !== 0)) throw new Error('BodyEvaluator: this model has no expressions');
      return;
    }
    this.write(this.expressionCoefficients, coefficients, this.model.expressions.componentCount, 'expression');
    this.expressionDirty = true;
  }

  /** Sets skinning transforms G `[J,4,4]` column-major, from the kinematics module. */
  setSkinTransforms(transforms: Float32Array): void {
    const J = this.model.source.jointCount;
    if (transforms.length !== J * 16)
      throw new Error(`BodyEvaluator: expected ${J * 16} transform floats, got ${transforms.length}`);
    this.model.device.queue.writeBuffer(this.transforms, 0, transforms as Float32Array<ArrayBuffer>);
    this.poseDirty = true;
  }

  /**
   * Records the stages downstream of what changed since the last call, one compute pass each;
   * returns whether it recorded any.
   * @param timer where given, times every pass (benchmarks); call its `resolve` before `finish()`
   */
  encode(encoder: GPUCommandEncoder, timer?: StageTimer): boolean {
    this.recorded = [];
    if (!this.dirty) return false;
    const m = this.model;
    const bytes = m.vertexCount * 12;
    const stage = (label: string, record: (pass: GPUComputePassEncoder) => void) => {
      this.recorded.push(label);
      const pass = encoder.beginComputePass({ label: `body/${label}`, timestampWrites: timer?.writes(label) });
      record(pass);
      pass.end();
    };
    if (this.surfaceDirty) {
      encoder.copyBufferToBuffer(m.template, 0, this.surfaced, 0, bytes);
      stage('surface', (pass) => m.blend.encode(pass, m.surface, this.bindings.surface));
      this.expressionDirty = true;
    }
    if (this.expressionDirty) {
      encoder.copyBufferToBuffer(this.surfaced, 0, this.expressed, 0, bytes);
      const expressions = m.expressions;
      const io = this.bindings.expressions;
      if (expressions && io) stage('expressions', (pass) => m.blend.encode(pass, expressions, io));
    }
    const corr = m.correctives;
    const restDirty = this.expressionDirty || (corr !== null && this.correctiveDirty);
    const correctives = this.bindings.correctives;
    if (corr && correctives && restDirty) {
      encoder.copyBufferToBuffer(this.expressed, 0, this.corrected, 0, bytes);
      stage('correctives', (pass) => corr.encode(pass, correctives));
    }
    if (restDirty) {
      this.levels.slice(1).forEach((l, i) => {
        const stencil = l.stencil;
        if (stencil)
          stage(`subdivide-${l.level.name}`, (pass) => m.subdivide.encode(pass, stencil, this.bindings.subdivide[i]));
      });
    }
    const top = this.levels[this.levels.length - 1];
    stage('skin', (pass) => m.skin.encode(pass, top.influences, this.bindings.skin));
    stage('normals', (pass) => m.normals.encode(pass, top.topology, this.bindings.normals));
    this.surfaceDirty = false;
    this.expressionDirty = false;
    this.poseDirty = false;
    this.correctiveDirty = false;
    return true;
  }

  /** Frees this body's buffers, except `positions` and `normals` once three.js owns them. */
  destroy(includeDrawn = false): void {
    for (const b of this.owned) b.destroy();
    this.bindings.normals.faceNormals.destroy();
    if (includeDrawn) {
      this.positions.destroy();
      this.normals.destroy();
    }
  }

  private write(target: GPUBuffer, values: Float32Array, count: number, what: string): void {
    if (values.length > count)
      throw new Error(`BodyEvaluator: ${values.length} ${what} coefficients, the model has ${count}`);
    for (const v of values)
      if (!Number.isFinite(v)) throw new Error(`BodyEvaluator: ${what} coefficients contain NaN or infinity`);
    // writeBuffer copies at once, so a full-length array (the MLP outputs every pose) goes as it is;
    // a shorter one is padded with zeros over what an earlier call wrote.
    let data = values;
    if (values.length < count) {
      data = new Float32Array(count);
      data.set(values);
    }
    this.model.device.queue.writeBuffer(target, 0, data as Float32Array<ArrayBuffer>);
  }
}
