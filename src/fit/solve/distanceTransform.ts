/**
 * Exact Euclidean distance transforms of binary images (Felzenszwalb and Huttenlocher, "Distance
 * Transforms of Sampled Functions", 2012): the squared distance is separable, so a 1D lower envelope
 * of parabolas along every column, then along every row, gives it exactly in O(W·H).
 */

/**
 * 1D squared distance transform of `f` (length n, sampled at stride `stride` from `offset`), in place:
 * d(p) = min_q (p − q)² + f(q). `v`, `z` and `d` are scratch of length ≥ n, n + 1 and n.
 */
function transform1d(
  f: Float64Array,
  offset: number,
  stride: number,
  n: number,
  v: Int32Array,
  z: Float64Array,
  d: Float64Array,
): void {
  let k = 0;
  v[0] = 0;
  z[0] = Number.NEGATIVE_INFINITY;
  z[1] = Number.POSITIVE_INFINITY;
  // Infinite samples (no seed yet) have no parabola: skip them until the first finite one.
  let first = -1;
  for (let q = 0; q < n; q++) {
    if (Number.isFinite(f[offset + q * stride])) {
      first = q;
      break;
    }
  }
  if (first < 0) return;
  v[0] = first;
  for (let q = first + 1; q < n; q++) {
    const fq = f[offset + q * stride];
    if (!Number.isFinite(fq)) continue;
    let s = 0;
    for (;;) {
      const r = v[k];
      s = (fq + q * q - (f[offset + r * stride] + r * r)) / (2 * (q - r));
      if (s > z[k]) break;
      k--;
    }
    k++;
    v[k] = q;
    z[k] = s;
    z[k + 1] = Number.POSITIVE_INFINITY;
  }
  k = 0;
  for (let q = 0; q < n; q++) {
    while (z[k + 1] < q) k++;
    const r = v[k];
    d[q] = (q - r) * (q - r) + f[offset + r * stride];
  }
  for (let q = 0; q < n; q++) f[offset + q * stride] = d[q];
}

/**
 * Squared Euclidean distance, in pixels², from every pixel of a `width`×`height` image to the nearest
 * pixel where `seed` is true (0 there); +∞ everywhere when no pixel is a seed.
 * @param seed `[H,W]` row-major, nonzero = seed
 * @returns `[H,W]` row-major squared distances
 * @throws Error when `seed` does not have width·height values or a size is not a positive integer
 */
export function squaredDistanceTransform(seed: ArrayLike<number>, width: number, height: number): Float64Array {
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) {
    throw new Error(`distanceTransform: the size must be positive integers, got ${width}×${height}`);
  }
  if (seed.length !== width * height) {
    throw new Error(`distanceTransform: the image has ${seed.length} values, expected ${width}×${height}`);
  }
  const f = new Float64Array(width * height);
  for (let i = 0; i < f.length; i++) f[i] = seed[i] ? 0 : Number.POSITIVE_INFINITY;
  const n = Math.max(width, height);
  const v = new Int32Array(n);
  const z = new Float64Array(n + 1);
  const d = new Float64Array(n);
  for (let x = 0; x < width; x++) transform1d(f, x, width, height, v, z, d);
  for (let y = 0; y < height; y++) transform1d(f, y * width, 1, width, v, z, d);
  return f;
}

/**
 * Signed distance to the outline of a binary mask, pixels, at pixel centres: +(distance to the nearest
 * inside pixel) − ½ outside, −(distance to the nearest outside pixel) + ½ inside, so that bilinear
 * interpolation crosses zero on the pixel edges between them.
 * @param inside `[H,W]` row-major, nonzero = inside
 * @returns `[H,W]` row-major, pixels; ±∞ when the mask is empty or full
 */
export function signedDistance(inside: ArrayLike<number>, width: number, height: number): Float32Array {
  const toInside = squaredDistanceTransform(inside, width, height);
  const outside = new Uint8Array(width * height);
  for (let i = 0; i < outside.length; i++) outside[i] = inside[i] ? 0 : 1;
  const toOutside = squaredDistanceTransform(outside, width, height);
  const out = new Float32Array(width * height);
  for (let i = 0; i < out.length; i++) {
    out[i] = inside[i] ? 0.5 - Math.sqrt(toOutside[i]) : Math.sqrt(toInside[i]) - 0.5;
  }
  return out;
}
