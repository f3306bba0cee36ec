import { cropToTensor } from './cropToTensor';
import { decodeDetections, detectionScore, POSE_DETECTION_DECODER } from './decodeDetections';
import type { POSE_DETECTION_MODEL } from './modelSpecs';
import type { PerceptionModel } from './PerceptionModel';
import { removeDetectionLetterbox, wholeImageRect } from './roi';
import { generateAnchors, POSE_DETECTION_ANCHORS } from './ssdAnchors';
import type { Detection, RgbaImage } from './types';
import { weightedNms } from './weightedNms';

/** `posedetectioncpu__NonMaxSuppressionCalculator`: IoU above which detections merge. */
export const POSE_NMS_THRESHOLD = 0.3;

/** People found in one image. */
export interface PoseDetections {
  /** After weighted NMS, best first, in normalised image coordinates; keypoints `[4,2]`: hip centre, above the head, and two more (BlazePose's order). */
  detections: Detection[];
  /** The highest score of any anchor (sigmoid), kept or not: what "no person found" reports. */
  bestScore: number;
  /** Milliseconds per stage: `preprocess` (letterbox), `inference`, `decode` (anchors, NMS). */
  timings: { preprocess: number; inference: number; decode: number };
}

/**
 * BlazePose's person detector as MediaPipe's `PoseDetectionCpu` runs it: the whole image letterboxed
 * to 224×224 in [−1,1] with zero padding, SSD decoding on 2254 anchors, weighted NMS, the padding
 * removed.
 */
export class PoseDetector {
  private readonly model: PerceptionModel<keyof typeof POSE_DETECTION_MODEL.outputs>;
  private readonly anchors = generateAnchors(POSE_DETECTION_ANCHORS);

  /** @param model a session checked against {@link POSE_DETECTION_MODEL} */
  constructor(model: PerceptionModel<keyof typeof POSE_DETECTION_MODEL.outputs>) {
    this.model = model;
  }

  /** Detects the people in `image`. */
  async detect(image: RgbaImage): Promise<PoseDetections> {
    const t0 = performance.now();
    const [, h, w] = this.model.spec.input;
    const crop = cropToTensor(image, wholeImageRect(image.width, image.height), {
      width: w,
      height: h,
      range: [-1, 1],
      border: 'zero',
      keepAspectRatio: true,
    });
    const t1 = performance.now();
    const { boxes, scores } = await this.model.run(crop.tensor);
    const t2 = performance.now();
    let bestRaw = Number.NEGATIVE_INFINITY;
    for (const s of scores) bestRaw = Math.max(bestRaw, s);
    const raw = decodeDetections(boxes, scores, this.anchors, POSE_DETECTION_DECODER);
    const detections = weightedNms(raw, POSE_NMS_THRESHOLD).map((d) => removeDetectionLetterbox(d, crop.padding));
    const t3 = performance.now();
    return {
      detections,
      bestScore: detectionScore(bestRaw, POSE_DETECTION_DECODER),
      timings: { preprocess: t1 - t0, inference: t2 - t1, decode: t3 - t2 },
    };
  }
}
