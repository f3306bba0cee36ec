/**
 * Runs one asynchronous job at a time and, while one is in flight, keeps only the newest request: a
 * pose that changes every frame faster than an onnxruntime-web run finishes is evaluated at its latest
 * value, never queued up frame by frame, and no two runs of one session overlap.
 */
export class LatestRunner {
  private readonly job: () => Promise<void>;
  private running = false;
  private drained: Promise<void> = Promise.resolve();
  private waiting: { resolve: (ran: boolean) => void; reject: (error: unknown) => void } | null = null;

  /** @param job one run; it reads its input when it starts, so a request stages its input first */
  constructor(job: () => Promise<void>) {
    this.job = job;
  }

  /** Whether a run is in flight. */
  get busy(): boolean {
    return this.running;
  }

  /** Resolves once no run is in flight or waiting (errors go to the requests, not here). */
  settled(): Promise<void> {
    return this.drained;
  }

  /**
   * Asks for a run on the input staged now.
   * @returns true once a run that started after this request has finished; false where a later request
   *   superseded it before a run started
   * @throws (rejects with) what the run threw
   */
  request(): Promise<boolean> {
    this.waiting?.resolve(false);
    const done = new Promise<boolean>((resolve, reject) => {
      this.waiting = { resolve, reject };
    });
    if (!this.running) this.drained = this.drain();
    return done;
  }

  /** Drops the waiting request (it resolves false); the run in flight finishes. */
  cancel(): void {
    this.waiting?.resolve(false);
    this.waiting = null;
  }

  private async drain(): Promise<void> {
    this.running = true;
    while (this.waiting) {
      const { resolve, reject } = this.waiting;
      this.waiting = null;
      try {
        await this.job();
        resolve(true);
      } catch (error) {
        reject(error);
      }
    }
    this.running = false;
  }
}
