import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import type { FitCamera } from './FitCamera';
import { KeypointFitProblem, type KeypointObservations, type Stage1Weights } from './KeypointFitProblem';
import { levenbergMarquardt, type StopReason } from './LevenbergMarquardt';
import { multiply3, rotationVectorToMatrix } from './rotation';

/** What {@link initialiseFromTorso} returns. */
export interface TorsoInitialisation {
  /** The starting state. */
  state: BodyState;
  /** Its energy on the four torso keypoints. */
  energy: number;
  /** Iterations of both yaw signs' runs together. */
  iterations: number;
  /** Why the kept run stopped. */
  reason: StopReason;
}

/** BlazePose indices of the torso: left and right shoulder, left and right hip. */
export const TORSO = Object.freeze({ leftShoulder: 11, rightShoulder: 12, leftHip: 23, rightHip: 24 });
/** BlazePose's nose and ears: with the shoulders, what an upper-body photo starts from. */
const HEAD = [0, 7, 8];

const mid = (p: ArrayLike<number>, a: number, b: number, dim: number) =>
  Array.from({ length: dim }, (_, c) => (p[dim * a + c] + p[dim * b + c]) / 2);

/**
 * The global orientation and translation from the torso keypoints, at the mean skeleton and the
 * prior's mean pose (z = 0). Closed form first (weak perspective): depth d = f·H₃/h from the torso's
 * height in metres H₃ and pixels h; roll from the torso's image direction; yaw from the shoulders'
 * foreshortening, |ψ| = acos(w·d / (f·W₃)), facing the camera when the left shoulder is right of the
 * right one in the image; then a few Levenberg–Marquardt steps over (ω, τ) alone on the four torso
 * points, from both signs of the yaw, keeping the lower energy.
 * Upper-body photos (hips not visible): the hips are placed for the closed form where the mean torso
 * would put them below the seen shoulders (perpendicular to the shoulder line, away from the head), and
 * the steps fit the shoulders and the visible head points instead of the torso's four.
 * @returns the state, its torso-only energy, the iterations of both runs and the kept run's stop reason
 * @throws Error when a shoulder has zero weight (the shoulders are needed to start)
 */
