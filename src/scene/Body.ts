import { Box3, Group, type Material, type Object3DEventMap, type Vector3, type WebGPURenderer } from 'three/webgpu';
import type { BodyModelGpu } from '../gpu/BodyModelGpu';
import { BodyRig } from '../kinematics/BodyRig';
import type { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import { BodyParameters } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import { BodyMesh } from './BodyMesh';
import { CpuBodyMesh } from './CpuBodyMesh';
import { SkeletonOverlay } from './SkeletonOverlay';

/** Where a body is evaluated: WGSL passes on the GPU, or the wasm reference evaluator on the CPU. */
export type BodyBackend = 'webgpu' | 'cpu';

/** Events a {@link Body} dispatches (three.js `EventDispatcher`). */
export interface BodyEvents {
  /** A parameter change could not be evaluated; the body keeps its last good shape. */
  error: { error: unknown };
  /** The body was re-evaluated: joints and bounds are current. */
  evaluated: object;
}

/**
 * A parametric body a page adds to its own three.js scene: set parameters by name through
 * {@link Body.params} (surface, skeleton components, each skeletal attribute, expressions, pose per
 * joint), pick a level of detail, show the skeleton. Changes are evaluated once per frame, just before
 * the body is drawn, and only the stages they reach. Backed by a GPU {@link BodyMesh} (bodies of one
 * model share its kernels and buffers) or, where WebGPU is missing, by a {@link CpuBodyMesh}.
 */
export class Body extends Group<Object3DEventMap & BodyEvents> {
  /** The body's parameters by name; change them freely, the next frame shows them. */
  readonly params: BodyParameters;
  /** The skeleton overlay (hidden until {@link Body.showSkeleton}). */
  readonly skeleton: SkeletonOverlay;
  /** Where this body is evaluated. */
  readonly backend: BodyBackend;
  /** The model this body is an instance of. */
  readonly model: AtlasModel;
  private readonly mesh: BodyMesh | CpuBodyMesh;
  private readonly gpuRig: BodyRig | null;
  private readonly restMargin: { low: Vector3; high: Vector3 };
  private readonly seen = { surface: -1, expression: -1 };
  private readonly bounds = new Box3();
  private readonly scaleAttributes: boolean[];

  private constructor(
    model: AtlasModel,
    mesh: BodyMesh | CpuBodyMesh,
    gpuRig: BodyRig | null,
    restJoints: Float32Array,
  ) {
    super();
    this.name = 'body';
    this.model = model;
    this.params = new BodyParameters(model.meta);
    this.backend = gpuRig ? 'webgpu' : 'cpu';
    this.scaleAttributes = model.meta.skeletalAttributes.map((a) => a.kind === 'scale');
    this.mesh = mesh;
    this.gpuRig = gpuRig;
    this.add(mesh);
    this.skeleton = new SkeletonOverlay(model.tensor('skeleton.parents') as Int32Array, restJoints);
    this.skeleton.visible = false;
    this.add(this.skeleton);
    // How far the skin reaches beyond the joints at rest, to bound the posed body by its joints.
    const skin = new Box3().setFromArray(model.template);
    const joints = new Box3().setFromArray(restJoints);
    this.restMargin = { low: joints.min.clone().sub(skin.min), high: skin.max.clone().sub(joints.max) };
    // The GPU mesh's own onBeforeRender submits its compute work, and calls back first.
    if (mesh instanceof BodyMesh) mesh.beforeUpdate = () => this.update();
    else mesh.onBeforeRender = () => this.update();
    this.update();
  }

  /**
   * A body evaluated on the GPU.
   * @param model the loaded model
   * @param gpuModel the model's data on the renderer's device (share it between bodies)
   * @param source the model's CPU-side description (`toModelSource(model)`), for the rig
   * @param renderer the `WebGPURenderer` that draws it (on `gpuModel.device`)
   * @param kinematics the loaded wasm module
   * @param material one material, or one per model part (skin, eyes)
   * @param level the level of detail to start at
   */
  static createGpu(
    model: AtlasModel,
    gpuModel: BodyModelGpu,
    source: ModelSource,
    renderer: WebGPURenderer,
    kinematics: Kinematics,
    material: Material | Material[],
    level: LevelName = 'base',
  ): Body {
    const rig = BodyRig.create(kinematics, source);
    return new Body(model, new BodyMesh(gpuModel, renderer, material, level), rig, rig.restJointPositions);
  }

  /** A body evaluated on the CPU, for renderers without WebGPU (same arguments, no GPU model). */
  static createCpu(
    model: AtlasModel,
    source: ModelSource,
    kinematics: Kinematics,
    material: Material | Material[],
    level: LevelName = 'base',
  ): Body {
    const mesh = new CpuBodyMesh(kinematics, source, material, level);
    return new Body(model, mesh, null, mesh.rig.jointPositions.slice());
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.mesh.level;
  }

  /** Vertex count of the level drawn (its subdivided mesh, before the split at texture seams). */
  get vertexCount(): number {
    return this.mesh.vertexCount;
  }

  /** Switches the level of detail; parameters carry over. */
  setLevel(level: LevelName): void {
    // Both meshes carry their last inputs over to the new level themselves.
    this.mesh.setLevel(level);
  }

  /** Shows or hides the skeleton overlay. */
  showSkeleton(visible: boolean): void {
    this.skeleton.visible = visible;
  }

  /** `[J,3]` joint world positions after the last evaluation, metres (body-local). */
  get jointPositions(): Float32Array {
    return this.gpuRig ? this.gpuRig.rig.jointPositions : (this.mesh as CpuBodyMesh).rig.jointPositions;
  }

  /** `[A]` the skeletal attributes ℓ used, after the PCA and clamping. */
  get attributes(): Float32Array {
    return this.gpuRig ? this.gpuRig.rig.attributes : (this.mesh as CpuBodyMesh).rig.attributes;
  }

  /** Bounds of the posed body (body-local), from its joints and the skin's reach at rest. */
  get boundingBox(): Box3 {
    return this.bounds;
  }

  /**
   * Pushes parameter changes into the evaluator now; three.js calls this before each draw. Errors are
   * dispatched as an `error` event and leave the last good body on screen.
   */
  update(): void {
    try {
      if (this.updateNow()) {
        this.refreshBounds();
        this.dispatchEvent({ type: 'evaluated' });
      }
    } catch (error) {
      this.dispatchEvent({ type: 'error', error });
    }
  }

  /** Frees the body's GPU or wasm buffers and its overlay. */
  override dispose(): void {
    this.mesh.dispose();
    this.gpuRig?.dispose();
    this.skeleton.dispose();
  }

  private updateNow(): boolean {
    const p = this.params;
    if (!(this.mesh instanceof BodyMesh)) return this.mesh.update(p);
    let changed = false;
    if (p.revisions.surface !== this.seen.surface) {
      this.mesh.setSurface(p.surface);
      this.seen.surface = p.revisions.surface;
      changed = true;
    }
    if (p.revisions.expression !== this.seen.expression) {
      this.mesh.setExpressions(p.expression);
      this.seen.expression = p.revisions.expression;
      changed = true;
    }
    const rig = this.gpuRig as BodyRig;
    if (rig.sync(p)) {
      this.mesh.setSkinTransforms(rig.rig.skinningTransforms);
      const h = rig.correctiveOutputs;
      if (h) this.mesh.setCorrectiveOutputs(h);
      changed = true;
    }
    return changed;
  }

  private refreshBounds(): void {
    const joints = this.jointPositions;
    this.skeleton.setJointPositions(joints);
    this.bounds.setFromArray(joints);
    // Scale attributes grow the skin's reach beyond the joints with them.
    let grow = 1;
    const a = this.attributes;
    this.scaleAttributes.forEach((scale, i) => {
      if (scale && a[i] > 0) grow = Math.max(grow, 2 ** a[i]);
    });
    this.bounds.min.addScaledVector(this.restMargin.low, -grow);
    this.bounds.max.addScaledVector(this.restMargin.high, grow);
    if (this.mesh instanceof BodyMesh) this.mesh.setBounds(this.bounds);
  }
}
