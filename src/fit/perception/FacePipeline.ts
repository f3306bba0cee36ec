import type { Ort } from '../../kinematics/loadOrt';
import { cropForLandmarks, type LandmarkCropOptions, landmarksFromCrop } from './cropLandmarks';
import { sigmoid } from './decodeDetections';
import { FACE_DETECTOR } from './detectors';
import { FACE_DETECTION_MODEL, FACE_LANDMARK_MODEL } from './modelSpecs';
import { type ModelLoader, openModelPair } from './openModels';
import { throwIfCancelled } from './PerceptionError';
import type { PerceptionModel, PerceptionModelOptions } from './PerceptionModel';
import { boxRect, FACE_ALIGNMENT, FACE_ROI_TRANSFORM, transformRect } from './roi';
import { SsdDetector } from './SsdDetector';
import type { Detection, NormalizedRect, RgbaImage } from './types';

/** `facelandmarkcpu__ImageToTensorCalculator` (no `keep_aspect_ratio`) and `…tensorstofacelandmarks`. */
const FACE_CROP: LandmarkCropOptions = { size: [192, 192], keepAspectRatio: false, count: 468, valuesPerLandmark: 3 };

/** `facelandmarkcpu__ThresholdingCalculator` on the sigmoid of the face flag. */
export const FACE_PRESENCE_THRESHOLD = 0.5;

/** One face. */
export interface FaceLandmarks {
  /** The face detection it came from (normalised; keypoints `[6,2]`: eyes, nose tip, mouth, ears). */
  detection: Detection;
  /** The rotated crop, normalised to the image. */
  roi: NormalizedRect;
  /** The landmark model's face presence (sigmoid of its flag), in [0,1]. */
  presence: number;
  /** `[468,5]` row-major: x, y normalised to the image, z relative depth (unit of x), 0, 0 (MediaPipe's face mesh order). */
  landmarks: Float32Array;
}

/** What {@link FacePipeline.run} returns. */
export interface FaceResult {
  /** Every face the detector kept, best first. */
  detections: Detection[];
  /** Mesh landmarks of the first `maxFaces` detections the landmark model confirms. */
  faces: FaceLandmarks[];
  /** Milliseconds per stage (`faces.*` of the detector, `mesh.inference`, `total`). */
  timings: Record<string, number>;
}

/**
 * MediaPipe's face mesh without attention (`FaceLandmarkFrontCpu` on static images): BlazeFace short
 * range on the whole image, each box levelled by its eyes and grown 1.5× to a square, then 468 mesh
 * landmarks in that crop.
 */
export class FacePipeline {
  private readonly detector: SsdDetector;
  private readonly landmark: PerceptionModel<keyof typeof FACE_LANDMARK_MODEL.outputs>;
  private readonly models: PerceptionModel[];

  private constructor(face: PerceptionModel<'boxes' | 'scores'>, landmark: PerceptionModel<'landmarks' | 'presence'>) {
    this.detector = new SsdDetector(face, FACE_DETECTOR);
    this.landmark = landmark;
    this.models = [face, landmark];
  }

  /**
   * Loads and checks both networks.
   * @throws PerceptionError `model-missing`, `model-corrupt` or `model-mismatch`
   */
  static async create(ort: Ort, load: ModelLoader, options: PerceptionModelOptions = {}): Promise<FacePipeline> {
    const [face, landmark] = await openModelPair(ort, load, FACE_DETECTION_MODEL, FACE_LANDMARK_MODEL, options);
    return new FacePipeline(face, landmark);
  }

  /**
   * Finds up to `maxFaces` faces (default 1); none found is an empty list, not an error.
   * @throws PerceptionError `cancelled`
   */
  async run(image: RgbaImage, options: { maxFaces?: number; signal?: AbortSignal } = {}): Promise<FaceResult> {
    const start = performance.now();
    await throwIfCancelled(options.signal, 'face detection');
    const found = await this.detector.detect(image);
    const timings: Record<string, number> = {};
    for (const [k, v] of Object.entries(found.timings)) timings[`faces.${k}`] = v;
    let inference = 0;
    const faces: FaceLandmarks[] = [];
    for (const detection of found.detections.slice(0, options.maxFaces ?? 1)) {
      await throwIfCancelled(options.signal, 'face landmarks');
      const roi = transformRect(
        boxRect(detection, image.width, image.height, FACE_ALIGNMENT),
        image.width,
        image.height,
        FACE_ROI_TRANSFORM,
      );
      const crop = cropForLandmarks(image, roi, FACE_CROP);
      const t0 = performance.now();
      const out = await this.landmark.run(crop.tensor);
      inference += performance.now() - t0;
      const presence = sigmoid(out.presence[0]);
      if (presence < FACE_PRESENCE_THRESHOLD) continue;
      faces.push({ detection, roi, presence, landmarks: landmarksFromCrop(out.landmarks, crop, roi, FACE_CROP) });
    }
    timings['mesh.inference'] = inference;
    timings.total = performance.now() - start;
    return { detections: found.detections, faces, timings };
  }

  /** Releases both sessions. */
  async dispose(): Promise<void> {
    await Promise.all(this.models.map((m) => m.dispose()));
  }
}
