import { cropToTensor, type TensorCrop } from './cropToTensor';
import { decodeLandmarks, projectLandmarks, removeLandmarkLetterbox } from './landmarks';
import { toPixelRect } from './roi';
import type { NormalizedRect, RgbaImage } from './types';

/** How a landmark graph crops its ROI and reads its landmark tensor. */
export interface LandmarkCropOptions {
  /** Model input width and height, pixels. */
  size: readonly [number, number];
  /** `keep_aspect_ratio` of the graph's `ImageToTensorCalculator`. */
  keepAspectRatio: boolean;
  /** Landmarks in the tensor. */
  count: number;
  /** Values per landmark in the tensor. */
  valuesPerLandmark: number;
  /** `normalize_z` (default 1). */
  normalizeZ?: number;
}

/** The crop of `roi` as a landmark model's `[1,H,W,3]` input in [0,1], edges replicated. */
export function cropForLandmarks(image: RgbaImage, roi: NormalizedRect, options: LandmarkCropOptions): TensorCrop {
  return cropToTensor(image, toPixelRect(roi, image.width, image.height), {
    width: options.size[0],
    height: options.size[1],
    range: [0, 1],
    border: 'replicate',
    keepAspectRatio: options.keepAspectRatio,
  });
}

/**
 * A landmark tensor of that crop → `[count,5]` landmarks normalised to the image: decoded, letterbox
 * removed, projected through the ROI (MediaPipe's `TensorsToLandmarks`, `LandmarkLetterboxRemoval`,
 * `LandmarkProjection`).
 */
export function landmarksFromCrop(
  raw: Float32Array,
  crop: TensorCrop,
  roi: NormalizedRect,
  options: LandmarkCropOptions,
): Float32Array {
  const lm = decodeLandmarks(raw, {
    count: options.count,
    valuesPerLandmark: options.valuesPerLandmark,
    inputWidth: options.size[0],
    inputHeight: options.size[1],
    normalizeZ: options.normalizeZ,
  });
  removeLandmarkLetterbox(lm, crop.padding);
  projectLandmarks(lm, roi);
  return lm;
}
