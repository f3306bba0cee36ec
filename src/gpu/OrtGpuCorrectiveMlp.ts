import type { InferenceSession } from 'onnxruntime-web';
import { CorrectiveSessionRunner } from '../kinematics/CorrectiveSessionRunner';
import {
  CORRECTIVE_GRAPH_OUTPUT,
  type CorrectiveGraphSizes,
  createCorrectiveSession,
} from '../kinematics/correctiveGraph';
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
  private readonly runs: CorrectiveSessionRunner;

  private constructor(ort: Ort, device: GPUDevice, session: InferenceSession, sizes: CorrectiveGraphSizes) {
    this.groupCount = sizes.groupCount;
    this.outputWidth = sizes.outputWidth;
    this.jointCount = sizes.jointCount;
    this.output = device.createBuffer({
      label: 'correctives/ort-h',
      size: Math.max(16, sizes.groupCount * sizes.outputWidth * 4),
      usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST,
    });
    // A pre-allocated GPU output: onnxruntime-web writes this very buffer, so its bind groups stay valid.
    const fetches = {
      [CORRECTIVE_GRAPH_OUTPUT]: ort.Tensor.fromGpuBuffer(this.output, {
        dataType: 'float32',
        dims: [1, sizes.groupCount, sizes.outputWidth],
      }),
    };
    this.runs = new CorrectiveSessionRunner(ort, session, sizes.jointCount, 'OrtGpuCorrectiveMlp', async (s, feeds) => {
      await s.run(feeds, fetches);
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
    return this.runs.busy;
  }

  /**
   * h for every group at `rig`'s last update, into {@link OrtGpuCorrectiveMlp.output}. The pose
   * features are copied now, so the rig may move on.
   * @returns true once the run for this pose is submitted; false where a newer call superseded it
   */
  evaluate(rig: Rig): Promise<boolean> {
    return this.runs.request(rig);
  }

  /** Releases the session and the output buffer, after the run in flight. */
  async dispose(): Promise<void> {
    if (await this.runs.release()) this.output.destroy();
  }
}
