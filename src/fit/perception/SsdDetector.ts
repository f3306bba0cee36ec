import { cropToTensor } from './cropToTensor';
import { type DetectionDecoderOptions, decodeDetections, detectionScore } from './decodeDetections';
import type { PerceptionModel } from './PerceptionModel';
import { type PixelRect, projectDetection, removeDetectionLetterbox, wholeImageRect } from './roi';
import { generateAnchors, type SsdAnchorOptions } from './ssdAnchors';
import type { Detection, RgbaImage } from './types';
import { weightedNms } from './weightedNms';

/** How one of MediaPipe's SSD detectors is run (its graph's `ImageToTensor`, anchors, decoder and NMS options). */
export interface SsdDetectorConfig {
  /** `SsdAnchorsCalculatorOptions`. */
  anchors: SsdAnchorOptions;
  /** `TensorsToDetectionsCalculatorOptions`. */
  decoder: DetectionDecoderOptions;
  /** `NonMaxSuppressionCalculatorOptions.min_suppression_threshold` (weighted, IoU). */
  nmsThreshold: number;
  /** `output_tensor_float_range` of the letterboxed input. */
  range: readonly [number, number];
}

/** Objects found in one image. */
export interface SsdDetections {
  /** After weighted NMS, best first, in normalised image coordinates. */
  detections: Detection[];
  /** The highest score of any anchor (sigmoid), kept or not: what "nothing found" reports. */
  bestScore: number;
  /** Milliseconds per stage: `preprocess` (letterbox), `inference`, `decode` (anchors, NMS). */
  timings: { preprocess: number; inference: number; decode: number };
}

/**
 * One of MediaPipe's single-class SSD detectors (person, palm, face) as its graph runs it on the CPU:
 * the whole image letterboxed (zero padding) to the input size, decoded on the anchors, merged by
 * weighted NMS, the padding removed (`DetectionLetterboxRemovalCalculator`; the face graph's
 * `DetectionProjectionCalculator` does the same for an unrotated whole-image crop).
 */
export class SsdDetector {
  private readonly model: PerceptionModel<'boxes' | 'scores'>;
  private readonly config: SsdDetectorConfig;
  private readonly anchors: Float32Array;

  /**
   * @param model a session whose spec has `boxes` `[1,N,C]` and `scores` `[1,N,1]`
   * @param config the detector's options
   */
  constructor(model: PerceptionModel<'boxes' | 'scores'>, config: SsdDetectorConfig) {
    this.model = model;
    this.config = config;
    this.anchors = generateAnchors(config.anchors);
  }

  /**
   * Detects the objects in `image`, or in the rotated rectangle `within` it (holistic's face search:
   * the detections projected back through the crop, `DetectionProjectionCalculator`).
   * @param within image pixels (default: the whole image, letterboxed)
   */
  async detect(image: RgbaImage, within?: PixelRect): Promise<SsdDetections> {
    const t0 = performance.now();
    const [, h, w] = this.model.spec.input;
    const crop = cropToTensor(image, within ?? wholeImageRect(image.width, image.height), {
      width: w,
      height: h,
      range: this.config.range,
      border: 'zero',
      keepAspectRatio: true,
    });
    const t1 = performance.now();
    const { boxes, scores } = await this.model.run(crop.tensor);
    const t2 = performance.now();
    let bestRaw = Number.NEGATIVE_INFINITY;
    for (const s of scores) bestRaw = Math.max(bestRaw, s);
    const raw = decodeDetections(boxes, scores, this.anchors, this.config.decoder);
    const merged = weightedNms(raw, this.config.nmsThreshold);
    const detections = within
      ? merged.map((d) => projectDetection(d, crop.rect, image.width, image.height))
      : merged.map((d) => removeDetectionLetterbox(d, crop.padding));
    const t3 = performance.now();
    return {
      detections,
      bestScore: detectionScore(bestRaw, this.config.decoder),
      timings: { preprocess: t1 - t0, inference: t2 - t1, decode: t3 - t2 },
    };
  }
}
