import type { InferenceSession } from 'onnxruntime-web';
import { CorrectiveSessionRunner } from './CorrectiveSessionRunner';
import { CORRECTIVE_GRAPH_OUTPUT, type CorrectiveGraphSizes, createCorrectiveSession } from './correctiveGraph';
import type { Ort } from './loadOrt';
import type { Rig } from './Rig';

/**
 * The MLP stage of the pose correctives in onnxruntime-web on its wasm execution provider: the model's
 * `pose_correctives.onnx` from the rig's pose features to h for every group, with the output contract
 * of the crate's `CorrectiveMlp` (`outputs` `[G,C]`, what `CorrectivePass` reads after padding).
 * Asynchronous, unlike the crate's: {@link OrtCorrectiveMlp.evaluate} resolves once `outputs` hold the
 * pose it was given, and while a run is in flight only the newest pose waits for the next one. The
 * crate's MLP stays the CPU reference (and the one fitting uses for Jacobians).
 */
export class OrtCorrectiveMlp {
  /** Groups G. */
  readonly groupCount: number;
  /** Output width C. */
  readonly outputWidth: number;
  /** Joints J of the pose features it reads. */
  readonly jointCount: number;
  private readonly out: Float32Array;
  private readonly runs: CorrectiveSessionRunner;

  private constructor(ort: Ort, session: InferenceSession, sizes: CorrectiveGraphSizes) {
    this.groupCount = sizes.groupCount;
    this.outputWidth = sizes.outputWidth;
    this.jointCount = sizes.jointCount;
    this.out = new Float32Array(sizes.groupCount * sizes.outputWidth);
    this.runs = new CorrectiveSessionRunner(ort, session, sizes.jointCount, 'OrtCorrectiveMlp', async (s, feeds) => {
      // Not a pre-allocated output tensor: onnxruntime-web 1.31's wasm EP leaves a CPU one all zeros
      // (tests/node/ort_correctives.test.ts would catch it), so the result is copied.
      const result = await s.run(feeds);
      const h = result[CORRECTIVE_GRAPH_OUTPUT];
      this.out.set(h.data as Float32Array);
      h.dispose();
    });
  }

  /**
   * Creates the session (this fetches and compiles onnxruntime-web's wasm on the first one).
   * @param ort onnxruntime-web (`loadOrt('wasm')` in a page; `onnxruntime-web` in Node)
   * @param graph the bytes of the model's `learned.poseCorrectives.mlp` file
   * @param sizes the rig's J and the model's G and C, checked against the graph
   * @throws Error where the graph's input or output disagrees with `sizes`
   */
  static async create(
    ort: Ort,
    graph: ArrayBuffer | Uint8Array,
    sizes: CorrectiveGraphSizes,
  ): Promise<OrtCorrectiveMlp> {
    const session = await createCorrectiveSession(ort, graph, sizes, { executionProviders: ['wasm'] });
    return new OrtCorrectiveMlp(ort, session, sizes);
  }

  /** Output `[G,C]` f32 row-major h per group, as of the last finished {@link OrtCorrectiveMlp.evaluate}. */
  get outputs(): Float32Array {
    return this.out;
  }

  /** Whether a run is in flight. */
  get busy(): boolean {
    return this.runs.busy;
  }

  /**
   * h for every group at `rig`'s last update. The pose features are copied now, so the rig may move on.
   * @returns true once {@link OrtCorrectiveMlp.outputs} hold this pose; false where a newer call
   *   superseded it before its run started
   */
  evaluate(rig: Rig): Promise<boolean> {
    return this.runs.request(rig);
  }

  /** Releases the session, after the run in flight (a waiting pose is not run). */
  async dispose(): Promise<void> {
    await this.runs.release();
  }
}
