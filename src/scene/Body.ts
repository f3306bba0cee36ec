import { Box3, Group, type Material, type Object3DEventMap, type Vector3, type WebGPURenderer } from 'three/webgpu';
import type { BodyModelGpu } from '../gpu/BodyModelGpu';
import type { OrtCorrectives } from '../gpu/loadOrtCorrectives';
import type { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import { BodyParameters } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { MeshSource, ModelSource } from '../model/ModelSource';
import type { BodyBackend, BodyBackendKind, CorrectiveRunner } from './BodyBackend';
import { CpuBodyBackend } from './CpuBodyBackend';
import { FloorContact } from './FloorContact';
import { GpuBodyBackend } from './GpuBodyBackend';
import { SkeletonOverlay } from './SkeletonOverlay';
import { Stool } from './Stool';

/** The joints whose skin a seated body sits on, and the knees its seat must be under. */
const SEAT_JOINTS = ['root', 'spine05', 'pelvis.L', 'pelvis.R', 'upperleg01.L', 'upperleg01.R'];
const KNEE_JOINTS = ['lowerleg01.L', 'lowerleg01.R'];
/** How far above the knees' mean height a seat may be and still count as sitting, metres. */
const SEAT_ABOVE_KNEES = 0.05;

/** What every body is made of: the model, a material per part, a level to start at. */
interface BodyOptions {
  /** The loaded model. */
  model: AtlasModel;
  /** The loaded wasm module. */
  kinematics: Kinematics;
  /** One material, or one per model part (skin, eyes). */
  material: Material | Material[];
  /** The level of detail to start at (default `base`). */
  level?: LevelName;
}

/** A body evaluated on the GPU. */
export interface GpuBodyOptions extends BodyOptions {
  /** The model's data on the renderer's device, from `toModelSource(model)` (share it between bodies). */
  gpuModel: BodyModelGpu<ModelSource>;
  /** The `WebGPURenderer` that draws the body, on `gpuModel.device`. */
  renderer: WebGPURenderer;
}

/** A body evaluated on the CPU, for renderers without WebGPU. */
export interface CpuBodyOptions extends BodyOptions {
  /** The model's data, `toModelSource(model)`. */
  source: ModelSource;
}

/** Events a {@link Body} dispatches (three.js `EventDispatcher`). */
export interface BodyEvents {
  /** A parameter change could not be evaluated; the body keeps its last good shape. */
  error: { error: unknown };
  /** The body was re-evaluated: joints and bounds are current. */
  evaluated: object;
  /**
   * The next frame would show the body differently (a parameter, the level, the overlay, an
   * asynchronous result of the backend): a viewer that draws on demand draws then.
   */
  changed: object;
  /**
   * A joint drag in a viewer began (`active`) or ended on joint `joint` (the viewer sets the pose
   * through {@link Body.params} as any control does); a pose panel picks that joint and stops a clip.
   */
  jointDrag: { joint: number; active: boolean };
}

/**
 * A parametric body a page adds to its own three.js scene: set parameters by name through
 * {@link Body.params} (surface, skeleton components, each skeletal attribute, expressions, pose per
 * joint), pick a level of detail, show the skeleton. Changes are evaluated once per frame, just before
 * the body is drawn, and only the stages they reach. Evaluated by a {@link BodyBackend}: the GPU path
 * (bodies of one model share its kernels and buffers) or, where WebGPU is missing, the CPU path.
 */
export class Body extends Group<Object3DEventMap & BodyEvents> {
  /** The body's parameters by name; change them freely, the next frame shows them. */
  readonly params: BodyParameters;
  /** The skeleton overlay (hidden until {@link Body.showSkeleton}). */
  readonly skeleton: SkeletonOverlay;
  /** Where this body is evaluated. */
  readonly backend: BodyBackendKind;
  /** The model this body is an instance of. */
  readonly model: AtlasModel;
  private readonly evaluator: BodyBackend;
  private readonly restMargin: { low: Vector3; high: Vector3 };
  private readonly bounds = new Box3();
  private readonly scaleAttributes: boolean[];
  private readonly floorContact: FloorContact;
  private grounded = false;
  private readonly stool = new Stool();
  private wantsStool = false;
  /** `[J]` 1 for the joints whose skin is the seat (pelvis, upper thighs); `null` where the model lacks them. */
  private readonly seatJoints: Uint8Array | null;
  /** The knee joints, whose mean height a seat must be under for the stool to show. */
  private readonly kneeJoints: number[];
  /** The hip joints, between which the stool stands. */
  private readonly hipJoints: number[];
  private readonly stopListening: () => void;

  private constructor(model: AtlasModel, evaluator: BodyBackend, source: MeshSource) {
    super();
    this.name = 'body';
    this.model = model;
    this.params = new BodyParameters(model.meta);
    this.backend = evaluator.kind;
    this.scaleAttributes = model.meta.skeletalAttributes.map((a) => a.kind === 'scale');
    this.evaluator = evaluator;
    this.floorContact = new FloorContact(source);
    const changed = () => this.dispatchEvent({ type: 'changed' });
    this.stopListening = this.params.onChange(changed);
    evaluator.onAsyncChange = changed;
    this.add(evaluator.mesh);
    const restJoints = evaluator.restJointPositions;
    this.skeleton = new SkeletonOverlay(model.tensor('skeleton.parents') as Int32Array, restJoints);
    this.skeleton.visible = false;
    this.add(this.skeleton);
    const names = model.meta.joints.map((j) => j.name);
    const seat = SEAT_JOINTS.map((n) => names.indexOf(n));
    this.kneeJoints = KNEE_JOINTS.map((n) => names.indexOf(n));
    this.hipJoints = ['upperleg01.L', 'upperleg01.R'].map((n) => names.indexOf(n));
    this.seatJoints =
      seat.every((j) => j >= 0) && this.kneeJoints.every((j) => j >= 0) ? new Uint8Array(names.length) : null;
    for (const j of seat) if (this.seatJoints) this.seatJoints[j] = 1;
    this.add(this.stool);
    // How far the skin reaches beyond the joints at rest, to bound the posed body by its joints.
    const skin = new Box3().setFromArray(model.template);
    const joints = new Box3().setFromArray(restJoints);
    this.restMargin = { low: joints.min.clone().sub(skin.min), high: skin.max.clone().sub(joints.max) };
    // three.js calls this just before the draw: the body pushes its changes, the backend evaluates.
    evaluator.mesh.onBeforeRender = () => this.update();
    this.update();
  }

  /** A body evaluated on the GPU. */
  static createGpu(options: GpuBodyOptions): Body {
    const { model, gpuModel, renderer, kinematics, material, level = 'base' } = options;
    return new Body(model, new GpuBodyBackend(gpuModel, renderer, kinematics, material, level), gpuModel.source);
  }

  /** A body evaluated on the CPU, for renderers without WebGPU. */
  static createCpu(options: CpuBodyOptions): Body {
    const { model, source, kinematics, material, level = 'base' } = options;
    return new Body(model, new CpuBodyBackend(kinematics, source, material, level), source);
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.evaluator.level;
  }

  /** Vertex count of the level drawn (its subdivided mesh, before the split at texture seams). */
  get vertexCount(): number {
    return this.evaluator.vertexCount;
  }

  /** Switches the level of detail; the next frame evaluates the parameters at it. */
  setLevel(level: LevelName): void {
    this.evaluator.setLevel(level);
    this.dispatchEvent({ type: 'changed' });
  }

  /**
   * Whether the body stands on the floor: after every evaluation its displayed root
   * (`position.y`) is set so that its lowest point ({@link FloorContact}) is at y = 0, whatever its
   * skeleton, pose and surface. The parameters, `translation` included, are not touched; the body's
   * own frame (joints, bounds) stays as evaluated. Off by default: the body stays where its
   * parameters put it.
   */
  get standsOnFloor(): boolean {
    return this.grounded;
  }

  /** Turns {@link Body.standsOnFloor} on or off (off puts `position.y` back to 0). */
  setStandsOnFloor(on: boolean): void {
    this.grounded = on;
    if (on) this.ground();
    else this.position.y = 0;
    this.placeStool();
    this.dispatchEvent({ type: 'changed' });
  }

  /**
   * The height of the body's lowest point in its own frame, metres (the base mesh's vertices skinned
   * on the CPU, {@link FloorContact}), at the last evaluation.
   */
  lowestPoint(): number {
    return this.floorContact.lowestPoint(this.evaluator.skinningTransforms, this.params.surface);
  }

  /** What runs the correctives' MLP now (`crate` until {@link Body.handCorrectivesToOrt}). */
  get correctiveRunner(): CorrectiveRunner {
    return this.evaluator.correctiveRunner;
  }

  /**
   * Hands the correctives' MLP to onnxruntime-web (`loadOrtCorrectives`); the body owns `ort` then.
   * @returns false on the CPU backend, which keeps the crate's MLP (dispose `ort` yourself then)
   */
  handCorrectivesToOrt(ort: OrtCorrectives): boolean {
    return this.evaluator.handCorrectivesToOrt(ort);
  }

  /** Whether a stool is put under the body while it sits ({@link Body.showStool}). */
  get stoolShown(): boolean {
    return this.wantsStool;
  }

  /**
   * Puts a round stool under the body's seat (the lowest point of the skin of the pelvis and upper
   * thighs, by the same CPU skinning as {@link Body.lowestPoint}) from the floor up, while the body
   * sits: while that seat is lower than 5 cm above the knees. Off by default; the Pose panel's
   * "Sitting" turns it on. Not a parameter: undo and share links leave it alone.
   */
  showStool(on: boolean): void {
    this.wantsStool = on;
    this.placeStool();
    this.dispatchEvent({ type: 'changed' });
  }

  /** Shows or hides the skeleton overlay. */
  showSkeleton(visible: boolean): void {
    this.skeleton.visible = visible;
    this.dispatchEvent({ type: 'changed' });
  }

  /**
   * Starts or ends the overlay's highlight of the bones a slider moves
   * ({@link SkeletonOverlay.beginHighlight}); a viewer that draws on demand is told either way.
   */
  highlightSkeleton(on: boolean): void {
    if (on) this.skeleton.beginHighlight();
    else this.skeleton.endHighlight();
    this.dispatchEvent({ type: 'changed' });
  }

  /** `[J,3]` joint world positions after the last evaluation, metres (body-local). */
  get jointPositions(): Float32Array {
    return this.evaluator.jointPositions;
  }

  /**
   * `[J,4,4]` each joint's world transform after the last evaluation, column-major, body-local (its
   * rotation times the joint's scale 2^σ, and its position): what a joint drag turns a joint in.
   */
  get worldTransforms(): Float32Array {
    return this.evaluator.worldTransforms;
  }

  /** `[A]` the skeletal attributes ℓ used, after the PCA and clamping. */
  get attributes(): Float32Array {
    return this.evaluator.attributes;
  }

  /**
   * The stages the last evaluation that changed something ran, in order, by their labels (see
   * `BodyBackend.lastStages`): e.g. `['skin', 'normals']` after a bone-length edit.
   */
  get lastStages(): readonly string[] {
    return this.evaluator.lastStages;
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
      if (this.evaluator.update(this.params)) {
        this.refreshBounds();
        this.dispatchEvent({ type: 'evaluated' });
      }
    } catch (error) {
      this.dispatchEvent({ type: 'error', error });
    }
  }

  /** Frees the body's GPU or wasm buffers and its overlay. */
  override dispose(): void {
    this.stopListening();
    this.evaluator.onAsyncChange = null;
    this.evaluator.dispose();
    this.skeleton.dispose();
    this.stool.dispose();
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
    this.evaluator.setBounds(this.bounds);
    if (this.grounded) this.ground();
    this.placeStool();
  }

  private placeStool(): void {
    const mask = this.seatJoints;
    if (!this.wantsStool || !mask) {
      this.stool.visible = false;
      return;
    }
    const seat = this.floorContact.lowestPointOf(this.evaluator.skinningTransforms, this.params.surface, mask);
    const p = this.jointPositions;
    const knees = this.kneeJoints.reduce((sum, j) => sum + p[j * 3 + 1], 0) / this.kneeJoints.length;
    // Centred between the hips across the body, under the seat's lowest point front to back.
    const hips = this.hipJoints.reduce((sum, j) => sum + p[j * 3], 0) / this.hipJoints.length;
    if (!(seat.height < knees + SEAT_ABOVE_KNEES)) this.stool.visible = false;
    else this.stool.place(hips, seat.z, seat.height, -this.position.y);
  }

  private ground(): void {
    const lowest = this.lowestPoint();
    if (Number.isFinite(lowest)) this.position.y = -lowest;
  }
}
