import { PerceptionError } from './PerceptionError';
import type {
  PerceiveOptions,
  PerceptionConfig,
  PerceptionRequest,
  PerceptionResponse,
  PerceptionResult,
  PerceptionStage,
} from './protocol';
import type { RgbaImage } from './types';

/** The part of a `Worker` the client uses (a real one, or a stand-in in tests). */
export interface PerceptionPort {
  postMessage(message: PerceptionRequest, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<PerceptionResponse>) => void): void;
  terminate(): void;
}

/** Options of {@link PerceptionClient.perceive}. */
export interface PerceiveRunOptions extends PerceiveOptions {
  /** Cancels the run: the promise rejects with a `cancelled` {@link PerceptionError}. */
  signal?: AbortSignal;
  /** Stage and fraction (0 to 1) of the run as the Worker reaches them. */
  onProgress?: (stage: PerceptionStage, fraction: number) => void;
}

interface Pending {
  resolve: (r: PerceptionResult) => void;
  reject: (e: Error) => void;
  onProgress?: PerceiveRunOptions['onProgress'];
}

/** Where the app serves the perception models: `<BASE_URL>models/perception/` on its own origin. */
export function defaultModelsBase(): URL {
  return new URL(`${import.meta.env.BASE_URL}models/perception/`, globalThis.location.href);
}

/**
 * The page's side of perception: starts the Worker, sends it images, and resolves each run with
 * its {@link PerceptionResult} or rejects it with a {@link PerceptionError}. The models are fetched by the
 * Worker on the first run only, so that nothing is downloaded until the user starts a fit.
 */
export class PerceptionClient {
  private readonly port: PerceptionPort;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;

  /**
   * @param config where the files are (default: the app's own `models/perception/` and `ort/`)
   * @param port a Worker running `perception.worker.ts` (default: a new one)
   * @throws Error when a folder is on another origin than the page
   */
  constructor(config: Partial<PerceptionConfig> = {}, port?: PerceptionPort) {
    const modelsBase = config.modelsBase ?? defaultModelsBase().href;
    for (const url of [modelsBase, config.ortBase]) {
      if (url && new URL(url).origin !== globalThis.location.origin) {
        throw new Error(`PerceptionClient: ${url} is not on this page's origin ${globalThis.location.origin}`);
      }
    }
    this.port = port ?? new Worker(new URL('./perception.worker.ts', import.meta.url), { type: 'module' });
    this.port.addEventListener('message', (event) => this.receive(event.data));
    this.port.postMessage({ type: 'configure', config: { ...config, modelsBase } }, []);
  }

  /**
   * Detects the people in `image` and the pose of one of them, in the Worker, and its hands and face
   * where asked. An `ImageBitmap` is transferred (unusable here afterwards); RGBA bytes are copied.
   */
  perceive(image: ImageBitmap | RgbaImage, options: PerceiveRunOptions = {}): Promise<PerceptionResult> {
    const { signal, onProgress, ...perceive } = options;
    if (signal?.aborted)
      return Promise.reject(new PerceptionError('cancelled', 'perception cancelled before it started'));
    const id = this.nextId++;
    return new Promise<PerceptionResult>((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      signal?.addEventListener('abort', () => this.port.postMessage({ type: 'cancel', id }, []), { once: true });
      const transfer = 'data' in image ? [] : [image];
      this.port.postMessage({ type: 'perceive', id, image, options: perceive }, transfer);
    });
  }

  /** Stops the Worker; runs in flight reject with `cancelled`. */
  dispose(): void {
    this.port.terminate();
    for (const p of this.pending.values()) p.reject(new PerceptionError('cancelled', 'perception stopped'));
    this.pending.clear();
  }

  private receive(message: PerceptionResponse): void {
    const p = this.pending.get(message.id);
    if (!p) return;
    if (message.type === 'progress') {
      p.onProgress?.(message.stage, message.fraction);
      return;
    }
    this.pending.delete(message.id);
    if (message.type === 'result') p.resolve(message.result);
    else if (message.code === 'internal') p.reject(new Error(`perception failed: ${message.message}`));
    else p.reject(new PerceptionError(message.code, message.message, message.bestScore));
  }
}
