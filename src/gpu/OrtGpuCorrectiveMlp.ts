import type { InferenceSession, Tensor } from 'onnxruntime-web';
import {
  CORRECTIVE_GRAPH_INPUT,
  CORRECTIVE_GRAPH_OUTPUT,
  type CorrectiveGraphSizes,
  createCorrectiveSession,
} from '../kinematics/correctiveGraph';
import { LatestRunner } from '../kinematics/LatestRunner';
import type { Ort } from '../kinematics/loadOrt';
import type { Rig } from '../kinematics/Rig';
import type { CorrectivePass } from './CorrectivePass';
import { checkOrtDevice, putOrtOnDevice } from './ortOnDevice';

/**
 * The MLP stage of the pose correctives in onnxruntime-web's WebGPU execution provider, on the app's
 * own device, writing h straight into {@link OrtGpuCorrectiveMlp.output}: a `[G,C]` buffer the sparse
 * stage (`CorrectivePass`) binds as its h, so the outputs never come back to the CPU. Only the `[J,6]`
 * pose features go up each run. Asynchronous like `OrtCorrectiveMlp`: when
 * {@link OrtGpuCorrectiveMlp.evaluate} resolves, onnxruntime-web has submitted the work that writes
 * `output`, so anything submitted to the device's queue after it reads the new h.
 */
export class OrtGpuCorrectiveMlp {
  /** Groups G. */
  readonly groupCount: number;
  /** Output width C. */
  readonly outputWidth: number;
  /** Joints J of the pose features it reads. */
  readonly jointCount: number;
  /** `[G,C]` f32 row-major h, `STORAGE | COPY_SRC | COPY_DST`, written by every run; owned here. */
  readonly output: GPUBuffer;
  private readonly session: InferenceSession;
  private readonly staged: Float32Array;
  private readonly input: Tensor;
  private readonly outputTensor: Tensor;
  private readonly runner: LatestRunner;
  private released = false;

  private constructor(ort: Ort, device: GPUDevice, session: InferenceSession, sizes: CorrectiveGraphSizes) {
    this.session = session;
    this.groupCount = sizes.groupCount;
    this.outputWidth = sizes.outputWidth;
    this.jointCount = sizes.jointCount;
    this.staged = new Float32Array(sizes.jointCount * 6);
    const features = new Float32Array(sizes.jointCount * 6);
    this.input = new ort.Tensor('float32', features, [1, sizes.jointCount, 6]);
    this.output = device.createBuffer({
      label: 'correctives/ort-h',
      size: Math.max(16, sizes.groupCount * sizes.outputWidth * 4),
      usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST,
    });
    // A pre-allocated GPU output: onnxruntime-web writes this very buffer, so its bind groups stay valid.
    this.outputTensor = ort.Tensor.fromGpuBuffer(this.output, {
      dataType: 'float32',
      dims: [1, sizes.groupCount, sizes.outputWidth],
    });
    this.runner = new LatestRunner(async () => {
      features.set(this.staged);
      await this.session.run(
        { [CORRECTIVE_GRAPH_INPUT]: this.input },
        { [CORRECTIVE_GRAPH_OUTPUT]: this.outputTensor },
      );
    });
  }

  /**
   * Creates the session on `device` (the first one fetches and compiles the JSEP wasm).
   * @param ort `loadOrt('webgpu')`
   * @param device the app's device, the one `CorrectivePass` runs on
   * @param graph the bytes of the model's `learned.poseCorrectives.mlp` file
   * @param sizes the rig's J and the model's G and C, checked against the graph
   * @throws Error where the graph disagrees with `sizes`, or onnxruntime-web runs on another device
   */
  static async create(
    ort: Ort,
    device: GPUDevice,
    graph: ArrayBuffer | Uint8Array,
    sizes: CorrectiveGraphSizes,
  ): Promise<OrtGpuCorrectiveMlp> {
    putOrtOnDevice(ort, device);
    // The EP installs its own handler of uncaptured errors on the device it starts on; the app's stays.
    const handler = device.onuncapturederror;
    const session = await createCorrectiveSession(ort, graph, sizes, {
      executionProviders: ['webgpu'],
      preferredOutputLocation: 'gpu-buffer',
    });
    if (handler) device.onuncapturederror = handler;
    try {
      await checkOrtDevice(ort, device);
    } catch (error) {
      await session.release();
      throw error;
    }
    return new OrtGpuCorrectiveMlp(ort, device, session, sizes);
  }

  /**
   * Whether `pass` can bind {@link OrtGpuCorrectiveMlp.output} as its h as it is: it reads `[G,C4]`,
   * which is `[G,C]` where C is a multiple of 4 (the default model's C = 48).
   */
  fits(pass: CorrectivePass): boolean {
    return pass.groupCount === this.groupCount && pass.outputWidth === this.outputWidth && pass.acceptsUnpadded;
  }

  /** Whether a run is in flight. */
  get busy(): boolean {
    return this.runner.busy;
  }

  /**
   * h for every group at `rig`'s last update, into {@link OrtGpuCorrectiveMlp.output}. The pose
   * features are copied now, so the rig may move on.
   * @returns true once the run for this pose is submitted; false where a newer call superseded it
   */
  evaluate(rig: Rig): Promise<boolean> {
    if (this.released) return Promise.reject(new Error('OrtGpuCorrectiveMlp: used after dispose()'));
    const features = rig.poseFeatures;
    if (features.length !== this.staged.length)
      return Promise.reject(
        new Error(`OrtGpuCorrectiveMlp: the rig has ${features.length / 6} joints, the graph ${this.jointCount}`),
      );
    this.staged.set(features);
    return this.runner.request();
  }

  /** Releases the session and the output buffer, after the run in flight. */
  async dispose(): Promise<void> {
    if (this.released) return;
    this.released = true;
    this.runner.cancel();
    await this.runner.settled();
    await this.session.release();
    this.output.destroy();
  }
}
