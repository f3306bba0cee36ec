/** What went wrong in perception, for the UI to word and act on. */
export type PerceptionErrorCode =
  /** A model file could not be fetched (404, network, another origin). */
  | 'model-missing'
  /** A model file was fetched but onnxruntime-web cannot load it. */
  | 'model-corrupt'
  /** A model loads but its input or outputs are not the shapes the pipeline decodes. */
  | 'model-mismatch'
  /** The image is empty, not RGBA, or cannot be read. */
  | 'bad-image'
  /** The detector found nobody, or the landmark model says the crop holds no person. */
  | 'no-person'
  /** The caller's signal aborted the run. */
  | 'cancelled';

/** A perception failure with a code and, for `no-person`, the best score that was seen. */
export class PerceptionError extends Error {
  /** Kind of failure. */
  readonly code: PerceptionErrorCode;
  /** For `no-person`: the highest detector score (or the landmark model's presence) found, in [0,1]. */
  readonly bestScore?: number;

  /**
   * @param code kind of failure
   * @param message what and why, naming the file or the figure
   * @param bestScore for `no-person`, the best score seen
   */
  constructor(code: PerceptionErrorCode, message: string, bestScore?: number) {
    super(message);
    this.name = 'PerceptionError';
    this.code = code;
    if (bestScore !== undefined) this.bestScore = bestScore;
  }
}

/**
 * Throws a `cancelled` {@link PerceptionError} when `signal` has aborted. With a signal it first
 * lets the event loop run one task: onnxruntime's wasm runs resolve without one, and a Worker sees
 * the page's "cancel" message only between tasks.
 */
export async function throwIfCancelled(signal: AbortSignal | undefined, stage: string): Promise<void> {
  if (!signal) return;
  await new Promise((resolve) => setTimeout(resolve, 0));
  if (signal.aborted) throw new PerceptionError('cancelled', `perception cancelled before ${stage}`);
}
