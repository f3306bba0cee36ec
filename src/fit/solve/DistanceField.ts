import { signedDistance } from './distanceTransform';

/** A person mask as the solver takes it. */
export interface MaskImage {
  /** Width, pixels. */
  width: number;
  /** Height, pixels. */
  height: number;
  /**
   * `[H,W]` row-major: probabilities in [0, 1] (Float32Array), or in 0..255 (Uint8Array, value / 255).
   * A pixel with probability ≥ ½ is the person's.
   */
  data: Float32Array | Uint8Array;
}

/**
 * The signed distance to a person mask's outline (`signedDistance`: positive outside the person,
 * negative inside, pixels of the mask), sampled bilinearly between pixel centres with its gradient.
 * Coordinates are continuous mask pixels, origin at the top-left corner of the top-left pixel.
 */
export class DistanceField {
  /** Width, mask pixels. */
  readonly width: number;
  /** Height, mask pixels. */
  readonly height: number;
  /** `[H,W]` row-major the person's pixels (1) and the rest (0). */
  readonly inside: Uint8Array;
  /** `[H,W]` row-major signed distance at the pixel centres, mask pixels. */
  readonly values: Float32Array;
  /** The larger side of the box around the person's pixels, mask pixels. */
  readonly personSize: number;

  private constructor(width: number, height: number, inside: Uint8Array) {
    this.width = width;
    this.height = height;
    this.inside = inside;
    this.values = signedDistance(inside, width, height);
    let [x0, y0, x1, y1] = [width, height, -1, -1];
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        if (!inside[y * width + x]) continue;
        x0 = Math.min(x0, x);
        x1 = Math.max(x1, x);
        y0 = Math.min(y0, y);
        y1 = Math.max(y1, y);
      }
    }
    this.personSize = Math.max(x1 - x0 + 1, y1 - y0 + 1, 0);
  }

  /**
   * The field of `mask`, thresholded at ½.
   * @throws Error naming what is wrong: a size that is not a positive integer (or under 2 pixels), the
   *   wrong number of values, a value that is not a finite probability, no person pixel or no other
   */
  static fromMask(mask: MaskImage): DistanceField {
    const { width, height, data } = mask;
    if (!Number.isInteger(width) || !Number.isInteger(height) || width < 2 || height < 2) {
      throw new Error(`mask: the size must be integers of at least 2 pixels, got ${width}×${height}`);
    }
    if (!(data instanceof Float32Array || data instanceof Uint8Array)) {
      throw new Error('mask: data must be a Float32Array of probabilities or a Uint8Array of 0..255');
    }
    if (data.length !== width * height) {
      throw new Error(`mask: data has ${data.length} values, expected ${width}×${height} = ${width * height}`);
    }
    const inside = new Uint8Array(width * height);
    const threshold = data instanceof Uint8Array ? 127.5 : 0.5;
    let count = 0;
    for (let i = 0; i < data.length; i++) {
      const p = data[i];
      if (!(p >= 0 && p <= (data instanceof Uint8Array ? 255 : 1))) {
        throw new Error(`mask: data[${i}] is ${p}, not a probability`);
      }
      inside[i] = p >= threshold ? 1 : 0;
      count += inside[i];
    }
    if (count === 0) throw new Error('mask: no pixel is the person (every probability is below 0.5)');
    if (count === inside.length) throw new Error('mask: every pixel is the person; the mask has no outline');
    return new DistanceField(width, height, inside);
  }

  /**
   * The signed distance at (u, v) bilinearly from the four nearest pixel centres (extrapolated linearly
   * beyond the outer centres), and into `gradient` `[2]` its derivative in u and v when given.
   */
  sample(u: number, v: number, gradient?: Float64Array): number {
    const W = this.width;
    const x = u - 0.5;
    const y = v - 0.5;
    const i = Math.min(Math.max(Math.floor(x), 0), W - 2);
    const j = Math.min(Math.max(Math.floor(y), 0), this.height - 2);
    const fx = x - i;
    const fy = y - j;
    const d = this.values;
    const a = d[j * W + i];
    const b = d[j * W + i + 1];
    const c = d[(j + 1) * W + i];
    const e = d[(j + 1) * W + i + 1];
    if (gradient) {
      gradient[0] = (1 - fy) * (b - a) + fy * (e - c);
      gradient[1] = (1 - fx) * (c - a) + fx * (e - b);
    }
    return (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * e);
  }

  /** Whether (u, v) lies at least `margin` pixels inside the image (a body cut by the frame has no outline there). */
  contains(u: number, v: number, margin = 1): boolean {
    return u >= margin && v >= margin && u <= this.width - margin && v <= this.height - margin;
  }
}
