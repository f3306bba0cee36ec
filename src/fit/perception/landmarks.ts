import { sigmoid } from './decodeDetections';
import type { LetterboxPadding, NormalizedRect } from './types';

/**
 * Landmark post-processing of MediaPipe's landmark graphs: `TensorsToLandmarksCalculator`,
 * `RefineLandmarksFromHeatmapCalculator`, `LandmarkLetterboxRemovalCalculator`,
 * `LandmarkProjectionCalculator` and `WorldLandmarkProjectionCalculator`. Landmark arrays are
 * `[N,5]` row-major: x, y (normalised), z (relative depth, in the same unit as x), visibility,
 * presence (both probabilities; 0 where the model has none).
 */

/** Values per landmark in the arrays of this module. */
export const LANDMARK_STRIDE = 5;

/** Options of {@link decodeLandmarks}. */
export interface LandmarkDecodeOptions {
  /** Landmarks in the tensor. */
  count: number;
  /** Values per landmark in the tensor (pose: 5, hand and face: 3). */
  valuesPerLandmark: number;
  /** Divisor of x and z (the model's input width, pixels); 1 for world landmarks. */
  inputWidth: number;
  /** Divisor of y. */
  inputHeight: number;
  /** Further divisor of z (`normalize_z`; hand model: 0.4, default 1). */
  normalizeZ?: number;
}

/**
 * Raw landmark tensor → landmarks normalised to the crop: x/W, y/H, z/W/normalizeZ; visibility and presence
 * through the sigmoid where the tensor has them (`visibility_activation: SIGMOID`).
 * @param raw `[count, valuesPerLandmark]` row-major
 * @returns `[count,5]` row-major
 */
export function decodeLandmarks(raw: Float32Array, options: LandmarkDecodeOptions): Float32Array {
  const { count, valuesPerLandmark: v, inputWidth, inputHeight } = options;
  const zScale = inputWidth * (options.normalizeZ ?? 1);
  if (raw.length !== count * v) {
    throw new Error(`decodeLandmarks: ${count} landmarks × ${v} values need ${count * v} floats, got ${raw.length}`);
  }
  const out = new Float32Array(count * LANDMARK_STRIDE);
  for (let i = 0; i < count; i++) {
    const o = i * LANDMARK_STRIDE;
    out[o] = raw[i * v] / inputWidth;
    out[o + 1] = raw[i * v + 1] / inputHeight;
    out[o + 2] = raw[i * v + 2] / zScale;
    out[o + 3] = v > 3 ? sigmoid(raw[i * v + 3]) : 0;
    out[o + 4] = v > 4 ? sigmoid(raw[i * v + 4]) : 0;
  }
  return out;
}

/** Options of {@link refineFromHeatmap} (`RefineLandmarksFromHeatmapCalculatorOptions`). */
export interface HeatmapRefineOptions {
  /** Side of the window around each landmark, heatmap cells (pose: 7). */
  kernelSize: number;
  /** A landmark moves only where its window's peak confidence reaches this (proto default 0.5). */
  minConfidence: number;
}

/** `poselandmarkbyroicpu__…__RefineLandmarksFromHeatmapCalculator`. */
export const POSE_HEATMAP_REFINE: HeatmapRefineOptions = { kernelSize: 7, minConfidence: 0.5 };

/**
 * Moves each landmark to the confidence-weighted mean of the heatmap cells in a window around it
 * (confidence = sigmoid of the raw heatmap), in place. Landmarks whose cell is outside the heatmap
 * keep their place.
 * @param landmarks `[N,5]` row-major, normalised to the crop; modified
 * @param heatmap `[h,w,C]` row-major (NHWC without the batch), raw logits, C ≥ N
 */
export function refineFromHeatmap(
  landmarks: Float32Array,
  heatmap: Float32Array,
  h: number,
  w: number,
  channels: number,
  options: HeatmapRefineOptions,
): void {
  const n = landmarks.length / LANDMARK_STRIDE;
  if (heatmap.length !== h * w * channels || channels < n) {
    throw new Error(
      `refineFromHeatmap: a ${h}×${w}×${channels} heatmap for ${n} landmarks has ${heatmap.length} values`,
    );
  }
  const half = (options.kernelSize - 1) >> 1;
  for (let k = 0; k < n; k++) {
    const o = k * LANDMARK_STRIDE;
    const col = Math.trunc(landmarks[o] * w);
    const row = Math.trunc(landmarks[o + 1] * h);
    if (col < 0 || col >= w || row < 0 || row >= h) continue;
    let sum = 0;
    let peak = 0;
    let wx = 0;
    let wy = 0;
    for (let r = Math.max(0, row - half); r < Math.min(h, row + half + 1); r++) {
      for (let c = Math.max(0, col - half); c < Math.min(w, col + half + 1); c++) {
        const conf = sigmoid(heatmap[(r * w + c) * channels + k]);
        sum += conf;
        peak = Math.max(peak, conf);
        wx += c * conf;
        wy += r * conf;
      }
    }
    if (peak >= options.minConfidence && sum > 0) {
      landmarks[o] = wx / w / sum;
      landmarks[o + 1] = wy / h / sum;
    }
  }
}

/** Maps landmarks from a letterboxed crop's frame to the unpadded rectangle's, in place. */
export function removeLandmarkLetterbox(landmarks: Float32Array, padding: LetterboxPadding): void {
  const sx = 1 - padding.left - padding.right;
  const sy = 1 - padding.top - padding.bottom;
  for (let o = 0; o < landmarks.length; o += LANDMARK_STRIDE) {
    landmarks[o] = (landmarks[o] - padding.left) / sx;
    landmarks[o + 1] = (landmarks[o + 1] - padding.top) / sy;
    landmarks[o + 2] /= sx;
  }
}

/**
 * Landmarks normalised to a rotated rectangle → normalised to the image, in place. As MediaPipe
 * does, the rotation is applied in normalised coordinates and z is scaled like x.
 */
export function projectLandmarks(landmarks: Float32Array, rect: NormalizedRect): void {
  const cos = Math.cos(rect.rotation);
  const sin = Math.sin(rect.rotation);
  for (let o = 0; o < landmarks.length; o += LANDMARK_STRIDE) {
    const x = landmarks[o] - 0.5;
    const y = landmarks[o + 1] - 0.5;
    landmarks[o] = (cos * x - sin * y) * rect.width + rect.xCenter;
    landmarks[o + 1] = (sin * x + cos * y) * rect.height + rect.yCenter;
    landmarks[o + 2] *= rect.width;
  }
}

/**
 * World landmarks (metres, the crop's axes) turned by the rectangle's rotation into the image's axes.
 * @param world `[N,3]` row-major, metres; modified
 */
export function projectWorldLandmarks(world: Float32Array, rect: NormalizedRect): void {
  const cos = Math.cos(rect.rotation);
  const sin = Math.sin(rect.rotation);
  for (let o = 0; o < world.length; o += 3) {
    const x = world[o];
    const y = world[o + 1];
    world[o] = cos * x - sin * y;
    world[o + 1] = sin * x + cos * y;
  }
}
