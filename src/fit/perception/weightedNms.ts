import type { Detection } from './types';

/** Intersection over union of two detections' boxes; 0 where they do not overlap (MediaPipe's `OverlapSimilarity`). */
export function intersectionOverUnion(a: Detection, b: Detection): number {
  const x0 = Math.max(a.xmin, b.xmin);
  const y0 = Math.max(a.ymin, b.ymin);
  const x1 = Math.min(a.xmin + a.width, b.xmin + b.width);
  const y1 = Math.min(a.ymin + a.height, b.ymin + b.height);
  if (x1 < x0 || y1 < y0) return 0;
  const inter = (x1 - x0) * (y1 - y0);
  const union = a.width * a.height + b.width * b.height - inter;
  return union > 0 ? inter / union : 0;
}

/**
 * MediaPipe's weighted non-maximum suppression (`NonMaxSuppressionCalculator`, `algorithm: WEIGHTED`):
 * take the best-scoring detection left, gather every remaining one whose IoU with it exceeds
 * `threshold` (itself included), and output the score-weighted mean of their boxes and keypoints
 * with the best one's score; repeat on the rest.
 * @param detections the decoded detections, any order
 * @param threshold IoU above which a detection is merged into the best one (pose detector: 0.3)
 * @returns the merged detections, best score first
 */
export function weightedNms(detections: readonly Detection[], threshold: number): Detection[] {
  let remaining = detections.map((d, i) => ({ d, i })).sort((p, q) => q.d.score - p.d.score || p.i - q.i);
  const out: Detection[] = [];
  while (remaining.length > 0) {
    const best = remaining[0].d;
    const merged: Detection[] = [];
    const rest: typeof remaining = [];
    for (const entry of remaining) {
      if (intersectionOverUnion(entry.d, best) > threshold) merged.push(entry.d);
      else rest.push(entry);
    }
    out.push(weightedMean(best, merged));
    // Best is always merged with itself unless its box is degenerate: then stop, as MediaPipe does.
    if (rest.length === remaining.length) break;
    remaining = rest;
  }
  return out;
}

function weightedMean(best: Detection, merged: readonly Detection[]): Detection {
  if (merged.length === 0) return { ...best, keypoints: best.keypoints.slice() };
  let total = 0;
  let x0 = 0;
  let y0 = 0;
  let x1 = 0;
  let y1 = 0;
  const keypoints = new Float32Array(best.keypoints.length);
  for (const d of merged) {
    const s = d.score;
    total += s;
    x0 += d.xmin * s;
    y0 += d.ymin * s;
    x1 += (d.xmin + d.width) * s;
    y1 += (d.ymin + d.height) * s;
    for (let k = 0; k < keypoints.length; k++) keypoints[k] += d.keypoints[k] * s;
  }
  for (let k = 0; k < keypoints.length; k++) keypoints[k] /= total;
  const xmin = x0 / total;
  const ymin = y0 / total;
  return { score: best.score, xmin, ymin, width: x1 / total - xmin, height: y1 / total - ymin, keypoints };
}
