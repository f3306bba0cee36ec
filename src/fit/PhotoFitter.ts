import { FitWorkerClient } from './FitWorkerClient';
import { PerceptionClient } from './perception/PerceptionClient';
import { PerceptionError } from './perception/PerceptionError';
import type { PerceptionResult, PerceptionStage } from './perception/protocol';
import type { Detection } from './perception/types';
import type { Photo } from './photo/loadPhoto';
import type { FittedMesh } from './solve/FitWorkerHost';
import type { BodyFitInput, BodyFitResult, FitStage, HandKeypoints } from './solve/fitBody';
import { shrinkMask } from './solve/shrinkMask';

/** Why a photo could not be fitted, for the UI to pick its help text. */
export type PhotoFitErrorCode = 'no-person' | 'person-too-small' | 'models' | 'fit';

/** A photo the fitter could not fit, with the reason in words. */
export class PhotoFitError extends Error {
  /** What went wrong. */
  readonly code: PhotoFitErrorCode;

  /**
   * @param code what went wrong
   * @param message the user-facing explanation
   */
  constructor(code: PhotoFitErrorCode, message: string) {
    super(message);
    this.name = 'PhotoFitError';
    this.code = code;
  }
}

/** Where a fit is: perception's stages, then the solver's. */
export interface PhotoFitProgress {
  /** `perception` (models, people, landmarks) or `solve` (the solver's stages). */
  phase: 'perception' | 'solve';
  /** The perception stage or the solver stage. */
  stage: PerceptionStage | FitStage;
  /** The solver's iteration (0 during perception). */
  iteration: number;
  /** 0 to 1 over the whole fit (perception is the first half). */
  fraction: number;
}

/** What {@link PhotoFitter.fit} returns. */
export interface PhotoFitResult {
  /** Every person the detector found, best first (normalised boxes): more than one lets the user pick. */
  people: Detection[];
  /** Index into `people` of the person fitted. */
  person: number;
  /** The detections of that person (pose landmarks, hands). */
  perception: PerceptionResult;
  /** The keypoints handed to the solver, pixels of the photo. */
  input: BodyFitInput;
  /** The solver's result: parameters, camera, energies, the fitted keypoints projected. */
  fit: BodyFitResult;
  /** The fitted body's base mesh in the camera's frame and through the fitted camera (pixels). */
  mesh: FittedMesh;
  /** Milliseconds in perception and in the solver. */
  milliseconds: { perception: number; solve: number };
}

/** Options of {@link PhotoFitter.fit}. */
export interface PhotoFitOptions {
  /** Which detected person to fit (index into the previous result's `people`; default the best). */
  person?: number;
  /** Cancels perception and the solver. */
  signal?: AbortSignal;
  /** Called as the fit moves on. */
  onProgress?: (progress: PhotoFitProgress) => void;
}

/** The person's landmarks must span at least this many pixels of the photo's height to be fitted. */
export const MIN_PERSON_PIXELS = 96;
/** BlazePose's left and right wrists. */
const WRISTS = { left: 15, right: 16 } as const;
/** Iterations the solver's stage 1 takes at most (its default schedule: 20 + 60), for the progress bar. */
const SOLVE_ITERATIONS = 80;
/** Iterations stage 3 takes at most (4 rounds of up to 10), for the progress bar. */
const SURFACE_ITERATIONS = 40;

/**
 * The whole fit's fraction (0.5 to 1 while solving) at `iteration` of solver stage `stage`: stage 1 takes
 * the first 0.3, hands and expressions the next 0.05, the surface the last 0.15.
 */
function solveFraction(stage: FitStage, iteration: number): number {
  if (stage === 'initialise') return 0.5;
  if (stage === 'body') return 0.5 + 0.3 * Math.min(1, iteration / SOLVE_ITERATIONS);
  if (stage === 'surface') return 0.85 + 0.15 * Math.min(1, iteration / SURFACE_ITERATIONS);
  return 0.85;
}

/**
 * Single-photo fitting in the page's own Workers: MediaPipe's pose and hands on onnxruntime-web (the
 * models are fetched from this origin on the first fit), then the solver (skeleton, pose, hands). The
 * photo never leaves the browser.
 */
export class PhotoFitter {
  private perception: PerceptionClient | null = null;
  private solver: FitWorkerClient | null = null;

