import type { BodyParams } from '../../model/BodyParameters';
import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import { DistanceField, type MaskImage } from './DistanceField';
import type { ExpressionWeights } from './ExpressionFitProblem';
import { FitCamera, type FitCameraData } from './FitCamera';
import { fitExpression } from './fitExpression';
import { fitHands } from './fitHands';
import { fitSurface } from './fitSurface';
import type { HandWeights } from './HandFitProblem';
import type { HandSide } from './HandPoseSpace';
import { initialiseFromTorso } from './initialiseFromTorso';
import {
  DEFAULT_STAGE1_WEIGHTS,
  KeypointFitProblem,
  type KeypointObservations,
  type Stage1Weights,
} from './KeypointFitProblem';
import { levenbergMarquardt, type MinimiseResult, type StopReason } from './LevenbergMarquardt';
import type { SilhouetteWeights } from './SilhouetteFitProblem';

/** Stage 1's default schedule: priors ×10 for up to 20 iterations, then ×1 for up to 60. */
export const DEFAULT_SCHEDULE: readonly { prior: number; iterations?: number }[] = Object.freeze([
  { prior: 10, iterations: 20 },
  { prior: 1, iterations: 60 },
]);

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
  /** The person's left hand (stage 2), optional: MediaPipe's 21 hand landmarks. */
  leftHand?: HandKeypoints;
  /** The person's right hand (stage 2), optional. */
  rightHand?: HandKeypoints;
  /** The face (stage 2's expressions), optional: `[22,2]` in the model's `face` keypoint order. */
  face?: HandKeypoints;
  /**
   * The person's mask (stage 3, the surface), optional: `[H,W]` row-major probabilities over the whole
   * photo at any resolution of the photo's aspect (Float32Array in [0, 1], or Uint8Array in 0..255).
   */
  mask?: MaskImage;
}

/** One hand's (or the face's) detections. */
export interface HandKeypoints {
  /** `[n,2]` row-major, pixels: a hand's 21 in MediaPipe's hand landmark order, the face's 22 in the model's. */
  keypoints: ArrayLike<number>;
  /** `[n]` in [0, 1]; all 1 when absent. */
  visibility?: ArrayLike<number>;
}

/** Fit stages. */
export type FitStage = 'initialise' | 'body' | 'hands' | 'expression' | 'surface';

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
  /** Caps the iterations of each phase of stage 1's schedule (a phase without its own limit has 60). */
  maxIterations?: number;
  /** Stage 1's phases: the priors' weights × `prior`, up to `iterations` each (default {@link DEFAULT_SCHEDULE}). */
  schedule?: readonly { prior: number; iterations?: number }[];
  /** Stage 2's weights for the hands (default `DEFAULT_HAND_WEIGHTS`). */
  handWeights?: Partial<HandWeights>;
  /** Stage 2's weights for the expressions (default `DEFAULT_EXPRESSION_WEIGHTS`). */
  expressionWeights?: Partial<ExpressionWeights>;
  /** Stage 3's weights (default `DEFAULT_SILHOUETTE_WEIGHTS`). */
  surfaceWeights?: Partial<SilhouetteWeights>;
  /**
   * Data terms to use when the input has them (default all): `depth: false` fits stage 1 without the
   * relative depths, `mask: false` skips stage 3 (the evaluation's ablation: keypoints only, + depth, + mask).
   */
  terms?: { depth?: boolean; mask?: boolean };
  /** Awaited before each iteration (see `MinimiseOptions.yieldControl`). */
  yieldControl?: () => Promise<void>;
}

