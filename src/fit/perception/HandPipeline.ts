import type { Ort } from '../../kinematics/loadOrt';
import { cropForLandmarks, type LandmarkCropOptions, landmarksFromCrop } from './cropLandmarks';
import { PALM_DETECTOR } from './detectors';
import { projectWorldLandmarks } from './landmarks';
import { HAND_LANDMARK_MODEL, PALM_DETECTION_MODEL } from './modelSpecs';
import { type ModelLoader, openModelPair } from './openModels';
import { throwIfCancelled } from './PerceptionError';
import type { PerceptionModel, PerceptionModelOptions } from './PerceptionModel';
import { boxRect, PALM_ALIGNMENT, PALM_ROI_TRANSFORM, transformRect } from './roi';
import { SsdDetector } from './SsdDetector';
import type { Detection, NormalizedRect, RgbaImage } from './types';

/** `handlandmarkcpu__ImageToTensorCalculator` and `…__TensorsToLandmarksCalculator_1`. */
const HAND_CROP: LandmarkCropOptions = {
  size: [224, 224],
  keepAspectRatio: true,
  count: 21,
  valuesPerLandmark: 3,
  normalizeZ: 0.4,
};

/** `handlandmarkcpu__ThresholdingCalculator`. */
export const HAND_PRESENCE_THRESHOLD = 0.5;

/** One hand. */
export interface HandLandmarks {
  /** The palm detection it came from (normalised; keypoints `[7,2]`). */
  palm: Detection;
  /** The rotated crop, normalised to the image. */
  roi: NormalizedRect;
  /** The landmark model's hand presence, in [0,1]. */
  presence: number;
  /**
   * The model's handedness, `Left` or `Right` with its probability: MediaPipe's labels, which assume a
   * mirrored (selfie) image, so a right hand in an ordinary photo is labelled `Left`.
   */
  handedness: { label: 'Left' | 'Right'; score: number };
  /** `[21,5]` row-major: x, y normalised to the image, z relative to the wrist (unit of x), 0, 0. */
  landmarks: Float32Array;
  /** `[21,3]` row-major, metres, origin at the hand's centre, the image's axes. */
  worldLandmarks: Float32Array;
}

/** What {@link HandPipeline.run} returns. */
export interface HandResult {
  /** Every palm the detector kept, best first. */
  palms: Detection[];
  /** Landmarks of the first `maxHands` palms whose crop the landmark model confirms, in palm order. */
  hands: HandLandmarks[];
  /** Milliseconds per stage (`palms.*` of the detector, `hands.inference`, `total`). */
  timings: Record<string, number>;
}

/**
 * MediaPipe's hands (`HandLandmarkTrackingCpu` on static images, `model_complexity: 1`): palm
 * detection on the whole image, each palm's box turned by its wrist → middle-finger vector and grown
 * 2.6× (shifted half a box towards the fingers), then the 21 hand landmarks in that crop.
 */
export class HandPipeline {
  private readonly detector: SsdDetector;
  private readonly landmark: PerceptionModel<keyof typeof HAND_LANDMARK_MODEL.outputs>;
  private readonly models: PerceptionModel[];

  private constructor(
    palm: PerceptionModel<'boxes' | 'scores'>,
    landmark: PerceptionModel<keyof typeof HAND_LANDMARK_MODEL.outputs>,
  ) {
    this.detector = new SsdDetector(palm, PALM_DETECTOR);
    this.landmark = landmark;
    this.models = [palm, landmark];
  }

  /**
   * Loads and checks both networks.
   * @throws PerceptionError `model-missing`, `model-corrupt` or `model-mismatch`
   */
  static async create(ort: Ort, load: ModelLoader, options: PerceptionModelOptions = {}): Promise<HandPipeline> {
    const [palm, landmark] = await openModelPair(ort, load, PALM_DETECTION_MODEL, HAND_LANDMARK_MODEL, options);
    return new HandPipeline(palm, landmark);
  }

  /**
   * Finds up to `maxHands` hands; none found is an empty list, not an error.
   * @throws PerceptionError `cancelled`
   */
  async run(image: RgbaImage, options: { maxHands?: number; signal?: AbortSignal } = {}): Promise<HandResult> {
    const start = performance.now();
    await throwIfCancelled(options.signal, 'palm detection');
    const found = await this.detector.detect(image);
    const timings: Record<string, number> = {};
    for (const [k, v] of Object.entries(found.timings)) timings[`palms.${k}`] = v;
    let inference = 0;
    const hands: HandLandmarks[] = [];
    for (const palm of found.detections.slice(0, options.maxHands ?? 2)) {
      await throwIfCancelled(options.signal, 'hand landmarks');
      const roi = transformRect(
        boxRect(palm, image.width, image.height, PALM_ALIGNMENT),
        image.width,
        image.height,
        PALM_ROI_TRANSFORM,
      );
      const crop = cropForLandmarks(image, roi, HAND_CROP);
      const t0 = performance.now();
      const out = await this.landmark.run(crop.tensor);
      inference += performance.now() - t0;
      const presence = out.presence[0];
      if (presence < HAND_PRESENCE_THRESHOLD) continue;
      const world = out.world.slice();
      projectWorldLandmarks(world, roi);
      // Binary classification: the tensor is P(label 0 = "Left"); the larger of it and 1 − it wins.
      const left = out.handedness[0];
      hands.push({
        palm,
        roi,
        presence,
        handedness: left >= 0.5 ? { label: 'Left', score: left } : { label: 'Right', score: 1 - left },
        landmarks: landmarksFromCrop(out.landmarks, crop, roi, HAND_CROP),
        worldLandmarks: world,
      });
    }
    timings['hands.inference'] = inference;
    timings.total = performance.now() - start;
    return { palms: found.detections, hands, timings };
  }

  /** Releases both sessions. */
  async dispose(): Promise<void> {
    await Promise.all(this.models.map((m) => m.dispose()));
  }
}
