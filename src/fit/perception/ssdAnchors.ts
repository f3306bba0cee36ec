/**
 * SSD anchors as MediaPipe's `SsdAnchorsCalculator` makes them. The options are the calculator's
 * proto fields; the pose detector's values are read from the `mediapipe==0.10.14` wheel's
 * `modules/pose_landmark/pose_landmark_cpu.binarypb` with its subgraphs expanded (see
 * docs/perception-runtime.md, "Constants").
 */

/** The fields of `SsdAnchorsCalculatorOptions` that the shipped detectors use. */
export interface SsdAnchorOptions {
  /** Detector input width in pixels. */
  inputWidth: number;
  /** Detector input height in pixels. */
  inputHeight: number;
  /** Scale of the first layer's anchors. */
  minScale: number;
  /** Scale of the last layer's anchors. */
  maxScale: number;
  /** Anchor centre within its cell, x (0.5: the cell's centre). */
  anchorOffsetX: number;
  /** Anchor centre within its cell, y. */
  anchorOffsetY: number;
  /** Stride of each layer (one per layer; layers with equal strides share a feature map). */
  strides: readonly number[];
  /** Aspect ratios of each layer's anchors. */
  aspectRatios: readonly number[];
  /** Every anchor 1×1 (the detector regresses absolute sizes). */
  fixedAnchorSize: boolean;
  /** An extra anchor per cell between this layer's scale and the next one's (proto default 1). */
  interpolatedScaleAspectRatio: number;
  /** The first layer gets three predefined anchors instead (proto default false). */
  reduceBoxesInLowestLayer: boolean;
}

/** `posedetectioncpu__SsdAnchorsCalculator` (pose_detection.tflite, 224×224). */
export const POSE_DETECTION_ANCHORS: SsdAnchorOptions = {
  inputWidth: 224,
  inputHeight: 224,
  minScale: 0.1484375,
  maxScale: 0.75,
  anchorOffsetX: 0.5,
  anchorOffsetY: 0.5,
  strides: [8, 16, 32, 32, 32],
  aspectRatios: [1],
  fixedAnchorSize: true,
  interpolatedScaleAspectRatio: 1,
  reduceBoxesInLowestLayer: false,
};

function layerScale(options: SsdAnchorOptions, layer: number): number {
  const n = options.strides.length;
  if (n === 1) return (options.minScale + options.maxScale) / 2;
  return options.minScale + ((options.maxScale - options.minScale) * layer) / (n - 1);
}

/**
 * The anchors in the order the detector's outputs list them: layer by layer (layers of equal stride
 * merged), row by row, cell by cell, anchor by anchor.
 * @returns `[N,4]` row-major: x centre, y centre, width, height, normalised to the detector's input
 */
export function generateAnchors(options: SsdAnchorOptions): Float32Array {
  const out: number[] = [];
  const strides = options.strides;
  let layer = 0;
  while (layer < strides.length) {
    const widths: number[] = [];
    const heights: number[] = [];
    let last = layer;
    while (last < strides.length && strides[last] === strides[layer]) {
      const scale = layerScale(options, last);
      const ratios: number[] = [];
      const scales: number[] = [];
      if (last === 0 && options.reduceBoxesInLowestLayer) {
        ratios.push(1, 2, 0.5);
        scales.push(0.1, scale, scale);
      } else {
        for (const r of options.aspectRatios) {
          ratios.push(r);
          scales.push(scale);
        }
        if (options.interpolatedScaleAspectRatio > 0) {
          const next = last === strides.length - 1 ? 1 : layerScale(options, last + 1);
          scales.push(Math.sqrt(scale * next));
          ratios.push(options.interpolatedScaleAspectRatio);
        }
      }
      for (let i = 0; i < ratios.length; i++) {
        const root = Math.sqrt(ratios[i]);
        heights.push(scales[i] / root);
        widths.push(scales[i] * root);
      }
      last++;
    }
    const rows = Math.ceil(options.inputHeight / strides[layer]);
    const cols = Math.ceil(options.inputWidth / strides[layer]);
    for (let y = 0; y < rows; y++) {
      for (let x = 0; x < cols; x++) {
        for (let a = 0; a < widths.length; a++) {
          out.push((x + options.anchorOffsetX) / cols, (y + options.anchorOffsetY) / rows);
          if (options.fixedAnchorSize) out.push(1, 1);
          else out.push(widths[a], heights[a]);
        }
      }
    }
    layer = last;
  }
  return Float32Array.from(out);
}
