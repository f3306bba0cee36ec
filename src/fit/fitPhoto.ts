import { type PhotoFitProgress, type PhotoFitResult, PhotoFitter } from './PhotoFitter';
import type { Detection } from './perception/types';
import { loadPhoto, type Photo } from './photo/loadPhoto';
import type { BodyFitResult } from './solve/fitBody';

/** Options of {@link fitPhoto}. */
export interface FitPhotoOptions {
  /** Cancels the fit (the promise rejects with an `AbortError`). */
  signal?: AbortSignal;
  /** Called as the fit moves on (perception, then the solver). */
  onProgress?: (progress: PhotoFitProgress) => void;
  /** The body model's `model.json` (default: the app's bundled model, `<BASE_URL>models/default/model.json`). */
  modelUrl?: string;
  /** Which detected person to fit (index into `detections.people` of an earlier result; default the best). */
  person?: number;
}

/** What {@link fitPhoto} returns. */
export interface FitPhotoResult {
  /** The body's parameters as `BodyParameters.setParams` takes them (surface and expression zero). */
  parameters: BodyFitResult['parameters'];
  /** The fitted camera (focal length in pixels, field of view, where the focal length came from). */
  camera: BodyFitResult['camera'];
  /** What perception found: every person (best first), the one fitted, its 33 keypoints `[33,2]` pixels and visibility `[33]`. */
  detections: { people: Detection[]; person: number; keypoints: number[]; visibility: number[] };
  /** The fitted person's mask: `data` `[height,width]` row-major probabilities at the photo's resolution. */
  mask: { width: number; height: number; data: Float32Array };
  /** The solver's stages with their energies, iterations and why each stopped. */
  energies: BodyFitResult['energies'];
  /** Milliseconds: perception, solve, total. */
  timings: { perception: number; solve: number; total: number };
  /** The whole result, for drawing (the fitted mesh through the camera, the hands, the inputs). */
  detail: PhotoFitResult;
}

const fitters = new Map<string, PhotoFitter>();

/**
 * Fits the body to the person in `image` in this browser, without React: the photo is decoded here
 * (EXIF orientation applied, downscaled), perception and the solver run in Web Workers, and nothing is
 * requested beyond the page's origin. The Workers stay up for later calls.
 * @throws PhotoError for a file that is no usable image, PhotoFitError when no person can be fitted,
 *   an `AbortError` when cancelled
 */
export async function fitPhoto(image: Blob | ImageBitmap, options: FitPhotoOptions = {}): Promise<FitPhotoResult> {
  const modelUrl =
    options.modelUrl ?? new URL(`${import.meta.env.BASE_URL}models/default/model.json`, globalThis.location.href).href;
  let fitter = fitters.get(modelUrl);
  if (!fitter) {
    fitter = new PhotoFitter(modelUrl);
    fitters.set(modelUrl, fitter);
  }
  const photo: Photo =
    image instanceof Blob
      ? await loadPhoto(image)
      : {
          bitmap: image,
          width: image.width,
          height: image.height,
          format: 'png',
          exif: {},
          sourceWidth: image.width,
          sourceHeight: image.height,
        };
  const detail = await fitter.fit(photo, options);
  const { pose } = detail.perception.pose;
  return {
    parameters: detail.fit.parameters,
    camera: detail.fit.camera,
    detections: {
      people: detail.people,
      person: detail.person,
      keypoints: Array.from(detail.input.keypoints),
      visibility: Array.from(detail.input.visibility),
    },
    mask: { width: photo.width, height: photo.height, data: pose.mask },
    energies: detail.fit.energies,
    timings: {
      perception: detail.milliseconds.perception,
      solve: detail.milliseconds.solve,
      total: detail.milliseconds.perception + detail.milliseconds.solve,
    },
    detail,
  };
}
