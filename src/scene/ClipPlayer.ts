import type { BodyParameters } from '../model/BodyParameters';
import type { MotionClip } from '../model/poses/MotionClip';

/** Schedules one call on the next display frame; returns a handle for {@link ClipPlayerClock.cancel}. */
export interface ClipPlayerClock {
  /** Like `requestAnimationFrame`: calls `callback` with a time in milliseconds. */
  request(callback: (nowMs: number) => void): number;
  /** Like `cancelAnimationFrame`. */
  cancel(handle: number): void;
}

/** The longest time one display frame advances the clip, seconds. */
export const MAX_FRAME_SECONDS = 1;

const ANIMATION_FRAMES: ClipPlayerClock = {
  request: (callback) => requestAnimationFrame(callback),
  cancel: (handle) => cancelAnimationFrame(handle),
};

/**
 * Plays a {@link MotionClip} on a body: on every display frame while playing it advances the clip's
 * time by the frame's duration × `speed` and sets the body's pose and root translation through
 * `params.setParams` (so the correctives' MLP and the redraw follow as for any pose edit). At the end
 * it wraps round when `loop` is on, else stops on the last frame. The translation is the clip's offset
 * from its first frame added to where the body stood when the clip was loaded; `inPlace` keeps only
 * its height.
 */
export class ClipPlayer {
  /** Playback rate, 1 = the clip's own speed. */
  speed = 1;
  /** Wrap round at the end (else stop there). */
  loop = true;
  /** Keep the body where it stands: only the clip's vertical root motion is applied. */
  inPlace = true;
  /** Called after each change of time (playing, seeking, stopping at the end). */
  onChange: (() => void) | null = null;
  private readonly params: BodyParameters;
  private readonly clock: ClipPlayerClock;
  private clip: MotionClip | null = null;
  private seconds = 0;
  private handle: number | null = null;
  private last: number | null = null;
  private readonly rotations: Float32Array;
  private readonly offset = new Float32Array(3);
  private readonly origin = new Float32Array(3);

  /**
   * @param params the body's parameters, which playback writes
   * @param clock display-frame scheduling (default `requestAnimationFrame`; tests pass their own)
   */
  constructor(params: BodyParameters, clock: ClipPlayerClock = ANIMATION_FRAMES) {
    this.params = params;
    this.clock = clock;
    this.rotations = new Float32Array(params.rotations.length);
  }

  /** The clip loaded, or null. */
  get current(): MotionClip | null {
    return this.clip;
  }

  /** The clip's time, seconds. */
  get time(): number {
    return this.seconds;
  }

  /** Whether it is playing. */
  get playing(): boolean {
    return this.handle !== null;
  }

  /** Loads `clip` (paused at its start, shown on the body); where the body stands now is its origin. */
  load(clip: MotionClip): void {
    this.pause();
    this.clip = clip;
    this.origin.set(this.params.translation);
    this.seek(0);
  }

  /** Starts or resumes playing (from the start when it had stopped at the end without looping). */
  play(): void {
    if (!this.clip || this.handle !== null) return;
    if (!this.loop && this.seconds >= this.clip.duration) this.seconds = 0;
    this.last = null;
    this.handle = this.clock.request(this.tick);
  }

  /** Pauses; the body keeps the pose of the current time. */
  pause(): void {
    if (this.handle !== null) this.clock.cancel(this.handle);
    this.handle = null;
    this.last = null;
  }

  /** Jumps to `seconds` (clamped to the clip) and shows that pose. */
  seek(seconds: number): void {
    if (!this.clip) return;
    this.seconds = Math.min(Math.max(seconds, 0), this.clip.duration);
    this.show();
  }

  /** Stops and puts the body back where it stood when the clip was loaded (its pose stays). */
  dispose(): void {
    this.pause();
    if (this.clip) this.params.setTranslation(this.origin);
    this.clip = null;
  }

  private readonly tick = (nowMs: number): void => {
    const clip = this.clip;
    if (!clip) return;
    // The first frame after play() only starts the clock, and a frame counts at most MAX_FRAME_SECONDS:
    // a slow renderer drops frames but keeps the clip's pace, a tab back from the background does not jump.
    const dt = this.last === null ? 0 : Math.min((nowMs - this.last) / 1000, MAX_FRAME_SECONDS);
    this.last = nowMs;
    let t = this.seconds + dt * this.speed;
    let ended = false;
    if (t > clip.duration) {
      if (this.loop && clip.duration > 0) t %= clip.duration;
      else {
        t = clip.duration;
        ended = true;
      }
    }
    this.seconds = t;
    this.show();
    this.handle = ended ? null : this.clock.request(this.tick);
    if (ended) this.onChange?.();
  };

  private show(): void {
    const clip = this.clip;
    if (!clip) return;
    clip.sample(this.seconds, this.rotations, this.offset);
    const o = this.origin;
    const translation = this.inPlace
      ? [o[0], o[1] + this.offset[1], o[2]]
      : [o[0] + this.offset[0], o[1] + this.offset[1], o[2] + this.offset[2]];
    this.params.setParams({ pose: { rotations: this.rotations, translation } });
    this.onChange?.();
  }
}
