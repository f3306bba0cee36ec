import type { Detection, LetterboxPadding, NormalizedRect } from './types';

/**
 * Regions of interest: the whole-image letterbox of a detector's input, the rotated rectangle a
 * detection's alignment keypoints give (MediaPipe's `AlignmentPointsRectsCalculator` and
 * `RectTransformationCalculator`), and the padding that keeps a crop's aspect ratio.
 */

/** A rotated rectangle in pixels of some image. */
export interface PixelRect {
  /** Centre x, pixels. */
  xCenter: number;
  /** Centre y, pixels. */
  yCenter: number;
  /** Width, pixels (before rotation). */
  width: number;
  /** Height, pixels (before rotation). */
  height: number;
  /** Radians; turns +x towards +y. */
  rotation: number;
}

/** Wraps an angle into [-π, π) as MediaPipe's `NormalizeRadians`. */
export function normalizeRadians(angle: number): number {
  return angle - 2 * Math.PI * Math.floor((angle + Math.PI) / (2 * Math.PI));
}

/** A normalised rectangle in an image's pixels. */
export function toPixelRect(rect: NormalizedRect, imageWidth: number, imageHeight: number): PixelRect {
  return {
    xCenter: rect.xCenter * imageWidth,
    yCenter: rect.yCenter * imageHeight,
    width: rect.width * imageWidth,
    height: rect.height * imageHeight,
    rotation: rect.rotation,
  };
}

/**
 * Grows a rectangle to the tensor's aspect ratio, as `ImageToTensorCalculator` does with
 * `keep_aspect_ratio: true`, and says which fractions of the tensor are padding.
 * @param rect in pixels; not modified
 * @returns the grown rectangle and the padding, as fractions of the tensor's width and height
 */
export function padToAspect(
  rect: PixelRect,
  tensorWidth: number,
  tensorHeight: number,
): { rect: PixelRect; padding: LetterboxPadding } {
  const tensorAspect = tensorHeight / tensorWidth;
  const rectAspect = rect.height / rect.width;
  if (tensorAspect > rectAspect) {
    const v = (1 - rectAspect / tensorAspect) / 2;
    return {
      rect: { ...rect, height: rect.width * tensorAspect },
      padding: { left: 0, top: v, right: 0, bottom: v },
    };
  }
  const h = (1 - tensorAspect / rectAspect) / 2;
  return {
    rect: { ...rect, width: rect.height / tensorAspect },
    padding: { left: h, top: 0, right: h, bottom: 0 },
  };
}

/** The whole image as a rectangle in pixels (a detector's input: no rotation). */
export function wholeImageRect(imageWidth: number, imageHeight: number): PixelRect {
  return { xCenter: imageWidth / 2, yCenter: imageHeight / 2, width: imageWidth, height: imageHeight, rotation: 0 };
}

/**
 * Maps a detection from a letterboxed tensor's normalised frame to the image's
 * (`DetectionLetterboxRemovalCalculator`).
 */
export function removeDetectionLetterbox(d: Detection, padding: LetterboxPadding): Detection {
  const sx = 1 - padding.left - padding.right;
  const sy = 1 - padding.top - padding.bottom;
  const keypoints = new Float32Array(d.keypoints.length);
  for (let k = 0; k < keypoints.length; k += 2) {
    keypoints[k] = (d.keypoints[k] - padding.left) / sx;
    keypoints[k + 1] = (d.keypoints[k + 1] - padding.top) / sy;
  }
  return {
    score: d.score,
    xmin: (d.xmin - padding.left) / sx,
    ymin: (d.ymin - padding.top) / sy,
    width: d.width / sx,
    height: d.height / sy,
    keypoints,
  };
}

/**
 * Maps a detection made on a crop of `rect` back to the image (`DetectionProjectionCalculator`): the
 * keypoints through the crop's mapping, the box as the axis-aligned bounds of its mapped corners.
 * @param d a detection normalised to the crop's tensor
 * @param rect the rectangle the crop sampled (padding included), image pixels
 */
export function projectDetection(d: Detection, rect: PixelRect, imageWidth: number, imageHeight: number): Detection {
  const cos = Math.cos(rect.rotation);
  const sin = Math.sin(rect.rotation);
  const map = (u: number, v: number): [number, number] => {
    const lx = (u - 0.5) * rect.width;
    const ly = (v - 0.5) * rect.height;
    return [(rect.xCenter + cos * lx - sin * ly) / imageWidth, (rect.yCenter + sin * lx + cos * ly) / imageHeight];
  };
  const corners = [
    map(d.xmin, d.ymin),
    map(d.xmin + d.width, d.ymin),
    map(d.xmin + d.width, d.ymin + d.height),
    map(d.xmin, d.ymin + d.height),
  ];
  const xs = corners.map((c) => c[0]);
  const ys = corners.map((c) => c[1]);
  const keypoints = new Float32Array(d.keypoints.length);
  for (let k = 0; k < keypoints.length; k += 2) {
    const [x, y] = map(d.keypoints[k], d.keypoints[k + 1]);
    keypoints[k] = x;
    keypoints[k + 1] = y;
  }
  const xmin = Math.min(...xs);
  const ymin = Math.min(...ys);
  return { score: d.score, xmin, ymin, width: Math.max(...xs) - xmin, height: Math.max(...ys) - ymin, keypoints };
}

