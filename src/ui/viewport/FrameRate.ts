/** How far back {@link FrameRate} counts, ms. */
const WINDOW_MS = 1000;

/** Frames drawn in the last second and their mean draw time. */
export class FrameRate {
  /** `[n]` end time of each recent frame, ms, oldest first. */
  private readonly ends: number[] = [];
  /** `[n]` draw time of each recent frame, ms. */
  private readonly draws: number[] = [];

  /**
   * Records a frame.
   * @param endedAt `performance.now()` at its end, ms
   * @param drawMs its draw's CPU time, ms
   */
  add(endedAt: number, drawMs: number): void {
    this.ends.push(endedAt);
    this.draws.push(drawMs);
  }

  /** Frames that ended within the last second before `now`, and their mean draw time (ms; 0 with none). */
  read(now: number): { fps: number; drawMs: number } {
    while (this.ends.length > 0 && this.ends[0] <= now - WINDOW_MS) {
      this.ends.shift();
      this.draws.shift();
    }
    const n = this.ends.length;
    const sum = this.draws.reduce((a, b) => a + b, 0);
    return { fps: n, drawMs: n > 0 ? sum / n : 0 };
  }
}
