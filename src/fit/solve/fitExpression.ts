import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import { DEFAULT_EXPRESSION_WEIGHTS, ExpressionFitProblem, type ExpressionWeights } from './ExpressionFitProblem';
import type { FitCamera } from './FitCamera';
import type { KeypointObservations } from './KeypointFitProblem';
import { levenbergMarquardt, type MinimiseOptions, type MinimiseResult } from './LevenbergMarquardt';

/**
 * Stage 2, expressions: the face keypoints linearised at the fitted body (`body` with the hands'
 * angle `offsets`), then {@link ExpressionFitProblem} from β^f = 0 (30 iterations at most).
 * @throws Error when the model has no face keypoints or expressions; the signal's reason when aborted
 */
export async function fitExpression(
  model: BodyKeypointModel,
  body: BodyState,
  offsets: Float64Array | null,
  camera: FitCamera,
  observations: KeypointObservations,
  options: Pick<MinimiseOptions, 'signal' | 'onIteration' | 'yieldControl' | 'maxIterations'> & {
    weights?: Partial<ExpressionWeights>;
  } = {},
): Promise<MinimiseResult<Float64Array> & { aligned: Float64Array }> {
  const face = model.face;
  if (!face) throw new Error('fitExpression: the model has no face keypoints or no expressions');
  model.evaluator.meshes[0].expressionCoefficients.fill(0);
  model.poseRig(body, offsets, { rest: true });
  const { q0, a } = face.linearise();
  const problem = new ExpressionFitProblem(q0, a, camera, observations, {
    ...DEFAULT_EXPRESSION_WEIGHTS,
    ...options.weights,
  });
  const fit = await levenbergMarquardt(problem, new Float64Array(face.expressionCount), {
    maxIterations: options.maxIterations ?? 30,
    signal: options.signal,
    yieldControl: options.yieldControl,
    onIteration: options.onIteration,
  });
  return { ...fit, aligned: problem.aligned(fit.state) };
}
