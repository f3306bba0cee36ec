import type { BodyParams } from '../../model/BodyParameters';
import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import { FitCamera, type FitCameraData } from './FitCamera';
import { initialiseFromTorso } from './initialiseFromTorso';
import {
  DEFAULT_STAGE1_WEIGHTS,
  KeypointFitProblem,
  type KeypointObservations,
  type Stage1Weights,
} from './KeypointFitProblem';
import { levenbergMarquardt, type StopReason } from './LevenbergMarquardt';

/** Body keypoints (BlazePose's 33) and the photo they came from, as plain typed data. */
export interface BodyFitInput {
  /** `[33,2]` row-major keypoints, pixels (origin top-left, v down). */
  keypoints: ArrayLike<number>;
  /** `[33]` visibility in [0, 1]. */
  visibility: ArrayLike<number>;
  /** `[33]` relative depths (MediaPipe's z: any scale and offset, larger is farther), optional. */
  depth?: ArrayLike<number>;
  /** Image width, pixels. */
  imageWidth: number;
  /** Image height, pixels. */
  imageHeight: number;
  /** EXIF `FocalLengthIn35mmFilm`, mm; the default field of view when absent. */
  focalLength35mm?: number;
}

/** Fit stages. */
export type FitStage = 'initialise' | 'body';

/** One iteration's progress. */
export interface FitProgress {
  /** The stage. */
  stage: FitStage;
  /** Iteration within the stage, from 1. */
  iteration: number;
  /** Energy after it. */
  energy: number;
  /** Energy per term. */
  terms: Record<string, number>;
}

/** Options of {@link fitBody}. */
export interface BodyFitOptions {
  /** Aborting it stops the fit within one iteration (the promise rejects with its reason). */
  signal?: AbortSignal;
  /** Called after every iteration. */
  onProgress?: (progress: FitProgress) => void;
  /** Energy weights (default {@link DEFAULT_STAGE1_WEIGHTS}). */
  weights?: Partial<Stage1Weights>;
  /** Keypoints below this visibility get weight 0 and are left to the prior (default 0.5). */
  minVisibility?: number;
  /** Stage 1's iteration limit (default 60). */
  maxIterations?: number;
  /** Awaited before each iteration (see `MinimiseOptions.yieldControl`). */
  yieldControl?: () => Promise<void>;
}

/** One stage's energies. */
export interface StageEnergy {
  /** The stage. */
  stage: FitStage;
  /** Energy at its start. */
  initial: number;
  /** Energy at its end. */
  final: number;
  /** Energy per term at its end. */
  terms: Record<string, number>;
  /** Iterations run. */
  iterations: number;
  /** Why it stopped. */
  reason: StopReason;
  /** Wall time, milliseconds. */
  milliseconds: number;
}

/**
 * Fitted parameters in {@link BodyParams} form: `surface` and `expression` empty (zero), skeleton
 * `coefficients` `[K]` β^k and `attributeOffsets` `[A]` zeros, pose `rotations` `[J,3]` XYZ Euler
 * radians, `translation` `[3]` metres.
 */
export interface FittedParameters extends BodyParams {
  /** `[0]` the surface stays at its mean. */
  surface: number[];
  /** `[0]` no expression. */
  expression: number[];
  /** β^k and zero offsets. */
  skeleton: { coefficients: number[]; attributeOffsets: number[] };
  /** Angles and translation. */
  pose: { rotations: number[]; translation: number[] };
}

/** What {@link fitBody} returns. */
export interface BodyFitResult {
  /** The fitted parameters as `BodyParameters.setParams` takes them (surface and expression at zero). */
  parameters: FittedParameters;
  /** `[L]` the pose prior's latent z. */
  latent: number[];
  /** The camera. */
  camera: FitCameraData;
  /** Per stage. */
  energies: StageEnergy[];
  /** `[33,2]` the fitted model's keypoints projected, pixels. */
  projected: number[];
}

function checkArray(what: string, a: ArrayLike<number> | undefined, length: number): void {
  if (!a || typeof a.length !== 'number') throw new Error(`fitBody: ${what} is missing`);
  if (a.length !== length) throw new Error(`fitBody: ${what} has ${a.length} values, expected ${length}`);
  for (let i = 0; i < a.length; i++) {
    if (!Number.isFinite(a[i])) throw new Error(`fitBody: ${what}[${i}] is ${a[i]}, not a finite number`);
  }
}

