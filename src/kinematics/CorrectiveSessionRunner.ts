import type { InferenceSession, Tensor } from 'onnxruntime-web';
import { CORRECTIVE_GRAPH_INPUT } from './correctiveGraph';
import { LatestRunner } from './LatestRunner';
import type { Ort } from './loadOrt';
import type { Rig } from './Rig';

/**
 * The runs of one corrective-graph session, shared by the wasm and WebGPU evaluators (which differ only
 * in where a run's h goes): each request stages the rig's `[J,6]` pose features at once, one run is in
 * flight at a time and only the newest waiting pose runs next (`LatestRunner`); the input tensor is
 * made once.
 */
export class CorrectiveSessionRunner {
  /** Joints J of the pose features it reads. */
  readonly jointCount: number;
  private readonly name: string;
  private readonly session: InferenceSession;
  private readonly staged: Float32Array;
  private readonly runner: LatestRunner;
  private released = false;

  /**
   * @param name the evaluator's name, for errors
   * @param run one run of `session` on `feeds` (the graph's input), putting h where the evaluator keeps it
   */
  constructor(
    ort: Ort,
    session: InferenceSession,
    jointCount: number,
    name: string,
    run: (session: InferenceSession, feeds: Record<string, Tensor>) => Promise<void>,
  ) {
    this.name = name;
    this.session = session;
    this.jointCount = jointCount;
    this.staged = new Float32Array(jointCount * 6);
    const features = new Float32Array(jointCount * 6);
    const feeds = { [CORRECTIVE_GRAPH_INPUT]: new ort.Tensor('float32', features, [1, jointCount, 6]) };
    this.runner = new LatestRunner(async () => {
      features.set(this.staged);
      await run(this.session, feeds);
    });
  }

  /** Whether a run is in flight. */
  get busy(): boolean {
    return this.runner.busy;
  }

  /**
   * A run on `rig`'s pose features as they are now (copied, so the rig may move on).
   * @returns true once a run on them has finished; false where a newer request superseded them
   */
  request(rig: Rig): Promise<boolean> {
    if (this.released) return Promise.reject(new Error(`${this.name}: used after dispose()`));
    const features = rig.poseFeatures;
    if (features.length !== this.staged.length)
      return Promise.reject(
        new Error(`${this.name}: the rig has ${features.length / 6} joints, the graph ${this.jointCount}`),
      );
    this.staged.set(features);
    return this.runner.request();
  }

  /**
   * Releases the session after the run in flight (a waiting pose is not run).
   * @returns false where it was released already
   */
  async release(): Promise<boolean> {
    if (this.released) return false;
    this.released = true;
    this.runner.cancel();
    await this.runner.settled();
    await this.session.release();
    return true;
  }
}
