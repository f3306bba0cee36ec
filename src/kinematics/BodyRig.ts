import type { BodyParameters } from '../model/BodyParameters';
import type { ModelSource } from '../model/ModelSource';
import type { CorrectiveMlp } from './CorrectiveMlp';
import type { Kinematics } from './Kinematics';
import type { Rig } from './Rig';

/** What a body's rig is made from: the model's skeleton, its limits and its pose correctives. */
export type RigSource = Pick<
  ModelSource,
  'skeleton' | 'attributeMin' | 'attributeMax' | 'rotationMin' | 'rotationMax' | 'correctives'
>;

/** A rig in wasm memory with the source's attribute and pose limits set (the CPU evaluator's too). */
export function createLimitedRig(kinematics: Kinematics, source: RigSource): Rig {
  const rig = kinematics.createRig(source.skeleton);
  if (source.attributeMin) rig.attributeMin.set(source.attributeMin);
  if (source.attributeMax) rig.attributeMax.set(source.attributeMax);
  if (source.rotationMin) rig.rotationMin.set(source.rotationMin);
  if (source.rotationMax) rig.rotationMax.set(source.rotationMax);
  return rig;
}

/** What a {@link BodyRig.sync} changed. */
export interface RigChanges {
  /** The skinning transforms G (and joints, attributes): after a skeleton, pose or translation edit. */
  transforms: boolean;
  /** The crate's corrective MLP outputs h: after a pose edit, where the model has correctives and the crate's MLP runs. */
  correctives: boolean;
  /** The pose θ: after a pose edit (an MLP outside the rig, e.g. onnxruntime-web's, reruns then). */
  pose: boolean;
}

const UNCHANGED: RigChanges = Object.freeze({ transforms: false, correctives: false, pose: false });

/**
 * A body's wasm rig, kept in step with its {@link BodyParameters}: {@link BodyRig.sync} copies the
 * groups that changed (skeleton, pose, translation) and reruns forward kinematics; the correctives'
 * MLP, which reads only the pose features, reruns only after a pose edit. Out-of-range values are
 * clamped (the rig's default policy), so the skinning transforms always come from values inside the
 * limits.
 */
export class BodyRig {
  /** The wasm rig: read `skinningTransforms`, `jointPositions`, `attributes` after a sync. */
  readonly rig: Rig;
  /** `[J,3]` joint positions of the template skeleton (zero parameters), metres. */
  readonly restJointPositions: Float32Array;
  private readonly mlp: CorrectiveMlp | null;
  private readonly seen = { skeleton: -1, pose: -1, translation: -1 };
  private crateMlp = true;
  private clampedCount = 0;
  private mlpRuns = 0;

  private constructor(rig: Rig, mlp: CorrectiveMlp | null) {
    this.rig = rig;
    this.mlp = mlp;
    rig.update();
    this.restJointPositions = rig.jointPositions.slice();
  }

  /** Creates the rig in wasm memory with the source's limits. */
  static create(kinematics: Kinematics, source: RigSource): BodyRig {
    const rig = createLimitedRig(kinematics, source);
    let mlp: CorrectiveMlp | null = null;
    try {
      mlp = source.correctives ? kinematics.createCorrectiveMlp(source.correctives) : null;
    } catch (error) {
      rig.dispose();
      throw error;
    }
    return new BodyRig(rig, mlp);
  }

  /**
   * `[G,C]` the correctives' MLP outputs h at the last pose sync, or `null` where the model has none or
   * {@link BodyRig.setCrateMlp} turned it off.
   */
  get correctiveOutputs(): Float32Array | null {
    return this.mlp && this.crateMlp ? this.mlp.outputs : null;
  }

  /** Whether {@link BodyRig.sync} runs the crate's corrective MLP (see {@link BodyRig.setCrateMlp}). */
  get runsCorrectiveMlp(): boolean {
    return this.crateMlp;
  }

  /**
   * Turns the crate's corrective MLP on (the default) or off. Off while onnxruntime-web serves h
   * (`OrtCorrectiveMlp`, `OrtGpuCorrectiveMlp`), so that each pose's h is computed once;
   * {@link BodyRig.correctiveOutputs} is then null. Turned back on (e.g. when the WebGPU EP's device is
   * lost), it evaluates the current pose at once.
   */
  setCrateMlp(on: boolean): void {
    if (on && !this.crateMlp) this.evaluateMlp();
    this.crateMlp = on;
  }

  /** How many times the crate's corrective MLP has run (what a skeleton edit must not add to). */
  get correctiveMlpRuns(): number {
    return this.mlpRuns;
  }

  /** How many angles and attributes the last sync clamped to their limits. */
  get clamped(): number {
    return this.clampedCount;
  }

  /**
   * Copies the skeleton, pose and translation groups that changed since the last sync into the rig and
   * updates it; runs the correctives' MLP when the pose changed.
   * @returns what changed
   * @throws KinematicsError where the rig rejects the values; its outputs then keep the last good pose
   */
  sync(params: BodyParameters): RigChanges {
    const rev = params.revisions;
    const seen = this.seen;
    const skeleton = rev.skeleton !== seen.skeleton;
    const pose = rev.pose !== seen.pose;
    const translation = rev.translation !== seen.translation;
    if (!skeleton && !pose && !translation) return UNCHANGED;
    const r = this.rig;
    if (skeleton) {
      r.skeletonCoefficients.set(params.skeleton);
      r.attributeOffsets.set(params.attributeOffsets);
    }
    if (pose) r.rotations.set(params.rotations);
    if (translation) r.translation.set(params.translation);
    this.clampedCount = r.update();
    const crate = this.crateMlp && this.mlp !== null;
    if (pose && crate) this.evaluateMlp();
    seen.skeleton = rev.skeleton;
    seen.pose = rev.pose;
    seen.translation = rev.translation;
    return { transforms: true, correctives: pose && crate, pose };
  }

  private evaluateMlp(): void {
    if (!this.mlp) return;
    this.mlp.evaluate(this.rig);
    this.mlpRuns++;
  }

  /** Frees the wasm rig and corrective MLP. */
  dispose(): void {
    this.mlp?.dispose();
    this.rig.dispose();
  }
}
