import type { Ort } from '../../kinematics/loadOrt';
import { cropForLandmarks, type LandmarkCropOptions, landmarksFromCrop } from './cropLandmarks';
import { sigmoid } from './decodeDetections';
import { FACE_DETECTOR } from './detectors';
import { LANDMARK_STRIDE } from './landmarks';
import { FACE_DETECTION_MODEL, FACE_LANDMARK_MODEL } from './modelSpecs';
import { type ModelLoader, openModelPair } from './openModels';
import { throwIfCancelled } from './PerceptionError';
import type { PerceptionModel, PerceptionModelOptions } from './PerceptionModel';
import {
  boxRect,
  FACE_ALIGNMENT,
  FACE_FROM_DETECTION_KEYPOINTS_TRANSFORM,
  FACE_FROM_POSE_ALIGNMENT,
  FACE_FROM_POSE_TRANSFORM,
  FACE_ROI_TRANSFORM,
  keypointBounds,
  pointsDetection,
  toPixelRect,
  transformRect,
} from './roi';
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
  /** The face detector's highest score (sigmoid) of any anchor, kept or not. */
  bestScore: number;
  /** For {@link FacePipeline.runFromPose}: the rectangle searched for the face, normalised. */
  searchRoi?: NormalizedRect;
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
   * Finds up to `maxFaces` faces (default 1) in the whole image, as MediaPipe's face mesh does; none
   * found is an empty list, not an error.
   * @throws PerceptionError `cancelled`
   */
  async run(image: RgbaImage, options: { maxFaces?: number; signal?: AbortSignal } = {}): Promise<FaceResult> {
    const start = performance.now();
    await throwIfCancelled(options.signal, 'face detection');
    const found = await this.detector.detect(image);
    const faces: FaceLandmarks[] = [];
    let inference = 0;
    for (const detection of found.detections.slice(0, options.maxFaces ?? 1)) {
      await throwIfCancelled(options.signal, 'face landmarks');
      const roi = transformRect(
        boxRect(detection, image.width, image.height, FACE_ALIGNMENT),
        image.width,
        image.height,
        FACE_ROI_TRANSFORM,
      );
      const mesh = await this.mesh(image, roi, detection);
      inference += mesh.inference;
      if (mesh.face) faces.push(mesh.face);
    }
    return {
      detections: found.detections,
      faces,
      bestScore: found.bestScore,
      timings: this.timings(found.timings, inference, start),
    };
  }

  /**
   * The face of the person whose pose is given, holistic's way (`FaceLandmarksFromPoseCpu` on a
   * static image): the bounds of pose landmarks 0–10 levelled by the eyes and grown 3× are searched
   * by the face detector; its first face's keypoints, levelled by the eyes, grown 2× and raised by a
   * tenth, are the mesh's crop. Finds faces too small for {@link run} in full-body photos.
   * @param poseLandmarks `[33,5]` from {@link PoseLandmarks.landmarks}
   * @throws PerceptionError `cancelled`
   */
  async runFromPose(
    image: RgbaImage,
    poseLandmarks: Float32Array,
    options: { signal?: AbortSignal } = {},
  ): Promise<FaceResult> {
    const start = performance.now();
    const { width: w, height: h } = image;
    const searchRoi = transformRect(
      boxRect(pointsDetection(poseLandmarks, LANDMARK_STRIDE, 11), w, h, FACE_FROM_POSE_ALIGNMENT),
      w,
      h,
      FACE_FROM_POSE_TRANSFORM,
    );
    await throwIfCancelled(options.signal, 'face detection');
    const found = await this.detector.detect(image, toPixelRect(searchRoi, w, h));
    const faces: FaceLandmarks[] = [];
    let inference = 0;
    const first = found.detections[0];
    if (first) {
      await throwIfCancelled(options.signal, 'face landmarks');
      const roi = transformRect(
        boxRect(keypointBounds(first.keypoints, first.score), w, h, FACE_ALIGNMENT),
        w,
        h,
        FACE_FROM_DETECTION_KEYPOINTS_TRANSFORM,
      );
      const mesh = await this.mesh(image, roi, first);
      inference = mesh.inference;
      if (mesh.face) faces.push(mesh.face);
    }
    return {
      detections: found.detections,
      faces,
      bestScore: found.bestScore,
      timings: this.timings(found.timings, inference, start),
      searchRoi,
    };
  }

  private async mesh(
    image: RgbaImage,
    roi: NormalizedRect,
    detection: Detection,
  ): Promise<{ face: FaceLandmarks | null; inference: number }> {
    const crop = cropForLandmarks(image, roi, FACE_CROP);
    const t0 = performance.now();
    const out = await this.landmark.run(crop.tensor);
    const inference = performance.now() - t0;
    const presence = sigmoid(out.presence[0]);
    if (presence < FACE_PRESENCE_THRESHOLD) return { face: null, inference };
    const landmarks = landmarksFromCrop(out.landmarks, crop, roi, FACE_CROP);
    return { face: { detection, roi, presence, landmarks }, inference };
  }

  private timings(detector: Record<string, number>, inference: number, start: number): Record<string, number> {
    const timings: Record<string, number> = {};
    for (const [k, v] of Object.entries(detector)) timings[`faces.${k}`] = v;
    timings['mesh.inference'] = inference;
    timings.total = performance.now() - start;
    return timings;
  }

  /** Releases both sessions. */
  async dispose(): Promise<void> {
    await Promise.all(this.models.map((m) => m.dispose()));
  }
}
