import {
  Box3,
  type BufferAttribute,
  BufferGeometry,
  type Material,
  Mesh,
  Sphere,
  type WebGPURenderer,
} from 'three/webgpu';
import { BodyEvaluator } from '../gpu/BodyEvaluator';
import type { BodyModelGpu } from '../gpu/BodyModelGpu';
import { bindVertexBuffer } from '../gpu/bindVertexBuffer';
import type { LevelName } from '../model/lod';
import { createBodyGeometry } from './bodyGeometry';

/**
 * A body a page adds to its own three.js scene. The GPU evaluates it (blend shapes, subdivision,
 * skinning, normals) into the very buffers this mesh draws, just before it is drawn, and only
 * when something changed. Bodies of one model share its kernels and data ({@link BodyModelGpu}).
 */
export class BodyMesh extends Mesh<BufferGeometry, Material | Material[]> {
  /** Marks this object as a body for code that walks a scene. */
  readonly isBodyMesh = true;
  private readonly model: BodyModelGpu;
  private readonly renderer: WebGPURenderer;
  private evaluator: BodyEvaluator;
  private externalOutputs: GPUBuffer | null = null;
  private readonly restBounds: Box3;

  /**
   * @param model the model on the renderer's device
   * @param renderer the `WebGPURenderer` that draws this mesh; it must use `model.device`
   * @param material one material, or one per model part in `source.parts` order (skin, eyes)
   * @param level the level of detail to start at
   */
  constructor(
    model: BodyModelGpu,
    renderer: WebGPURenderer,
    material: Material | Material[],
    level: LevelName = 'base',
  ) {
    super(new BufferGeometry(), material);
    this.model = model;
    this.renderer = renderer;
    this.restBounds = new Box3().setFromArray(model.source.template);
    this.evaluator = this.createEvaluator(level);
    this.name = 'body';
    // The posed vertices exist only on the GPU, so three.js cannot cull them against a true bound.
    this.frustumCulled = false;
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.evaluator.levelName;
  }

  /** Vertex count of the level drawn (its subdivided mesh, before the split at texture seams). */
  get vertexCount(): number {
    return this.model.level(this.level).level.mesh.vertexCount;
  }

  /**
   * Switches the level of detail. The new level starts from zero inputs (the template, identity
   * transforms): set them again, as `GpuBodyBackend.setLevel` does from the body's parameters.
   */
  setLevel(level: LevelName): void {
    if (level === this.level) return;
    const old = this.geometry;
    this.evaluator.destroy();
    this.evaluator = this.createEvaluator(level);
    // Disposing the geometry releases the drawn buffers three.js took over.
    old.dispose();
  }

  /** Sets surface coefficients β^s `[N_s]`. */
  setSurface(coefficients: Float32Array): void {
    this.evaluator.setSurface(coefficients);
  }

  /** Sets expression coefficients β^f `[N_f]`. */
  setExpressions(coefficients: Float32Array): void {
    this.evaluator.setExpressions(coefficients);
  }

  /** Sets skinning transforms G `[J,4,4]` column-major. */
  setSkinTransforms(transforms: Float32Array): void {
    this.evaluator.setSkinTransforms(transforms);
  }

  /** Sets the pose correctives' MLP outputs h `[G,C]` (ignored where the model has none). */
  setCorrectiveOutputs(h: Float32Array): void {
    this.evaluator.setCorrectiveOutputs(h);
  }

  /**
   * Binds a GPU buffer that something else writes h into (onnxruntime-web's WebGPU EP,
   * `OrtGpuCorrectiveMlp.output`) as the correctives' input, on this level and every later one; null
   * goes back to {@link BodyMesh.setCorrectiveOutputs}. Call {@link BodyMesh.correctiveOutputsWritten}
   * after each write into it.
   */
  bindCorrectiveOutputBuffer(buffer: GPUBuffer | null): void {
    this.externalOutputs = buffer;
    this.evaluator.bindCorrectiveOutputBuffer(buffer);
  }

  /** The buffer bound by {@link BodyMesh.bindCorrectiveOutputBuffer} holds new h: rerun the correctives. */
  correctiveOutputsWritten(): void {
    this.evaluator.correctiveOutputsWritten();
  }

  /**
   * Sets the bounds used to frame the body; the GPU holds the vertices, so the caller (which knows
   * the posed joints) provides them. They start as the template's rest-pose bounds.
   */
  setBounds(box: Box3): void {
    this.geometry.boundingBox = box.clone();
    this.geometry.boundingSphere = box.getBoundingSphere(new Sphere());
  }

  /** The stages the last {@link BodyMesh.submit} that had work recorded (`BodyEvaluator.lastStages`). */
  get lastStages(): readonly string[] {
    return this.evaluator.lastStages;
  }

  /**
   * Records and submits the stages downstream of what was set since the last submit, if any.
   * @returns whether there was anything to submit
   */
  submit(): boolean {
    // An idle frame makes no encoder at all.
    if (!this.evaluator.dirty) return false;
    const device = this.model.device;
    const encoder = device.createCommandEncoder({ label: 'body' });
    this.evaluator.encode(encoder);
    device.queue.submit([encoder.finish()]);
    return true;
  }

  /**
   * three.js hook: the evaluation is submitted before the draw that reads it. A {@link Body} replaces
   * it with its own update, which pushes parameter changes first.
   */
  override onBeforeRender(): void {
    this.submit();
  }

  /** Frees this body's GPU buffers and geometry. */
  override dispose(): void {
    this.evaluator.destroy();
    this.geometry.dispose();
    super.dispose();
  }

  private createEvaluator(level: LevelName): BodyEvaluator {
    const evaluator = new BodyEvaluator(this.model, level);
    if (this.externalOutputs) evaluator.bindCorrectiveOutputBuffer(this.externalOutputs);
    const geometry = createBodyGeometry(this.model.level(level).level, level, this.model.source.parts);
    // The CPU arrays only size the attributes; their contents are never uploaded.
    const position = geometry.getAttribute('position') as BufferAttribute;
    const normal = geometry.getAttribute('normal') as BufferAttribute;
    bindVertexBuffer(this.renderer, position, evaluator.positions);
    bindVertexBuffer(this.renderer, normal, evaluator.normals);
    const box = this.geometry.boundingBox ?? this.restBounds;
    geometry.boundingBox = box.clone();
    geometry.boundingSphere = box.getBoundingSphere(new Sphere());
    this.geometry = geometry;
    return evaluator;
  }
}