/** Options of {@link alignmentRect}: which keypoints, and the angle the vector between them should have. */
export interface AlignmentOptions {
  /** Keypoint at the rectangle's centre. */
  startKeypoint: number;
  /** Keypoint whose distance from the start is half the rectangle's side. */
  endKeypoint: number;
  /** Angle, radians, that the start→end vector has in an upright crop (counter-clockwise, y up). */
  targetAngle: number;
}

/** `posedetectiontoroi__AlignmentPointsRectsCalculator`: hip centre → above the head, upright at 90°. */
export const POSE_ALIGNMENT: AlignmentOptions = { startKeypoint: 0, endKeypoint: 1, targetAngle: Math.PI / 2 };

/**
 * The square (in pixels) centred on the start keypoint whose half side is the distance to the end
 * keypoint, rotated so that the start→end vector points at `targetAngle`.
 * @param d a detection in normalised image coordinates
 * @returns the rectangle, normalised to the image
 */
export function alignmentRect(
  d: Detection,
  imageWidth: number,
  imageHeight: number,
  options: AlignmentOptions,
): NormalizedRect {
  const x0 = d.keypoints[options.startKeypoint * 2] * imageWidth;
  const y0 = d.keypoints[options.startKeypoint * 2 + 1] * imageHeight;
  const x1 = d.keypoints[options.endKeypoint * 2] * imageWidth;
  const y1 = d.keypoints[options.endKeypoint * 2 + 1] * imageHeight;
  const size = 2 * Math.hypot(x1 - x0, y1 - y0);
  return {
    xCenter: x0 / imageWidth,
    yCenter: y0 / imageHeight,
    width: size / imageWidth,
    height: size / imageHeight,
    rotation: keypointRotation(d, imageWidth, imageHeight, options),
  };
}

/**
 * The angle that turns the start→end keypoint vector (in pixels) to `targetAngle`
 * (`DetectionsToRectsCalculator::ComputeRotation`).
 */
export function keypointRotation(
  d: Detection,
  imageWidth: number,
  imageHeight: number,
  options: AlignmentOptions,
): number {
  const x0 = d.keypoints[options.startKeypoint * 2] * imageWidth;
  const y0 = d.keypoints[options.startKeypoint * 2 + 1] * imageHeight;
  const x1 = d.keypoints[options.endKeypoint * 2] * imageWidth;
  const y1 = d.keypoints[options.endKeypoint * 2 + 1] * imageHeight;
  return normalizeRadians(options.targetAngle - Math.atan2(-(y1 - y0), x1 - x0));
}

/** `palmdetectiondetectiontoroi__DetectionsToRectsCalculator`: wrist → middle finger base, upright. */
export const PALM_ALIGNMENT: AlignmentOptions = { startKeypoint: 0, endKeypoint: 2, targetAngle: Math.PI / 2 };

/** `facedetectionfrontdetectiontoroi__DetectionsToRectsCalculator`: right eye → left eye, level. */
export const FACE_ALIGNMENT: AlignmentOptions = { startKeypoint: 0, endKeypoint: 1, targetAngle: 0 };

/**
 * The detection's own box, turned by its keypoints' angle (`DetectionsToRectsCalculator` with a
 * `NORM_RECT` output: palms and faces).
 * @param d a detection in normalised image coordinates
 */
export function boxRect(
  d: Detection,
  imageWidth: number,
  imageHeight: number,
  options: AlignmentOptions,
): NormalizedRect {
  return {
    xCenter: d.xmin + d.width / 2,
    yCenter: d.ymin + d.height / 2,
    width: d.width,
    height: d.height,
    rotation: keypointRotation(d, imageWidth, imageHeight, options),
  };
}

/** The fields of `RectTransformationCalculatorOptions` that the shipped graphs use. */
export interface RectTransformOptions {
  /** Width multiplier. */
  scaleX: number;
  /** Height multiplier. */
  scaleY: number;
  /** Shift along the rectangle's own x axis, as a fraction of its width. */
  shiftX: number;
  /** Shift along its own y axis, as a fraction of its height. */
  shiftY: number;
  /** Make it square in pixels on its long side before scaling. */
  squareLong: boolean;
}

