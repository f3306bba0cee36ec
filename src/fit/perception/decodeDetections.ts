import type { Detection } from './types';

/**
 * Box and keypoint decoding as MediaPipe's `TensorsToDetectionsCalculator` does it for a one-class
 * SSD detector. The options are the calculator's proto fields.
 */

/** The fields of `TensorsToDetectionsCalculatorOptions` that the shipped detectors use. */
export interface DetectionDecoderOptions {
  /** Anchors (rows of the outputs). */
  numBoxes: number;
  /** Values per row of the box tensor. */
  numCoords: number;
  /** Index of the first box value in a row. */
  boxCoordOffset: number;
  /** Index of the first keypoint value in a row. */
  keypointCoordOffset: number;
  /** Keypoints per box. */
  numKeypoints: number;
  /** Values per keypoint (x, y, and any extra the decoder skips). */
  valuesPerKeypoint: number;
  /** Divisors of the regressed offsets (the input size in pixels). */
  xScale: number;
  /** See `xScale`. */
  yScale: number;
  /** See `xScale`. */
  wScale: number;
  /** See `xScale`. */
  hScale: number;
  /** Rows hold x, y, w, h (true) rather than y, x, h, w. */
  reverseOutputOrder: boolean;
  /** Sizes are log-scale (exp applied); false for the shipped detectors. */
  applyExponentialOnBoxSize: boolean;
  /** Raw scores are clipped to ±this before the sigmoid. */
  scoreClippingThresh: number;
  /** Detections scoring below this are dropped. */
  minScoreThresh: number;
}

/** `posedetectioncpu__TensorsToDetectionsCalculator` (pose_detection.tflite). */
export const POSE_DETECTION_DECODER: DetectionDecoderOptions = {
  numBoxes: 2254,
  numCoords: 12,
  boxCoordOffset: 0,
  keypointCoordOffset: 4,
  numKeypoints: 4,
  valuesPerKeypoint: 2,
  xScale: 224,
  yScale: 224,
  wScale: 224,
  hScale: 224,
  reverseOutputOrder: true,
  applyExponentialOnBoxSize: false,
  scoreClippingThresh: 100,
  minScoreThresh: 0.5,
};

/** The sigmoid MediaPipe applies to raw scores, visibilities and presences. */
export function sigmoid(x: number): number {
  return 1 / (1 + Math.exp(-x));
}

/** The score of one raw logit after clipping and the sigmoid. */
export function detectionScore(raw: number, options: DetectionDecoderOptions): number {
  const t = options.scoreClippingThresh;
  return sigmoid(Math.min(t, Math.max(-t, raw)));
}

/**
 * Decodes the detector's raw outputs into detections in the detector's input frame (normalised to its
 * input tensor, letterbox padding included).
 * @param boxes `[N,numCoords]` row-major, the box regressor's output
 * @param scores `[N]` raw logits of the one class
 * @param anchors `[N,4]` row-major from {@link generateAnchors}
 * @returns the detections scoring at least `minScoreThresh` with a non-negative size, in anchor order
 * @throws Error when the arrays' lengths disagree with `options`
 */
export function decodeDetections(
  boxes: Float32Array,
  scores: Float32Array,
  anchors: Float32Array,
  options: DetectionDecoderOptions,
): Detection[] {
  const n = options.numBoxes;
  if (boxes.length !== n * options.numCoords || scores.length !== n || anchors.length !== n * 4) {
    throw new Error(
      `decodeDetections: expected ${n}×${options.numCoords} box values, ${n} scores and ${n}×4 anchor values; ` +
        `got ${boxes.length}, ${scores.length} and ${anchors.length}`,
    );
  }
  const out: Detection[] = [];
  for (let i = 0; i < n; i++) {
    const score = detectionScore(scores[i], options);
    if (score < options.minScoreThresh) continue;
    const row = i * options.numCoords;
    const ax = anchors[i * 4];
    const ay = anchors[i * 4 + 1];
    const aw = anchors[i * 4 + 2];
    const ah = anchors[i * 4 + 3];
    const b = row + options.boxCoordOffset;
    const [rx, ry, rw, rh] = options.reverseOutputOrder
      ? [boxes[b], boxes[b + 1], boxes[b + 2], boxes[b + 3]]
      : [boxes[b + 1], boxes[b], boxes[b + 3], boxes[b + 2]];
    const xc = (rx / options.xScale) * aw + ax;
    const yc = (ry / options.yScale) * ah + ay;
    const w = options.applyExponentialOnBoxSize ? Math.exp(rw / options.wScale) * aw : (rw / options.wScale) * aw;
    const h = options.applyExponentialOnBoxSize ? Math.exp(rh / options.hScale) * ah : (rh / options.hScale) * ah;
    // MediaPipe drops boxes that decode to a negative or NaN size (b/171391719).
    if (!(w >= 0 && h >= 0)) continue;
    const keypoints = new Float32Array(options.numKeypoints * 2);
    for (let k = 0; k < options.numKeypoints; k++) {
      const o = row + options.keypointCoordOffset + k * options.valuesPerKeypoint;
      const [kx, ky] = options.reverseOutputOrder ? [boxes[o], boxes[o + 1]] : [boxes[o + 1], boxes[o]];
      keypoints[k * 2] = (kx / options.xScale) * aw + ax;
      keypoints[k * 2 + 1] = (ky / options.yScale) * ah + ay;
    }
    out.push({ score, xmin: xc - w / 2, ymin: yc - h / 2, width: w, height: h, keypoints });
  }
  return out;
}
