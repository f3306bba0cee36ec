import type { Box3, Material, WebGPURenderer } from 'three/webgpu';
import type { BodyModelGpu } from '../gpu/BodyModelGpu';
import type { OrtCorrectives } from '../gpu/loadOrtCorrectives';
import { BodyRig } from '../kinematics/BodyRig';
import type { Kinematics } from '../kinematics/Kinematics';
import type { BodyParameters } from '../model/BodyParameters';
import type { LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import type { BodyBackend, CorrectiveRunner } from './BodyBackend';
import { BodyMesh } from './BodyMesh';

/**
 * The GPU path of a body: its wasm {@link BodyRig} (skeleton, pose, the correctives' MLP) feeding a
 * {@link BodyMesh} whose WGSL passes evaluate and draw it. Per group: a surface or expression edit
 * reruns the blend shapes and what follows them; a skeleton or translation edit forward kinematics,
 * skinning and normals; a pose edit also the MLP, the correctives and subdivision.
 *
 * The correctives' MLP is the crate's until {@link GpuBodyBackend.handCorrectivesToOrt} hands it to
 * onnxruntime-web. Its runs are asynchronous: after a pose edit the new skinning transforms wait for the
 * pose's h, so that no frame draws a pose with another pose's correctives.
 */
export class GpuBodyBackend implements BodyBackend {
  /** This is the GPU path. */
  readonly kind = 'webgpu';
  /** The mesh that evaluates and draws the body. */
  readonly mesh: BodyMesh;
  private readonly rig: BodyRig;
  private readonly seen = { surface: -1, expression: -1 };
  private stages: readonly string[] = [];
  private ort: OrtCorrectives | null = null;
  private disposed = false;
  /** `[J,4,4]` the latest transforms, held back while the MLP of onnxruntime-web runs for their pose. */
  private readonly heldTransforms: Float32Array;
  private holding = false;

  /**
   * @param gpuModel the model on the renderer's device (share it between bodies)
   * @param renderer the `WebGPURenderer` that draws the body, on `gpuModel.device`
   * @param kinematics the loaded wasm module
   * @param material one material, or one per model part (skin, eyes)
   * @param level the level of detail to start at
   */
  constructor(
    gpuModel: BodyModelGpu<ModelSource>,
    renderer: WebGPURenderer,
    kinematics: Kinematics,
    material: Material | Material[],
    level: LevelName,
  ) {
    this.rig = BodyRig.create(kinematics, gpuModel.source);
    this.heldTransforms = new Float32Array(this.rig.rig.skinningTransforms.length);
    try {
      this.mesh = new BodyMesh(gpuModel, renderer, material, level);
    } catch (error) {
      this.rig.dispose();
      throw error;
    }
  }

  /** The level of detail drawn. */
  get level(): LevelName {
    return this.mesh.level;
  }

  /** Vertex count of the level drawn. */
  get vertexCount(): number {
    return this.mesh.vertexCount;
  }

  /** `[J,3]` joint positions at zero parameters. */
  get restJointPositions(): Float32Array {
    return this.rig.restJointPositions;
  }

  /** `[J,3]` joint positions after the last update (a view into wasm memory). */
  get jointPositions(): Float32Array {
    return this.rig.rig.jointPositions;
  }

  /** `[A]` ℓ after the last update (a view into wasm memory). */
  get attributes(): Float32Array {
    return this.rig.rig.attributes;
  }

  /** `[J,4,4]` G after the last update, column-major (a view into wasm memory). */
  get skinningTransforms(): Float32Array {
    return this.rig.rig.skinningTransforms;
  }

  /** `[J,4,4]` joint world transforms after the last update, column-major (a view into wasm memory). */
  get worldTransforms(): Float32Array {
    return this.rig.rig.worldTransforms;
  }

  /** Called when onnxruntime-web's correctives for a pose arrived and the next frame shows them. */
  onAsyncChange: (() => void) | null = null;

  /** The stages the last update that changed something recorded. */
  get lastStages(): readonly string[] {
    return this.stages;
  }

  /** Pushes the groups that changed into the GPU inputs and submits the stages they reach. */
  update(params: BodyParameters): boolean {
    const rev = params.revisions;
    let changed = false;
    if (rev.surface !== this.seen.surface) {
      this.mesh.setSurface(params.surface);
      this.seen.surface = rev.surface;
      changed = true;
    }
    if (rev.expression !== this.seen.expression) {
      this.mesh.setExpressions(params.expression);
      this.seen.expression = rev.expression;
      changed = true;
    }
    const rig = this.rig.sync(params);
    if (rig.transforms) {
      if (this.ort && (rig.pose || this.holding)) {
        this.heldTransforms.set(this.rig.rig.skinningTransforms);
        this.holding = true;
        if (rig.pose) this.runOrt(this.ort);
      } else this.mesh.setSkinTransforms(this.rig.rig.skinningTransforms);
    }
    const h = this.rig.correctiveOutputs;
    if (rig.correctives && h) this.mesh.setCorrectiveOutputs(h);
    if (this.mesh.submit()) this.stages = [...this.mesh.lastStages];
    return changed || rig.transforms;
  }

  /** Rebuilds the mesh at `level`; the rig's outputs go in now, the parameters at the next update. */
  setLevel(level: LevelName): void {
    if (level === this.mesh.level) return;
    this.mesh.setLevel(level);
    this.seen.surface = -1;
    this.seen.expression = -1;
    this.mesh.setSkinTransforms(this.rig.rig.skinningTransforms);
    // The webgpu EP's buffer is bound to every new level by the mesh itself.
    const h = this.ort?.provider === 'wasm' ? this.ort.mlp.outputs : this.rig.correctiveOutputs;
    if (h) this.mesh.setCorrectiveOutputs(h);
  }

  /** What runs the correctives' MLP now. */
  get correctiveRunner(): CorrectiveRunner {
    return this.ort ? `onnxruntime-web (${this.ort.provider})` : 'crate';
  }

  /** Hands the correctives' MLP to onnxruntime-web; h of the current pose follows at once. */
  handCorrectivesToOrt(ort: OrtCorrectives): boolean {
    if (this.disposed) return false;
    this.dropOrt();
    this.ort = ort;
    this.rig.setCrateMlp(false);
    if (ort.provider === 'webgpu') this.mesh.bindCorrectiveOutputBuffer(ort.mlp.output);
    this.runOrt(ort);
    return true;
  }

  /** Sets the bounds three.js frames the body by. */
  setBounds(box: Box3): void {
    this.mesh.setBounds(box);
  }

  /** Frees the mesh's GPU buffers, the wasm rig and onnxruntime-web's session. */
  dispose(): void {
    this.disposed = true;
    this.dropOrt();
    this.mesh.dispose();
    this.rig.dispose();
  }

  private runOrt(ort: OrtCorrectives): void {
    ort.mlp.evaluate(this.rig.rig).then(
      (ran) => {
        // A newer pose superseded this run, or the evaluator was replaced or dropped meanwhile.
        if (!ran || this.ort !== ort) return;
        if (ort.provider === 'wasm') this.mesh.setCorrectiveOutputs(ort.mlp.outputs);
        else this.mesh.correctiveOutputsWritten();
        this.releaseTransforms();
        this.onAsyncChange?.();
      },
      () => {
        // onnxruntime-web failed (e.g. its device was lost): the crate's MLP takes over at this pose.
        if (this.ort === ort) this.dropOrt();
        this.onAsyncChange?.();
      },
    );
  }

  /** Back to the crate's MLP, with its h of the current pose and the transforms held back. */
  private dropOrt(): void {
    const ort = this.ort;
    if (!ort) return;
    this.ort = null;
    if (ort.provider === 'webgpu') this.mesh.bindCorrectiveOutputBuffer(null);
    this.rig.setCrateMlp(true);
    const h = this.rig.correctiveOutputs;
    if (h) this.mesh.setCorrectiveOutputs(h);
    this.releaseTransforms();
    void ort.mlp.dispose();
  }

  private releaseTransforms(): void {
    if (this.holding) this.mesh.setSkinTransforms(this.heldTransforms);
    this.holding = false;
  }
}
