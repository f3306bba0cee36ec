import type { FittedMesh, FitWorkerReply, FitWorkerRequest } from './solve/FitWorkerHost';
import type { BodyFitInput, BodyFitOptions, BodyFitResult, FitProgress } from './solve/fitBody';

/** The part of a `Worker` the client uses (a real one, or a stand-in in tests). */
export interface FitWorkerPort {
  postMessage(message: FitWorkerRequest): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<FitWorkerReply>) => void): void;
  terminate(): void;
}

/** Options of {@link FitWorkerClient.fit}. */
export interface FitRunOptions extends Pick<BodyFitOptions, 'weights' | 'minVisibility' | 'maxIterations'> {
  /** Cancels the fit within one iteration: the promise rejects with an `AbortError`-named error. */
  signal?: AbortSignal;
  /** Every iteration's progress. */
  onProgress?: (progress: FitProgress) => void;
  /** `[468,2]` MediaPipe face mesh landmarks, pixels, for the expressions (mapped in the Worker). */
  faceMesh?: number[];
}

/** What {@link FitWorkerClient.fit} resolves with. */
export interface FitWorkerResult {
  /** The solver's result. */
  result: BodyFitResult;
  /** The fitted base mesh through the fitted camera. */
  mesh: FittedMesh;
}

interface Pending {
  resolve: (r: FitWorkerResult) => void;
  reject: (e: Error) => void;
  onProgress?: FitRunOptions['onProgress'];
}

/**
 * The page's side of the fit Worker (`solve/fit.worker.ts`): loads the model there once, then runs
 * {@link fitBody} on keypoints, off the page's thread.
 */
export class FitWorkerClient {
  private readonly port: FitWorkerPort;
  private readonly pending = new Map<number, Pending>();
  private readonly ready: Promise<void>;
  private nextId = 1;

  /**
   * @param modelUrl the model's `model.json`, on the page's origin
   * @param port a Worker running `fit.worker.ts` (default: a new one)
   */
  constructor(modelUrl: string, port?: FitWorkerPort) {
    this.port = port ?? new Worker(new URL('./solve/fit.worker.ts', import.meta.url), { type: 'module' });
    this.ready = new Promise((resolve, reject) => {
      this.port.addEventListener('message', (event) => {
        const reply = event.data;
        if (reply.type === 'ready') resolve();
        else if (reply.type === 'error' && reply.id === null)
          reject(new Error(`the fitter could not load the model: ${reply.message}`));
        else this.receive(reply);
      });
    });
    // A failed load is reported by every fit; this keeps it from also being an unhandled rejection.
    this.ready.catch(() => undefined);
    this.port.postMessage({ type: 'init', modelUrl });
  }

  /** Fits skeleton, pose, hands and expressions to `input` in the Worker. */
  async fit(input: BodyFitInput, options: FitRunOptions = {}): Promise<FitWorkerResult> {
    const { signal, onProgress, faceMesh, ...rest } = options;
    await this.ready;
    if (signal?.aborted) throw abortError();
    const id = this.nextId++;
    return new Promise<FitWorkerResult>((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      signal?.addEventListener('abort', () => this.port.postMessage({ type: 'cancel', id }), { once: true });
      this.port.postMessage({ type: 'fit', id, input, options: rest, faceMesh });
    });
  }

  /** Stops the Worker; fits in flight reject. */
  dispose(): void {
    this.port.terminate();
    for (const p of this.pending.values()) p.reject(abortError());
    this.pending.clear();
  }

  private receive(reply: FitWorkerReply): void {
    if (reply.type === 'ready' || reply.id === null) return;
    const p = this.pending.get(reply.id);
    if (!p) return;
    if (reply.type === 'progress') {
      p.onProgress?.(reply.progress);
      return;
    }
    this.pending.delete(reply.id);
    if (reply.type === 'result') p.resolve({ result: reply.result, mesh: reply.mesh });
    else p.reject(reply.cancelled ? abortError() : new Error(`the fit failed: ${reply.message}`));
  }
}

function abortError(): Error {
  const e = new Error('the fit was cancelled');
  e.name = 'AbortError';
  return e;
}
