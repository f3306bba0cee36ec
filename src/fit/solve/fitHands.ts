import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import type { FitCamera } from './FitCamera';
import { DEFAULT_HAND_WEIGHTS, HandFitProblem, type HandState, type HandWeights } from './HandFitProblem';
import type { HandSide } from './HandPoseSpace';
import type { KeypointObservations } from './KeypointFitProblem';
import { levenbergMarquardt, type MinimiseOptions, type StopReason } from './LevenbergMarquardt';

/** One hand's result. */
export interface HandFit {
  /** The hand. */
  side: HandSide;
  /** Its state. */
  state: HandState;
  /** Energy before and after. */
  initial: number;
  /** Energy after. */
  final: number;
  /** Energy per term after. */
  terms: Record<string, number>;
  /** Iterations. */
  iterations: number;
  /** Why it stopped. */
  reason: StopReason;
}

/**
 * Stage 2, hands: each hand with observations in turn (the left first, then the right with the left's
 * result held), from the mean hand (c = 0) and the wrist as stage 1 left it.
 * @returns `[J,3]` angle offsets to add to the body's (hands and wrists), and each hand's fit
 * @throws Error when the model has no hand keypoints or hand space; the signal's reason when aborted
 */
export async function fitHands(
  model: BodyKeypointModel,
  body: BodyState,
  camera: FitCamera,
  observations: Partial<Record<HandSide, KeypointObservations>>,
  options: Pick<MinimiseOptions, 'signal' | 'onIteration' | 'yieldControl' | 'maxIterations'> & {
    weights?: Partial<HandWeights>;
  } = {},
): Promise<{ offsets: Float64Array; fits: HandFit[] }> {
  const hands = model.hands;
  if (!hands) throw new Error('fitHands: the model has no hand keypoints or hand pose space');
  const offsets = new Float64Array(3 * model.evaluator.rig.jointCount);
  const fits: HandFit[] = [];
  const weights = { ...DEFAULT_HAND_WEIGHTS, ...options.weights };
  for (const side of ['left', 'right'] as const) {
    const o = observations[side];
    if (!o) continue;
    const problem = new HandFitProblem(
      model,
      hands.keypoints[side],
      hands.space,
      side,
      body,
      offsets,
      camera,
      o,
      weights,
    );
    const start: HandState = { wrist: new Float64Array(3), coefficients: new Float64Array(hands.space.componentCount) };
    const fit = await levenbergMarquardt(problem, start, {
      maxIterations: options.maxIterations ?? 30,
      signal: options.signal,
      yieldControl: options.yieldControl,
      onIteration: options.onIteration,
    });
    offsets.set(problem.offsetsOf(fit.state));
    fits.push({
      side,
      state: fit.state,
      initial: fit.initialEnergy,
      final: fit.energy,
      terms: fit.terms,
      iterations: fit.iterations,
      reason: fit.reason,
    });
  }
  return { offsets, fits };
}