/** Weighted observations from the input: c_n = visibility_n where it is ≥ `minVisibility`, else 0. */
export function observationsOf(input: BodyFitInput, count: number, minVisibility = 0.5): KeypointObservations {
  checkArray('keypoints', input.keypoints, 2 * count);
  checkArray('visibility', input.visibility, count);
  if (input.depth !== undefined) checkArray('depth', input.depth, count);
  const weights = Float64Array.from(input.visibility, (v) => (v >= minVisibility ? Math.min(v, 1) : 0));
  const seen = weights.reduce((n, c) => n + (c > 0 ? 1 : 0), 0);
  if (seen === 0) throw new Error(`fitBody: no keypoint is visible (every visibility is below ${minVisibility})`);
  const points = Float64Array.from(input.keypoints);
  let [u0, v0, u1, v1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < count; i++) {
    if (weights[i] === 0) continue;
    u0 = Math.min(u0, points[2 * i]);
    u1 = Math.max(u1, points[2 * i]);
    v0 = Math.min(v0, points[2 * i + 1]);
    v1 = Math.max(v1, points[2 * i + 1]);
  }
  const scale = Math.max(u1 - u0, v1 - v0);
  if (!(scale > 1))
    throw new Error(`fitBody: the visible keypoints span ${scale} pixels; the person is too small to fit`);
  return { points, weights, depth: input.depth ? Float64Array.from(input.depth) : null, scale };
}

/**
 * Stage 1 of the single-photo fit (docs/fitting.md): the skeleton β^k, global orientation and
 * translation, and the body pose in the VAE prior's latent space, from 2D body keypoints (and their
 * relative depths when given), by Levenberg–Marquardt from the torso initialisation. Runs without
 * the DOM (a Worker's `fit.worker.ts` wraps it).
 * @throws Error naming the bad input (wrong length, NaN, nothing visible, no torso); the signal's
 *   reason when aborted
 */
export async function fitBody(
  model: BodyKeypointModel,
  input: BodyFitInput,
  options: BodyFitOptions = {},
): Promise<BodyFitResult> {
  const camera = FitCamera.fromFocal35mm(input.imageWidth, input.imageHeight, input.focalLength35mm);
  const observations = observationsOf(input, model.count, options.minVisibility);
  const weights: Stage1Weights = { ...DEFAULT_STAGE1_WEIGHTS, ...options.weights };
  const energies: StageEnergy[] = [];
  const signal = options.signal;
  let t0 = performance.now();
  const start = await initialiseFromTorso(model, camera, observations, weights, signal);
  const problem = new KeypointFitProblem(model, camera, observations, weights);
  const initial = problem.energy(start);
  energies.push({
    stage: 'initialise',
    initial: initial.energy,
    final: initial.energy,
    terms: initial.terms,
    iterations: 0,
    reason: 'energy converged',
    milliseconds: performance.now() - t0,
  });
  options.onProgress?.({ stage: 'initialise', iteration: 0, energy: initial.energy, terms: initial.terms });
  t0 = performance.now();
  const fit = await levenbergMarquardt(problem, start, {
    maxIterations: options.maxIterations ?? 60,
    signal,
    yieldControl: options.yieldControl,
    onIteration: (r) =>
      options.onProgress?.({ stage: 'body', iteration: r.iteration, energy: r.energy, terms: r.terms }),
  });
  energies.push({
    stage: 'body',
    initial: fit.initialEnergy,
    final: fit.energy,
    terms: fit.terms,
    iterations: fit.iterations,
    reason: fit.reason,
    milliseconds: performance.now() - t0,
  });
  return {
    parameters: parametersOf(model, fit.state),
    latent: Array.from(fit.state.latent),
    camera: camera.toData(),
    energies,
    projected: Array.from(problem.project(fit.state)),
  };
}

/** A state as `BodyParameters.setParams` takes it. */
export function parametersOf(model: BodyKeypointModel, state: BodyState): BodyFitResult['parameters'] {
  const rig = model.evaluator.rig;
  return {
    surface: [],
    expression: [],
    skeleton: { coefficients: Array.from(state.skeleton), attributeOffsets: new Array(rig.attributeCount).fill(0) },
    pose: { rotations: Array.from(model.rotationsOf(state)), translation: Array.from(state.translation) },
  };
}
