import type { ClipEntry, ClipManifest } from './clipManifest';
import { PoseError } from './jointRotations';

/**
 * One retargeted motion clip, decoded from its shipped int16 codes (docs/pose.md, "Clip files"): the
 * pose `[J,3]` and root offset `[3]` of any frame, or of any time between frames (linear, along the
 * shorter way round for angles).
 */
export class MotionClip {
  /** The manifest's entry. */
  readonly entry: ClipEntry;
  /** Frames per second. */
  readonly fps: number;
  /** F frames. */
  readonly frames: number;
  private readonly codes: Int16Array;
  private readonly joints: number;
  private readonly angleStep: number;
  private readonly translationStep: number;

  private constructor(manifest: ClipManifest, entry: ClipEntry, codes: Int16Array) {
    this.entry = entry;
    this.fps = manifest.fps;
    this.frames = entry.frames;
    this.codes = codes;
    this.joints = manifest.joints.length;
    this.angleStep = manifest.angleStep;
    this.translationStep = manifest.translationStep;
  }

  /**
   * Decodes a clip file's bytes.
   * @param bytes little-endian int16: `[F,C]` angle codes, then `[F,3]` translation codes
   * @throws PoseError when the byte count is not F·(C+3)·2
   */
  static fromBytes(manifest: ClipManifest, entry: ClipEntry, bytes: ArrayBuffer): MotionClip {
    const expected = entry.frames * (entry.channels.length + 3) * 2;
    if (bytes.byteLength !== expected) {
      throw new PoseError(
        `clip ${entry.id}: ${entry.file} has ${bytes.byteLength} bytes, ${entry.frames} frames of ${entry.channels.length} channels need ${expected}`,
      );
    }
    const view = new DataView(bytes);
    const codes = new Int16Array(bytes.byteLength / 2);
    for (let i = 0; i < codes.length; i++) codes[i] = view.getInt16(i * 2, true);
    return new MotionClip(manifest, entry, codes);
  }

  /** Length in seconds, from the first frame to the last. */
  get duration(): number {
    return (this.frames - 1) / this.fps;
  }

  /**
   * Writes frame `f`'s pose.
   * @param rotations out `[J,3]` XYZ Euler radians (channels the clip does not move are 0)
   * @param translation out `[3]` metres: the root's offset from the clip's first frame
   */
  frame(f: number, rotations: Float32Array | Float64Array, translation: Float32Array | Float64Array): void {
    if (!Number.isInteger(f) || f < 0 || f >= this.frames) {
      throw new PoseError(`clip ${this.entry.id}: no frame ${f} (it has ${this.frames})`);
    }
    this.checkOut(rotations);
    rotations.fill(0);
    const C = this.entry.channels.length;
    this.entry.channels.forEach(([j, k], c) => {
      rotations[j * 3 + k] = this.codes[f * C + c] * this.angleStep;
    });
    const t = this.frames * C + f * 3;
    for (let k = 0; k < 3; k++) translation[k] = this.codes[t + k] * this.translationStep;
  }

  /**
   * Writes the pose at `time` seconds, clamped to [0, {@link MotionClip.duration}], interpolated
   * linearly between the two nearest frames (angles the shorter way round, so a root turning through
   * ±180° does not spin back).
   * @param rotations out `[J,3]` XYZ Euler radians
   * @param translation out `[3]` metres from the first frame
   */
  sample(time: number, rotations: Float32Array | Float64Array, translation: Float32Array | Float64Array): void {
    if (!Number.isFinite(time)) throw new PoseError(`clip ${this.entry.id}: time ${time} is not a finite number`);
    this.checkOut(rotations);
    const at = Math.min(Math.max(time * this.fps, 0), this.frames - 1);
    const f0 = Math.floor(at);
    const f1 = Math.min(f0 + 1, this.frames - 1);
    const w = at - f0;
    const C = this.entry.channels.length;
    rotations.fill(0);
    this.entry.channels.forEach(([j, k], c) => {
      const a = this.codes[f0 * C + c] * this.angleStep;
      let d = this.codes[f1 * C + c] * this.angleStep - a;
      if (d > Math.PI) d -= 2 * Math.PI;
      else if (d < -Math.PI) d += 2 * Math.PI;
      let v = a + w * d;
      if (v > Math.PI) v -= 2 * Math.PI;
      else if (v < -Math.PI) v += 2 * Math.PI;
      rotations[j * 3 + k] = v;
    });
    const t = this.frames * C;
    for (let k = 0; k < 3; k++) {
      const a = this.codes[t + f0 * 3 + k];
      translation[k] = (a + w * (this.codes[t + f1 * 3 + k] - a)) * this.translationStep;
    }
  }

  private checkOut(rotations: ArrayLike<number>): void {
    if (rotations.length !== this.joints * 3) {
      throw new PoseError(
        `clip ${this.entry.id}: rotations have ${rotations.length} values, ${this.joints} joints need ${this.joints * 3}`,
      );
    }
  }
}