/** `posedetectiontoroi__RectTransformationCalculator`. */
export const POSE_ROI_TRANSFORM: RectTransformOptions = {
  scaleX: 1.25,
  scaleY: 1.25,
  shiftX: 0,
  shiftY: 0,
  squareLong: true,
};

/** `palmdetectiondetectiontoroi__RectTransformationCalculator`: the palm box grown to the whole hand. */
export const PALM_ROI_TRANSFORM: RectTransformOptions = {
  scaleX: 2.6,
  scaleY: 2.6,
  shiftX: 0,
  shiftY: -0.5,
  squareLong: true,
};

/** `facedetectionfrontdetectiontoroi__RectTransformationCalculator`. */
export const FACE_ROI_TRANSFORM: RectTransformOptions = {
  scaleX: 1.5,
  scaleY: 1.5,
  shiftX: 0,
  shiftY: 0,
  squareLong: true,
};

/**
 * The axis-aligned bounds of `points` as a detection whose keypoints are the points
 * (`LandmarksToDetectionCalculator`).
 * @param points `[N,stride]` row-major, x and y first, normalised
 */
export function pointsDetection(points: Float32Array, stride: number, count: number): Detection {
  const keypoints = new Float32Array(count * 2);
  for (let i = 0; i < count; i++) {
    keypoints[i * 2] = points[i * stride];
    keypoints[i * 2 + 1] = points[i * stride + 1];
  }
  return keypointBounds(keypoints, 0);
}

/**
 * A detection whose box is its keypoints' bounds (`DetectionsToRectsCalculator`'s `USE_KEYPOINTS`
 * conversion, and `LandmarksToDetectionCalculator`).
 * @param keypoints `[K,2]` row-major, normalised
 */
export function keypointBounds(keypoints: Float32Array, score: number): Detection {
  let xmin = Number.POSITIVE_INFINITY;
  let ymin = Number.POSITIVE_INFINITY;
  let xmax = Number.NEGATIVE_INFINITY;
  let ymax = Number.NEGATIVE_INFINITY;
  for (let k = 0; k < keypoints.length; k += 2) {
    xmin = Math.min(xmin, keypoints[k]);
    xmax = Math.max(xmax, keypoints[k]);
    ymin = Math.min(ymin, keypoints[k + 1]);
    ymax = Math.max(ymax, keypoints[k + 1]);
  }
  return { score, xmin, ymin, width: xmax - xmin, height: ymax - ymin, keypoints };
}

/** `facelandmarksfromposecpu__facelandmarksfromposetorecroproi__DetectionsToRectsCalculator`: pose landmark 5 (right eye) → 2 (left eye), level. */
export const FACE_FROM_POSE_ALIGNMENT: AlignmentOptions = { startKeypoint: 5, endKeypoint: 2, targetAngle: 0 };

/** `…__facelandmarksfromposetorecroproi__RectTransformationCalculator`: where to look for the face. */
export const FACE_FROM_POSE_TRANSFORM: RectTransformOptions = {
  scaleX: 3,
  scaleY: 3,
  shiftX: 0,
  shiftY: 0,
  squareLong: true,
};

/** `facelandmarksfromposecpu__facedetectionfrontdetectionstoroi__RectTransformationCalculator`: the face crop from a detection's keypoints. */
export const FACE_FROM_DETECTION_KEYPOINTS_TRANSFORM: RectTransformOptions = {
  scaleX: 2,
  scaleY: 2,
  shiftX: 0,
  shiftY: -0.1,
  squareLong: true,
};

/** Shifts, squares and scales a rectangle as `RectTransformationCalculator` does. */
export function transformRect(
  rect: NormalizedRect,
  imageWidth: number,
  imageHeight: number,
  options: RectTransformOptions,
): NormalizedRect {
  let { width, height } = rect;
  const r = rect.rotation;
  let xCenter = rect.xCenter;
  let yCenter = rect.yCenter;
  if (r === 0) {
    xCenter += width * options.shiftX;
    yCenter += height * options.shiftY;
  } else {
    const sx = imageWidth * width * options.shiftX;
    const sy = imageHeight * height * options.shiftY;
    xCenter += (sx * Math.cos(r) - sy * Math.sin(r)) / imageWidth;
    yCenter += (sx * Math.sin(r) + sy * Math.cos(r)) / imageHeight;
  }
  if (options.squareLong) {
    const long = Math.max(width * imageWidth, height * imageHeight);
    width = long / imageWidth;
    height = long / imageHeight;
  }
  return { xCenter, yCenter, width: width * options.scaleX, height: height * options.scaleY, rotation: r };
}
