/**
 * The data that flows between the perception stages. Coordinates follow MediaPipe's: "normalised"
 * means x ∈ [0,1] from the image's left edge to its right edge and y ∈ [0,1] from top to bottom (y
 * down), so that a point outside the image is still representable; a rotation is in radians and turns
 * +x towards +y (clockwise on screen).
 */

/** An RGBA image as a canvas's `ImageData` holds it: `data` is `[H,W,4]` row-major from the top-left, bytes. */
export interface RgbaImage {
  /** Width in pixels. */
  readonly width: number;
  /** Height in pixels. */
  readonly height: number;
  /** `[H,W,4]` row-major, RGBA bytes (alpha is ignored). */
  readonly data: Uint8Array | Uint8ClampedArray;
}

/** A rotated rectangle in normalised image coordinates (MediaPipe's `NormalizedRect`). */
export interface NormalizedRect {
  /** Centre, normalised. */
  xCenter: number;
  /** Centre, normalised. */
  yCenter: number;
  /** Width as a fraction of the image's width (before rotation). */
  width: number;
  /** Height as a fraction of the image's height (before rotation). */
  height: number;
  /** Radians; turns the rectangle's +x axis towards +y. */
  rotation: number;
}

/** One detected object (a person, a palm, a face): an axis-aligned box and its keypoints. */
export interface Detection {
  /** Sigmoid score of the detector's class, in (0,1). */
  score: number;
  /** Box's left edge, normalised. */
  xmin: number;
  /** Box's top edge, normalised. */
  ymin: number;
  /** Box width, normalised. */
  width: number;
  /** Box height, normalised. */
  height: number;
  /** `[K,2]` row-major: x, y of each keypoint, normalised. */
  keypoints: Float32Array;
}

/** Fractions of a tensor's width/height that letterboxing filled with padding, MediaPipe's order. */
export interface LetterboxPadding {
  /** Left padding / tensor width. */
  left: number;
  /** Top padding / tensor height. */
  top: number;
  /** Right padding / tensor width. */
  right: number;
  /** Bottom padding / tensor height. */
  bottom: number;
}