export async function initialiseFromTorso(
  model: BodyKeypointModel,
  camera: FitCamera,
  observations: KeypointObservations,
  weights: Stage1Weights,
  signal?: AbortSignal,
): Promise<TorsoInitialisation> {
  const { leftShoulder: ls, rightShoulder: rs, leftHip: lh, rightHip: rh } = TORSO;
  const seen = (i: number) => observations.weights[i] > 0;
  const missing = Object.entries(TORSO).filter(([, i]) => !seen(i));
  if (!seen(ls) || !seen(rs)) {
    throw new Error(
      `fit: both shoulders must be visible to start; not seen: ${missing.map(([name]) => name).join(', ')}`,
    );
  }
  const upperBody = !seen(lh) || !seen(rh);
  const rest = model.createState();
  const q = new Float64Array(3 * model.count);
  model.evaluate(rest, q);
  const root = Array.from(model.evaluator.rig.jointPositions.subarray(0, 3));
  const o = Float64Array.from(observations.points);
  const shoulders3 = mid(q, ls, rs, 3);
  const hips3 = mid(q, lh, rh, 3);
  const height3 = Math.hypot(...shoulders3.map((v, i) => v - hips3[i]));
  const width3 = Math.hypot(q[3 * ls] - q[3 * rs], q[3 * ls + 1] - q[3 * rs + 1], q[3 * ls + 2] - q[3 * rs + 2]);
  if (upperBody) placeHips(o, observations.weights, height3 / width3);
  const shoulders2 = mid(o, ls, rs, 2);
  const hips2 = mid(o, lh, rh, 2);
  const up = [shoulders2[0] - hips2[0], shoulders2[1] - hips2[1]];
  const height2 = Math.max(Math.hypot(up[0], up[1]), 1);
  const d = (camera.focalPx * height3) / height2;
  // Image up is −v; the roll turns the body's +Y onto the torso's image direction (about the view axis).
  const roll = Math.atan2(-up[0], -up[1]);
  const width2 = Math.hypot(o[2 * ls] - o[2 * rs], o[2 * ls + 1] - o[2 * rs + 1]);
  const yaw = Math.acos(Math.min(1, (width2 * d) / (camera.focalPx * width3)));
  // Across the torso's image axis: + when the left shoulder lies to the image right of the right one.
  const across = (o[2 * ls] - o[2 * rs]) * -up[1] - (o[2 * ls + 1] - o[2 * rs + 1]) * -up[0];
  const facing = across >= 0;
  const centre3 = shoulders3.map((v, i) => (v + hips3[i]) / 2);
  const centre2 = [(shoulders2[0] + hips2[0]) / 2, (shoulders2[1] + hips2[1]) / 2];
  const target = camera.unproject(centre2[0], centre2[1], d);
  const start3 = upperBody ? [ls, rs, ...HEAD] : (Object.values(TORSO) as number[]);
  const torsoOnly: KeypointObservations = {
    ...observations,
    weights: observations.weights.map((c, i) => (start3.includes(i) ? c : 0)),
  };
  const problem = new KeypointFitProblem(model, camera, torsoOnly, weights, { correctives: false, latent: false });
  let best: TorsoInitialisation | null = null;
  let iterations = 0;
  for (const sign of [1, -1]) {
    const psi = facing ? sign * yaw : Math.PI - sign * yaw;
    const R = multiply3(rotationVectorToMatrix([0, 0, roll]), rotationVectorToMatrix([0, psi, 0]));
    // q = p_root + R(q_rest − p_root) + τ: put the torso centre at the back-projected target.
    const rel = centre3.map((v, i) => v - root[i]);
    const turned = [0, 1, 2].map((r) => R[3 * r] * rel[0] + R[3 * r + 1] * rel[1] + R[3 * r + 2] * rel[2]);
    const start: BodyState = {
      ...rest,
      rootRotation: R,
      translation: Float64Array.from([0, 1, 2], (i) => target[i] - root[i] - turned[i]),
    };
    const fit = await levenbergMarquardt(problem, start, {
      free: [0, 1, 2, 3, 4, 5],
      maxIterations: 20,
      energyTolerance: 1e-4,
      signal,
    });
    iterations += fit.iterations;
    if (!best || fit.energy < best.energy)
      best = { state: fit.state, energy: fit.energy, iterations: 0, reason: fit.reason };
  }
  return { ...(best as TorsoInitialisation), iterations };
}

/**
 * Writes hip keypoints into `o` `[N,2]` for an upper-body photo: below the shoulders' midpoint,
 * perpendicular to the shoulder line, `aspect` (the mean torso's height over its shoulder width) times
 * the seen shoulder width away, on the side away from the visible head points (image-down without them).
 */
function placeHips(o: Float64Array, weights: ArrayLike<number>, aspect: number): void {
  const { leftShoulder: ls, rightShoulder: rs, leftHip: lh, rightHip: rh } = TORSO;
  const across = [o[2 * ls] - o[2 * rs], o[2 * ls + 1] - o[2 * rs + 1]];
  const width = Math.hypot(across[0], across[1]);
  let down = [-across[1] / width, across[0] / width];
  const centre = [(o[2 * ls] + o[2 * rs]) / 2, (o[2 * ls + 1] + o[2 * rs + 1]) / 2];
  const head = HEAD.filter((i) => weights[i] > 0);
  const towardsHead = head.length
    ? head.reduce((s, i) => s + (o[2 * i] - centre[0]) * down[0] + (o[2 * i + 1] - centre[1]) * down[1], 0)
    : -down[1];
  if (towardsHead > 0) down = [-down[0], -down[1]];
  for (const [hip, shoulder] of [
    [lh, ls],
    [rh, rs],
  ]) {
    o[2 * hip] = o[2 * shoulder] + down[0] * aspect * width;
    o[2 * hip + 1] = o[2 * shoulder + 1] + down[1] * aspect * width;
  }
}