/** One stage's energies. */
export interface StageEnergy {
  /** The stage. */
  stage: FitStage;
  /** The hand, for a `hands` entry (one per fitted hand). */
  side?: HandSide;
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
 * Fitted parameters in {@link BodyParams} form: `surface` β^s from the mask or empty (zero), `expression`
 * β^f from the face or empty, skeleton
 * `coefficients` `[K]` β^k and `attributeOffsets` `[A]` zeros, pose `rotations` `[J,3]` XYZ Euler
 * radians, `translation` `[3]` metres.
 */
export interface FittedParameters extends BodyParams {
  /** `[S]` β^s from the mask (stage 3) or a vertex-centric model's shape, else `[0]` (the mean surface). */
  surface: number[];
  /** `[E]` β^f from the face keypoints, or `[0]` (none) without them. */
  expression: number[];
  /** β^k and zero offsets. */
  skeleton: { coefficients: number[]; attributeOffsets: number[] };
  /** Angles and translation. */
  pose: { rotations: number[]; translation: number[] };
}

/** What {@link fitBody} returns. */
export interface BodyFitResult {
  /** The fitted parameters as `BodyParameters.setParams` takes them. */
  parameters: FittedParameters;
  /** `[L]` the pose prior's latent z. */
  latent: number[];
  /** Per fitted hand: `[K]` hand pose coefficients c and `[3]` wrist offsets (radians). */
  hands: { side: HandSide; coefficients: number[]; wrist: number[] }[];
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

/** Weighted body observations from the input: c_n = visibility_n where it is ≥ `minVisibility`, else 0. */
export function observationsOf(input: BodyFitInput, count: number, minVisibility = 0.5): KeypointObservations {
  return observe('', input.keypoints, input.visibility, input.depth, count, minVisibility);
}

/** Hand or face observations (visibility 1 where not given); `what` names them in errors. */
function partObservations(
  what: string,
  part: HandKeypoints,
  count: number,
  minVisibility: number,
): KeypointObservations {
  const visibility = part.visibility ?? new Float64Array(count).fill(1);
  return observe(`${what}.`, part.keypoints, visibility, undefined, count, minVisibility);
}

function observe(
  prefix: string,
  keypoints: ArrayLike<number>,
  visibility: ArrayLike<number>,
  depth: ArrayLike<number> | undefined,
  count: number,
  minVisibility: number,
): KeypointObservations {
  checkArray(`${prefix}keypoints`, keypoints, 2 * count);
  checkArray(`${prefix}visibility`, visibility, count);
  if (depth !== undefined) checkArray(`${prefix}depth`, depth, count);
  const weights = Float64Array.from(visibility, (v) => (v >= minVisibility ? Math.min(v, 1) : 0));
  const seen = weights.reduce((n, c) => n + (c > 0 ? 1 : 0), 0);
  if (seen === 0) {
    throw new Error(`fitBody: no ${prefix}keypoint is visible (every visibility is below ${minVisibility})`);
  }
  const points = Float64Array.from(keypoints);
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
  return { points, weights, depth: depth ? Float64Array.from(depth) : null, scale };
}

/**
 * Stage 1 of the single-photo fit (docs/fitting.md): the skeleton β^k, global orientation and
 * translation, and the body pose in the VAE prior's latent space, from 2D body keypoints (and their
 * relative depths when given), by Levenberg–Marquardt from the torso initialisation; then stage 2
 * (hands, expressions) and stage 3 (the surface β^s from `input.mask`) where the input has them. Runs
 * without the DOM (a Worker's `fit.worker.ts` wraps it).
 * @throws Error naming the bad input (wrong length, NaN, nothing visible, no torso, a bad mask); the signal's
 *   reason when aborted
 */
export async function fitBody(
  model: BodyKeypointModel,
  input: BodyFitInput,
  options: BodyFitOptions = {},
): Promise<BodyFitResult> {
  const camera = FitCamera.fromFocal35mm(input.imageWidth, input.imageHeight, input.focalLength35mm);
  const minVisibility = options.minVisibility ?? 0.5;
  const observations = observationsOf(
    options.terms?.depth === false ? { ...input, depth: undefined } : input,
    model.count,
    minVisibility,
  );
  const handInputs: Partial<Record<HandSide, KeypointObservations>> = {};
  for (const side of ['left', 'right'] as const) {
    const hand = side === 'left' ? input.leftHand : input.rightHand;
    if (!hand) continue;
    if (!model.hands) throw new Error('fitBody: hand keypoints given, but the model has no hand pose space');
    handInputs[side] = partObservations(`${side}Hand`, hand, model.hands.keypoints[side].count, minVisibility);
  }
  if (input.face && !model.face)
    throw new Error('fitBody: face keypoints given, but the model has no face set or expressions');
  const faceInput =
    input.face && model.face ? partObservations('face', input.face, model.face.keypoints.count, minVisibility) : null;
  let field: DistanceField | null = null;
  if (input.mask && options.terms?.mask !== false) {
    try {
      field = DistanceField.fromMask(input.mask);
    } catch (error) {
      throw new Error(`fitBody: ${(error as Error).message}`);
    }
  }
  const weights: Stage1Weights = { ...DEFAULT_STAGE1_WEIGHTS, ...options.weights };
  const energies: StageEnergy[] = [];
  const signal = options.signal;
  let t0 = performance.now();
  const torso = await initialiseFromTorso(model, camera, observations, weights, signal);
  const start = torso.state;
  const problem = new KeypointFitProblem(model, camera, observations, weights);
  const initial = problem.energy(start);
  energies.push({
    stage: 'initialise',
    initial: initial.energy,
    final: initial.energy,
    terms: initial.terms,
    iterations: torso.iterations,
    reason: torso.reason,
    milliseconds: performance.now() - t0,
  });
  options.onProgress?.({ stage: 'initialise', iteration: 0, energy: initial.energy, terms: initial.terms });
  t0 = performance.now();
  // Annealing: the priors start `prior`× stronger and relax to their weights (SMPLify's schedule,
  // shorter), so that the first steps move the body as a whole before single limbs chase keypoints.
  const schedule = options.schedule ?? DEFAULT_SCHEDULE;
  let state = start;
  let iterations = 0;
  let fit: MinimiseResult<BodyState> | null = null;
  for (const step of schedule) {
    const scaled = { ...weights, latent: weights.latent * step.prior, skeleton: weights.skeleton * step.prior };
    const phase = new KeypointFitProblem(model, camera, observations, scaled);
    fit = await levenbergMarquardt(phase, state, {
      maxIterations: Math.min(step.iterations ?? 60, options.maxIterations ?? Number.POSITIVE_INFINITY),
      signal,
      yieldControl: options.yieldControl,
      onIteration: (r) => {
        options.onProgress?.({ stage: 'body', iteration: iterations + r.iteration, energy: r.energy, terms: r.terms });
      },
    });
    iterations += fit.iterations;
    state = fit.state;
  }
  if (!fit) throw new Error('fitBody: the schedule is empty');
  const final = problem.energy(state);
  energies.push({
    stage: 'body',
    initial: initial.energy,
    final: final.energy,
    terms: final.terms,
    iterations,
    reason: fit.reason,
    milliseconds: performance.now() - t0,
  });
  let offsets: Float64Array | null = null;
  const hands: BodyFitResult['hands'] = [];
  if (handInputs.left || handInputs.right) {
    t0 = performance.now();
    let stageIteration = 0;
    const result = await fitHands(model, state, camera, handInputs, {
      signal,
      yieldControl: options.yieldControl,
      weights: options.handWeights,
      onIteration: (r) =>
        options.onProgress?.({ stage: 'hands', iteration: ++stageIteration, energy: r.energy, terms: r.terms }),
    });
    const ms = (performance.now() - t0) / result.fits.length;
    offsets = result.offsets;
    for (const h of result.fits) {
      energies.push({
        stage: 'hands',
        side: h.side,
        initial: h.initial,
        final: h.final,
        terms: h.terms,
        iterations: h.iterations,
        reason: h.reason,
        milliseconds: ms,
      });
      hands.push({ side: h.side, coefficients: Array.from(h.state.coefficients), wrist: Array.from(h.state.wrist) });
    }
  }
  let expression: number[] = [];
  if (faceInput) {
    t0 = performance.now();
    const e = await fitExpression(model, state, offsets, camera, faceInput, {
      signal,
      yieldControl: options.yieldControl,
      weights: options.expressionWeights,
      onIteration: (r) =>
        options.onProgress?.({ stage: 'expression', iteration: r.iteration, energy: r.energy, terms: r.terms }),
    });
    energies.push({
      stage: 'expression',
      initial: e.initialEnergy,
      final: e.energy,
      terms: e.terms,
      iterations: e.iterations,
      reason: e.reason,
      milliseconds: performance.now() - t0,
    });
    expression = Array.from(e.state);
  }
  let surface: number[] = [];
  if (field) {
    // Last, on the fitted pose with the hands; the expressions' few outline pixels are left out of its mesh.
    t0 = performance.now();
    const s = await fitSurface(model, state, offsets, camera, field, {
      signal,
      yieldControl: options.yieldControl,
      weights: options.surfaceWeights,
      onIteration: (r) =>
        options.onProgress?.({ stage: 'surface', iteration: r.iteration, energy: r.energy, terms: r.terms }),
    });
    energies.push({
      stage: 'surface',
      initial: s.initial,
      final: s.final,
      terms: s.terms,
      iterations: s.iterations,
      reason: s.reason,
      milliseconds: performance.now() - t0,
    });
    surface = Array.from(s.surface);
  }
  const parameters = parametersOf(model, state, offsets);
  parameters.expression = expression;
  // A vertex-centric model's shape moves the surface in stage 1 already; stage 3 (ours) replaces it.
  parameters.surface = surface.length > 0 ? surface : Array.from(model.shapeOf(state).surface ?? []);
  return {
    parameters,
    latent: Array.from(state.latent),
    hands,
    camera: camera.toData(),
    energies,
    projected: Array.from(problem.project(state)),
  };
}

/** A state (with later stages' angle `offsets` `[J,3]`) as `BodyParameters.setParams` takes it. */
export function parametersOf(
  model: BodyKeypointModel,
  state: BodyState,
  offsets: Float64Array | null = null,
): BodyFitResult['parameters'] {
  const rig = model.evaluator.rig;
  return {
    surface: [],
    expression: [],
    skeleton: {
      coefficients: Array.from(model.shapeOf(state).skeleton),
      attributeOffsets: new Array(rig.attributeCount).fill(0),
    },
    pose: { rotations: Array.from(model.rotationsOf(state, offsets)), translation: Array.from(state.translation) },
  };
}