  /**
   * @param modelUrl the body model's `model.json` on this origin (the solver loads it in its Worker)
   * @param clients stand-ins for the two Workers' clients (tests); made on the first fit otherwise
   */
  constructor(
    private readonly modelUrl: string,
    clients: { perception?: PerceptionClient; solver?: FitWorkerClient } = {},
  ) {
    this.perception = clients.perception ?? null;
    this.solver = clients.solver ?? null;
  }

  /**
   * Finds the people in `photo`, the pose and hands of one, and fits the body to them.
   * @throws PhotoFitError `no-person`, `person-too-small`, `models` (perception's files missing or broken)
   * or `fit`; an `AbortError` when cancelled
   */
  async fit(photo: Photo, options: PhotoFitOptions = {}): Promise<PhotoFitResult> {
    const { signal, onProgress } = options;
    this.perception ??= new PerceptionClient();
    this.solver ??= new FitWorkerClient(this.modelUrl);
    const started = performance.now();
    const copy = await createImageBitmap(photo.bitmap);
    let perception: PerceptionResult;
    try {
      perception = await this.perception.perceive(copy, {
        person: options.person,
        hands: true,
        face: true,
        signal,
        onProgress: (stage, fraction) =>
          onProgress?.({ phase: 'perception', stage, iteration: 0, fraction: 0.5 * fraction }),
      });
    } catch (error) {
      throw translatePerceptionError(error);
    }
    const perceived = performance.now();
    const input = fitInput(photo, perception);
    const { result: fit, mesh } = await this.solver
      .fit(input, {
        signal,
        faceMesh: faceMeshPixels(perception, photo.width, photo.height),
        onProgress: (p) =>
          onProgress?.({
            phase: 'solve',
            stage: p.stage,
            iteration: p.iteration,
            fraction: solveFraction(p.stage, p.iteration),
          }),
      })
      .catch((error: unknown) => {
        if (error instanceof Error && error.name === 'AbortError') throw error;
        const reason = (error instanceof Error ? error.message : String(error)).replace(
          /^the fit failed: (fit: )?/,
          '',
        );
        throw new PhotoFitError('fit', `The body could not be fitted to this photo: ${reason}.`);
      });
    return {
      people: perception.pose.detections,
      person: perception.pose.person,
      perception,
      input,
      fit,
      mesh,
      milliseconds: { perception: perceived - started, solve: performance.now() - perceived },
    };
  }

  /** Stops both Workers. */
  dispose(): void {
    this.perception?.dispose();
    this.solver?.dispose();
    this.perception = null;
    this.solver = null;
  }
}

/**
 * Outer eye corners must lie this many pixels apart for the expressions to be fitted: on smaller faces the
 * 14 face keypoints are a few pixels apart and the fit turns detection noise into expressions (a 360 px
 * render of a whole body, eyes ~9 px apart, came out puckered).
 */
export const MIN_EYE_SPAN_PIXELS = 24;
/** MediaPipe face mesh indices of the outer eye corners. */
const EYE_CORNERS = [33, 263] as const;

/**
 * `[468,2]` pixels of the chosen person's face mesh, or `undefined` when no face was found or it is too
 * small to fit expressions from ({@link MIN_EYE_SPAN_PIXELS}).
 */
export function faceMeshPixels(perception: PerceptionResult, width: number, height: number): number[] | undefined {
  const face = perception.face?.faces[0];
  if (!face) return undefined;
  const out = new Array<number>(936);
  for (let i = 0; i < 468; i++) {
    out[2 * i] = face.landmarks[5 * i] * width;
    out[2 * i + 1] = face.landmarks[5 * i + 1] * height;
  }
  const [a, b] = EYE_CORNERS;
  const span = Math.hypot(out[2 * a] - out[2 * b], out[2 * a + 1] - out[2 * b + 1]);
  return span >= MIN_EYE_SPAN_PIXELS ? out : undefined;
}

function translatePerceptionError(error: unknown): Error {
  if (!(error instanceof PerceptionError)) return error instanceof Error ? error : new Error(String(error));
  if (error.code === 'cancelled') {
    const e = new Error('the fit was cancelled');
    e.name = 'AbortError';
    return e;
  }
  if (error.code === 'no-person') {
    const best = error.bestScore === undefined ? '' : ` (the best candidate scored ${error.bestScore.toFixed(2)})`;
    return new PhotoFitError(
      'no-person',
      `No person was found in the photo${best}. A photo of one person, most of the body in view, works best.`,
    );
  }
  if (error.code === 'model-missing' || error.code === 'model-corrupt' || error.code === 'model-mismatch') {
    return new PhotoFitError('models', `The person detector could not start: ${error.message}`);
  }
  return new PhotoFitError('fit', error.message);
}

