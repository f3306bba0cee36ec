import type { BodyMeasurer, Measurements } from '../../measure/BodyMeasurer';
import type { Body } from '../../scene/Body';

/** The least time [ms] between two measurements while a slider is dragged. */
export const MEASURE_INTERVAL_MS = 150;

/** One measurement, with what it cost on this page's thread. */
export interface TimedMeasurements {
  /** The body's measurements (metres). */
  values: Measurements;
  /** Wall time of the measurement [ms]: the rest-pose evaluation on the CPU and the girths' scans. */
  milliseconds: number;
}

/**
 * Keeps a body's measurements current: after each evaluation of the body that changed its surface or
 * skeleton (a pose, translation or expression edit changes no measurement), it measures again, at most
 * once per {@link MEASURE_INTERVAL_MS} and once more after the last change, so that dragging a slider
 * stays smooth. Call {@link LiveMeasurements.dispose} to stop.
 */
export class LiveMeasurements {
  private readonly body: Body;
  private readonly measurer: BodyMeasurer;
  private readonly onMeasured: (m: TimedMeasurements) => void;
  private readonly onError: (error: unknown) => void;
  private seen = { surface: -1, skeleton: -1 };
  private last = Number.NEGATIVE_INFINITY;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private readonly listener = () => this.schedule();

  /**
   * Measures `body` now and after every change.
   * @param onError called when a measurement fails (the last one stays shown)
   */
  constructor(
    body: Body,
    measurer: BodyMeasurer,
    onMeasured: (m: TimedMeasurements) => void,
    onError: (error: unknown) => void,
  ) {
    this.body = body;
    this.measurer = measurer;
    this.onMeasured = onMeasured;
    this.onError = onError;
    body.addEventListener('evaluated', this.listener);
    this.measureNow();
  }

  /** Measures at once (after "Set … to", say), whatever changed. */
  measureNow(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    const { surface, skeleton } = this.body.params.revisions;
    this.seen = { surface, skeleton };
    this.last = performance.now();
    try {
      const values = this.measurer.measure(this.body.params);
      this.onMeasured({ values, milliseconds: performance.now() - this.last });
    } catch (error) {
      this.onError(error);
    }
  }

  /** Stops listening; a pending measurement is dropped. */
  dispose(): void {
    this.body.removeEventListener('evaluated', this.listener);
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  private schedule(): void {
    const { surface, skeleton } = this.body.params.revisions;
    if (surface === this.seen.surface && skeleton === this.seen.skeleton) return;
    if (this.timer !== null) return;
    const wait = Math.max(0, this.last + MEASURE_INTERVAL_MS - performance.now());
    this.timer = setTimeout(() => this.measureNow(), wait);
  }
}
