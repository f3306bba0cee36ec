import { cropToTensor, warpToImage } from './cropToTensor';
import { sigmoid } from './decodeDetections';
import {
  decodeLandmarks,
  LANDMARK_STRIDE,
  POSE_HEATMAP_REFINE,
  projectLandmarks,
  projectWorldLandmarks,
  refineFromHeatmap,
  removeLandmarkLetterbox,
} from './landmarks';
import { type POSE_LANDMARK_MODEL, shapeOf } from './modelSpecs';
import type { PerceptionModel } from './PerceptionModel';
import { toPixelRect } from './roi';
import type { NormalizedRect, RgbaImage } from './types';

/** BlazePose's 33 body landmarks (the next 6 of the 39 are auxiliary: 2 for the ROI, 4 unused). */
export const POSE_LANDMARK_COUNT = 33;

/** `…__ThresholdingCalculator`: below this presence the crop holds no person. */
export const POSE_PRESENCE_THRESHOLD = 0.5;

/** One person's pose. */
export interface PoseLandmarks {
  /** The rotated crop the landmarks came from, normalised to the image. */
  roi: NormalizedRect;
  /** The landmark model's person presence, in [0,1]. */
  presence: number;
  /**
   * `[33,5]` row-major: x, y normalised to the image; z relative depth in the unit of x (smaller is
   * nearer the camera, the hips' midpoint at about 0); visibility and presence, probabilities.
   */
  landmarks: Float32Array;
  /** `[2,5]` as `landmarks`: BlazePose's auxiliary points (hip centre, body-size point). */
  auxiliary: Float32Array;
  /** `[33,3]` row-major, metres: x right, y down, z away from the camera, origin between the hips. */
  worldLandmarks: Float32Array;
  /** `[H,W]` row-major at the image's resolution: probability that the pixel shows the person. */
  mask: Float32Array;
  /** Milliseconds per stage: `preprocess` (crop), `inference`, `decode` (landmarks), `mask` (warp back). */
  timings: { preprocess: number; inference: number; decode: number; mask: number };
}

/**
 * BlazePose full's landmark stage as MediaPipe's `PoseLandmarkByRoiCpu` runs it: the ROI cropped to
 * 256×256 in [0,1] (edges replicated), landmarks decoded and refined on the 64×64 heatmap, the
 * letterbox removed, projected back through the ROI; world landmarks turned by the ROI's rotation;
 * the segmentation logits through the sigmoid and warped back to the image.
 */
export class PoseLandmarker {
  private readonly model: PerceptionModel<keyof typeof POSE_LANDMARK_MODEL.outputs>;

  /** @param model a session checked against {@link POSE_LANDMARK_MODEL} */
  constructor(model: PerceptionModel<keyof typeof POSE_LANDMARK_MODEL.outputs>) {
    this.model = model;
  }

  /**
   * Landmarks of the person in `roi`.
   * @param roi normalised to the image, e.g. from {@link personRoi}
   */
  async estimate(image: RgbaImage, roi: NormalizedRect): Promise<PoseLandmarks> {
    const t0 = performance.now();
    const [, h, w] = this.model.spec.input;
    const crop = cropToTensor(image, toPixelRect(roi, image.width, image.height), {
      width: w,
      height: h,
      range: [0, 1],
      border: 'replicate',
      keepAspectRatio: true,
    });
    const t1 = performance.now();
    const out = await this.model.run(crop.tensor);
    const t2 = performance.now();
    const [, hh, hw, hc] = shapeOf(this.model.spec.outputs.heatmap);
    const total = hc;
    const all = decodeLandmarks(out.landmarks, { count: total, valuesPerLandmark: 5, inputWidth: w, inputHeight: h });
    refineFromHeatmap(all, out.heatmap, hh, hw, hc, POSE_HEATMAP_REFINE);
    removeLandmarkLetterbox(all, crop.padding);
    projectLandmarks(all, roi);
    const n = POSE_LANDMARK_COUNT;
    const world = new Float32Array(n * 3);
    for (let i = 0; i < n * 3; i++) world[i] = out.world[i];
    projectWorldLandmarks(world, roi);
    const t3 = performance.now();
    const [, mh, mw] = shapeOf(this.model.spec.outputs.segmentation);
    const logits = out.segmentation;
    const probs = new Float32Array(logits.length);
    for (let i = 0; i < logits.length; i++) probs[i] = sigmoid(logits[i]);
    const mask = warpToImage(probs, mw, mh, crop.rect, image.width, image.height);
    const t4 = performance.now();
    return {
      roi,
      presence: out.presence[0],
      landmarks: all.slice(0, n * LANDMARK_STRIDE),
      auxiliary: all.slice(n * LANDMARK_STRIDE, (n + 2) * LANDMARK_STRIDE),
      worldLandmarks: world,
      mask,
      timings: { preprocess: t1 - t0, inference: t2 - t1, decode: t3 - t2, mask: t4 - t3 },
    };
  }
}