/**
 * The solver's input from perception's landmarks: the 33 body keypoints in pixels with their visibility
 * and relative depth, each hand found near one of the person's wrists, and the person's mask (shrunk).
 * @throws PhotoFitError `person-too-small` when the visible landmarks span fewer than {@link MIN_PERSON_PIXELS}
 */
export function fitInput(photo: Pick<Photo, 'width' | 'height' | 'exif'>, perception: PerceptionResult): BodyFitInput {
  const { width, height } = photo;
  const lm = perception.pose.pose.landmarks;
  const keypoints = new Array<number>(66);
  const visibility = new Array<number>(33);
  const depth = new Array<number>(33);
  let top = Number.POSITIVE_INFINITY;
  let bottom = Number.NEGATIVE_INFINITY;
  for (let i = 0; i < 33; i++) {
    keypoints[2 * i] = lm[5 * i] * width;
    keypoints[2 * i + 1] = lm[5 * i + 1] * height;
    // MediaPipe's z is in the unit of x (the image's width), nearer is smaller: the solver's relative depth.
    depth[i] = lm[5 * i + 2] * width;
    visibility[i] = lm[5 * i + 3];
    if (visibility[i] >= 0.5) {
      top = Math.min(top, keypoints[2 * i + 1]);
      bottom = Math.max(bottom, keypoints[2 * i + 1]);
    }
  }
  const span = bottom - top;
  if (!(span >= MIN_PERSON_PIXELS)) {
    throw new PhotoFitError(
      'person-too-small',
      `The person is too small in the photo (${Number.isFinite(span) ? Math.round(span) : 0} pixels tall as seen; ` +
        `at least ${MIN_PERSON_PIXELS} are needed). Crop the photo closer to them, or use a larger one.`,
    );
  }
  const input: BodyFitInput = { keypoints, visibility, depth, imageWidth: width, imageHeight: height };
  if (photo.exif.focalLength35mm) input.focalLength35mm = photo.exif.focalLength35mm;
  // The person's mask for stage 3 (the surface), as bytes at most 640 pixels on a side; one with no
  // outline (empty or full) would only make the solver refuse the whole fit, so it is left out.
  const mask = perception.pose.pose.mask;
  if (mask.length === width * height) {
    const shrunk = shrinkMask(mask, width, height);
    let person = 0;
    for (const p of shrunk.data) if (p >= 128) person++;
    if (person > 0 && person < shrunk.data.length) input.mask = shrunk;
  }
  for (const side of ['left', 'right'] as const) {
    const hand = handNear(perception, keypoints, WRISTS[side], width, height);
    if (hand) input[side === 'left' ? 'leftHand' : 'rightHand'] = hand;
  }
  return input;
}

/**
 * The hand whose wrist lies nearest the pose's `wrist` landmark, within half the hand's size: the
 * pose's left and right are the person's, while the hand model's labels assume a mirrored photo, so
 * hands are told apart by where they are, which also keeps another person's hands out.
 */
function handNear(
  perception: PerceptionResult,
  body: number[],
  wrist: number,
  width: number,
  height: number,
): HandKeypoints | null {
  let best: HandKeypoints | null = null;
  let bestDistance = Number.POSITIVE_INFINITY;
  for (const hand of perception.hands?.hands ?? []) {
    const points = new Array<number>(42);
    let xmin = Number.POSITIVE_INFINITY;
    let xmax = Number.NEGATIVE_INFINITY;
    let ymin = Number.POSITIVE_INFINITY;
    let ymax = Number.NEGATIVE_INFINITY;
    for (let i = 0; i < 21; i++) {
      points[2 * i] = hand.landmarks[5 * i] * width;
      points[2 * i + 1] = hand.landmarks[5 * i + 1] * height;
      xmin = Math.min(xmin, points[2 * i]);
      xmax = Math.max(xmax, points[2 * i]);
      ymin = Math.min(ymin, points[2 * i + 1]);
      ymax = Math.max(ymax, points[2 * i + 1]);
    }
    const size = Math.hypot(xmax - xmin, ymax - ymin);
    const distance = Math.hypot(points[0] - body[2 * wrist], points[1] - body[2 * wrist + 1]);
    if (distance < 0.5 * size && distance < bestDistance) {
      best = { keypoints: points };
      bestDistance = distance;
    }
  }
  return best;
}
