import type { MaskImage } from './DistanceField';

/**
 * A person mask shrunk for the solver, so that posting it to the Worker stays cheap: when its longer
 * side exceeds `maxSide`, a box average onto w = round(W/k) × h = round(H/k) pixels, k = ⌈max(W, H) /
 * maxSide⌉, each photo pixel counted in the mask pixel its centre falls in (so the solver's map
 * u_mask = u·w/W holds exactly), as 0..255 bytes; otherwise the probabilities as bytes.
 * @param probabilities `[H,W]` row-major in [0, 1] (perception's mask)
 * @throws Error when it does not have width·height values
 */
export function shrinkMask(probabilities: Float32Array, width: number, height: number, maxSide = 640): MaskImage {
  if (probabilities.length !== width * height) {
    throw new Error(`shrinkMask: the mask has ${probabilities.length} values, expected ${width}×${height}`);
  }
  const k = Math.max(1, Math.ceil(Math.max(width, height) / maxSide));
  const w = Math.max(2, Math.round(width / k));
  const h = Math.max(2, Math.round(height / k));
  const sums = new Float64Array(w * h);
  const counts = new Uint32Array(w * h);
  const column = Int32Array.from({ length: width }, (_, x) => Math.min(w - 1, Math.floor(((x + 0.5) * w) / width)));
  for (let y = 0; y < height; y++) {
    const row = Math.min(h - 1, Math.floor(((y + 0.5) * h) / height)) * w;
    for (let x = 0; x < width; x++) {
      const p = probabilities[y * width + x];
      sums[row + column[x]] += Number.isFinite(p) ? Math.min(1, Math.max(0, p)) : 0;
      counts[row + column[x]]++;
    }
  }
  const data = Uint8Array.from(sums, (s, i) => (counts[i] ? Math.round((255 * s) / counts[i]) : 0));
  return { width: w, height: h, data };
}
