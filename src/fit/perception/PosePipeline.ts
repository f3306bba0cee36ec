import type { Ort } from '../../kinematics/loadOrt';
import { POSE_DETECTOR } from './detectors';
import { POSE_DETECTION_MODEL, POSE_LANDMARK_MODEL } from './modelSpecs';
import { type ModelLoader, openModelPair } from './openModels';
import { PerceptionError, throwIfCancelled } from './PerceptionError';
import type { PerceptionModel, PerceptionModelOptions } from './PerceptionModel';
import { POSE_PRESENCE_THRESHOLD, PoseLandmarker, type PoseLandmarks } from './PoseLandmarker';
import { alignmentRect, POSE_ALIGNMENT, POSE_ROI_TRANSFORM, transformRect } from './roi';
import { SsdDetector } from './SsdDetector';
import type { Detection, NormalizedRect, RgbaImage } from './types';

/** Reads one model file's bytes (re-exported: the loader type of every pipeline). */
export type { ModelLoader } from './openModels';

/** Perception stages reported to `onProgress`, in order. */
export type PoseStage = 'detect' | 'landmarks';

/** Options of {@link PosePipeline.run}. */
export interface PoseRunOptions {
  /** Which detection to take landmarks of (index into the detections, best first; default 0). */
  person?: number;
  /** Aborts between stages with a `cancelled` {@link PerceptionError}. */
  signal?: AbortSignal;
  /** Called as each stage starts and when the run is done (`fraction` 0 to 1). */
  onProgress?: (stage: PoseStage | 'done', fraction: number) => void;
}

/** What {@link PosePipeline.run} returns. */
export interface PoseResult {
  /** Every person the detector kept, best first (normalised image coordinates), for the UI to offer a pick. */
  detections: Detection[];
  /** Index into `detections` of the person the landmarks are of. */
  person: number;
  /** That person's landmarks, world landmarks and mask. */
  pose: PoseLandmarks;
  /** Milliseconds per stage (`detect.preprocess`, `detect.inference`, …, `landmarks.mask`, `total`). */
  timings: Record<string, number>;
}

/**
 * The rotated ROI MediaPipe's `PoseDetectionToRoi` makes of a detection: a square centred on the
 * hip keypoint, side twice its distance to the head keypoint, turned upright, scaled by 1.25.
 */
export function personRoi(d: Detection, imageWidth: number, imageHeight: number): NormalizedRect {
  return transformRect(
    alignmentRect(d, imageWidth, imageHeight, POSE_ALIGNMENT),
    imageWidth,
    imageHeight,
    POSE_ROI_TRANSFORM,
  );
}

function checkImage(image: RgbaImage): void {
  const { width, height, data } = image;
  if (!(Number.isInteger(width) && Number.isInteger(height) && width > 0 && height > 0)) {
    throw new PerceptionError('bad-image', `image of ${width}×${height} pixels: expected a positive integer size`);
  }
  if (!data || data.length !== width * height * 4) {
    throw new PerceptionError(
      'bad-image',
      `image of ${width}×${height} needs ${width * height * 4} RGBA bytes, has ${data?.length}`,
    );
  }
}

/**
 * MediaPipe's pose pipeline (`PoseLandmarkCpu` for static images, `model_complexity: 1`) on
 * onnxruntime-web: person detection, then landmarks, world landmarks and mask of one person.
 */
export class PosePipeline {
  private readonly detector: SsdDetector;
  private readonly landmarker: PoseLandmarker;
  private readonly models: PerceptionModel[];

  private constructor(
    detection: PerceptionModel<'boxes' | 'scores'>,
    landmark: PerceptionModel<keyof typeof POSE_LANDMARK_MODEL.outputs>,
  ) {
    this.detector = new SsdDetector(detection, POSE_DETECTOR);
    this.landmarker = new PoseLandmarker(landmark);
    this.models = [detection, landmark];
  }

  /**
   * Loads and checks both networks.
   * @param load reads a file of {@link POSE_DETECTION_MODEL} / {@link POSE_LANDMARK_MODEL}; its failure
   *   becomes a `model-missing` error naming the file
   * @throws PerceptionError `model-missing`, `model-corrupt` or `model-mismatch`
   */
  static async create(ort: Ort, load: ModelLoader, options: PerceptionModelOptions = {}): Promise<PosePipeline> {
    const [detection, landmark] = await openModelPair(ort, load, POSE_DETECTION_MODEL, POSE_LANDMARK_MODEL, options);
    return new PosePipeline(detection, landmark);
  }

  /**
   * Detects the people in `image` and estimates the pose of one of them.
   * @throws PerceptionError `bad-image`; `no-person` (with the best detector score, or the landmark
   *   model's presence); `cancelled`
   */
  async run(image: RgbaImage, options: PoseRunOptions = {}): Promise<PoseResult> {
    checkImage(image);
    const { signal, onProgress } = options;
    const start = performance.now();
    await throwIfCancelled(signal, 'detection');
    onProgress?.('detect', 0);
    const found = await this.detector.detect(image);
    if (found.detections.length === 0) {
      throw new PerceptionError(
        'no-person',
        `no person found: the detector's best score is ${found.bestScore.toFixed(3)}, below 0.5`,
        found.bestScore,
      );
    }
    const person = options.person ?? 0;
    if (!(Number.isInteger(person) && person >= 0 && person < found.detections.length)) {
      throw new RangeError(
        `person ${person}: the detector found ${found.detections.length} (0 to ${found.detections.length - 1})`,
      );
    }
    await throwIfCancelled(signal, 'landmarks');
    onProgress?.('landmarks', 0.5);
    const roi = personRoi(found.detections[person], image.width, image.height);
    const pose = await this.landmarker.estimate(image, roi);
    if (pose.presence < POSE_PRESENCE_THRESHOLD) {
      throw new PerceptionError(
        'no-person',
        `no person found: the landmark model's presence is ${pose.presence.toFixed(3)}, below ${POSE_PRESENCE_THRESHOLD}`,
        pose.presence,
      );
    }
    await throwIfCancelled(signal, 'returning the result');
    onProgress?.('done', 1);
    const timings: Record<string, number> = {};
    for (const [k, v] of Object.entries(found.timings)) timings[`detect.${k}`] = v;
    for (const [k, v] of Object.entries(pose.timings)) timings[`landmarks.${k}`] = v;
    timings.total = performance.now() - start;
    return { detections: found.detections, person, pose, timings };
  }

  /** Releases both sessions. */
  async dispose(): Promise<void> {
    await Promise.all(this.models.map((m) => m.dispose()));
  }
}
