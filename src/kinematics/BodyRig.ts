import type { BodyParameters } from '../model/BodyParameters';
import type { CpuModelSource } from '../model/cpu/CpuEvaluator';
import type { CorrectiveMlp } from './CorrectiveMlp';
import type { Kinematics } from './Kinematics';
import type { Rig } from './Rig';

/** What a body's rig is made from: the model's skeleton, its limits and its pose correctives. */
export type RigSource = Pick<
  CpuModelSource,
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

/**
 * A body's wasm rig, kept in step with its {@link BodyParameters}: {@link BodyRig.sync} reruns forward
 * kinematics only when the skeleton or pose changed. Out-of-range values are clamped (the rig's
 * default policy), so the skinning transforms always come from values inside the limits. Where the
 * model has pose correctives, each sync also runs their MLP stage on the new pose features.
 */
export class BodyRig {
  /** The wasm rig: read `skinningTransforms`, `jointPositions`, `attributes` after a sync. */
  readonly rig: Rig;
  /** `[J,3]` joint positions of the template skeleton (zero parameters), metres. */
  readonly restJointPositions: Float32Array;
  private readonly mlp: CorrectiveMlp | null;
  private crateMlp = true;
  private revision = -1;
  private clampedCount = 0;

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
   * `[G,C]` the correctives' MLP outputs h at the last sync, or `null` where the model has none or
   * {@link BodyRig.useCrateMlp} turned it off.
   */
  get correctiveOutputs(): Float32Array | null {
    return this.mlp && this.crateMlp ? this.mlp.outputs : null;
  }

  /** Whether {@link BodyRig.sync} runs the crate's corrective MLP (see {@link BodyRig.useCrateMlp}). */
  get runsCorrectiveMlp(): boolean {
    return this.crateMlp;
  }

  /**
   * Turns the crate's corrective MLP on (the default) or off. Off while onnxruntime-web serves h
   * (`OrtCorrectiveMlp`, `OrtGpuCorrectiveMlp`), so that each pose's h is computed once;
   * {@link BodyRig.correctiveOutputs} is then null. Turned back on (e.g. when the WebGPU EP's device is
   * lost), it evaluates the current pose at once.
   */
  useCrateMlp(on: boolean): void {
    if (on && !this.crateMlp) this.mlp?.evaluate(this.rig);
    this.crateMlp = on;
  }

  /** How many angles and attributes the last sync clamped to their limits. */
  get clamped(): number {
    return this.clampedCount;
  }

  /**
   * Copies skeleton and pose from `params` and updates the rig, when they changed since the last sync.
   * @returns whether the rig's outputs changed
   * @throws KinematicsError where the rig rejects the values; its outputs then keep the last good pose
   */
  sync(params: BodyParameters): boolean {
    if (params.revisions.rig === this.revision) return false;
    const r = this.rig;
    r.skeletonCoefficients.set(params.skeleton);
    r.attributeOffsets.set(params.attributes);
    r.rotations.set(params.rotations);
    r.translation.set(params.translation);
    this.clampedCount = r.update();
    if (this.crateMlp) this.mlp?.evaluate(r);
    this.revision = params.revisions.rig;
    return true;
  }

  /** Frees the wasm rig and corrective MLP. */
  dispose(): void {
    this.mlp?.dispose();
    this.rig.dispose();
  }
}
