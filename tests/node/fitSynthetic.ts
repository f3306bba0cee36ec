/**
 * Synthetic ground truth for the fitter's tests and `scripts/fitSynthetic.mjs`: bodies with β^k and the
 * VAE latent z drawn from their priors (N(0, 1)), a known camera, the model's 33 body keypoints
 * projected with σ = 2 px noise and a few dropped; and the error measures of docs/fitting.md.
 */
import type { BodyKeypointModel, BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { FILM_DIAGONAL_MM, FitCamera } from '../../src/fit/solve/FitCamera';
import type { BodyFitInput } from '../../src/fit/solve/fitBody';
import type { HandSide } from '../../src/fit/solve/HandPoseSpace';
import { multiply3, rotationVectorToMatrix } from '../../src/fit/solve/rotation';
import { procrustesError } from './procrustes';

/** A seeded uniform generator in [0, 1) (mulberry32). */
export function random(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A standard normal sampler from a uniform one (Box–Muller). */
export function normal(u: () => number): () => number {
  return () => Math.sqrt(-2 * Math.log(1 - u())) * Math.cos(2 * Math.PI * u());
}

/** One synthetic case: the truth and what a detector would give. */
export interface SyntheticBody {
  /** Seed it came from. */
  seed: number;
  /** Ground-truth state. */
  truth: BodyState;
  /** The camera (its 35 mm focal length is passed to the fit as EXIF). */
  camera: FitCamera;
  /** 35 mm-equivalent focal length, mm. */
  focal35mm: number;
  /** `[33,2]` noiseless projections, pixels. */
  clean: Float64Array;
  /** The fit's input. */
  input: BodyFitInput & { depth: Float64Array };
  /** Indices of the dropped keypoints (visibility 0). */
  dropped: number[];
  /** With `hands`: the true hand coefficients, `[J,3]` hand angle offsets and `[21,3]` hand keypoints. */
  hands?: Record<HandSide, TrueHand> & { offsets: Float64Array };
  /** With `expression`: the true β^f `[E]` and the face keypoints `[22,3]`. */
  face?: { expression: Float64Array; keypoints3d: Float64Array };
}

/** One synthetic hand's truth. */
export interface TrueHand {
  /** `[K]` coefficients c. */
  coefficients: Float64Array;
  /** `[21,3]` keypoints, metres. */
  keypoints3d: Float64Array;
  /** `[21,2]` noiseless projections, pixels. */
  clean: Float64Array;
}

/** Keypoints never dropped: shoulders and hips (the initialisation needs the torso). */
const TORSO = [11, 12, 23, 24];

/**
 * A body from `seed`: β^k, z ~ N(0, 1) (with `hands`, each hand's c ~ N(0, 1) and its 21 keypoints
 * projected with half the body's noise: a hand's landmarks come from a crop at a finer scale; with
 * `expression`, four expressions at U(0.3, 0.9) and the 22 face keypoints with a quarter of it); yaw in ±60°, pitch and roll in ±8°; a 1080×1440 photo at a
 * 35 mm-equivalent focal length in [26, 50] mm, the body filling ~75 % of its height; 2 px noise; three
 * dropped keypoints (visibility 0), depths = camera depth × 0.7 − 2.1 m + N(0, 2 cm).
 */
export function makeBody(
  model: BodyKeypointModel,
  seed: number,
  options: { noisePx?: number; drop?: number; hands?: boolean; expression?: boolean; yawCentre?: number } = {},
): SyntheticBody {
  const u = random(seed);
  const n = normal(u);
  const truth = model.createState();
  for (let i = 0; i < truth.skeleton.length; i++) truth.skeleton[i] = n();
  for (let i = 0; i < truth.latent.length; i++) truth.latent[i] = n();
  const deg = Math.PI / 180;
  const yaw = ((options.yawCentre ?? 0) + (2 * u() - 1) * 60) * deg;
  truth.rootRotation = multiply3(
    rotationVectorToMatrix([(2 * u() - 1) * 8 * deg, 0, (2 * u() - 1) * 8 * deg]),
    rotationVectorToMatrix([0, yaw, 0]),
  );
  const [W, H] = [1080, 1440];
  const focal35mm = 26 + 24 * u();
  const camera = new FitCamera(W, H, (focal35mm / FILM_DIAGONAL_MM) * Math.hypot(W, H));
  const q = new Float64Array(3 * model.count);
  // With hands: c ~ N(0, 1) per hand (drawn after everything else, so the bodies stay the same).
  let offsets: Float64Array | undefined;
  const handCoefficients: Partial<Record<HandSide, Float64Array>> = {};
  if (options.hands && model.hands) {
    const hu = normal(random(seed + 7919));
    const space = model.hands.space;
    offsets = new Float64Array(3 * model.evaluator.rig.jointCount);
    for (const side of ['left', 'right'] as const) {
      const c = Float64Array.from({ length: space.componentCount }, () => hu());
      handCoefficients[side] = c;
      const angles = new Float64Array(3 * space.joints(side).length);
      space.anglesOf(c, side, angles);
      space.joints(side).forEach((j, i) => {
        offsets?.set(angles.subarray(3 * i, 3 * i + 3), 3 * j);
      });
    }
  }
  // With expression: four of the expressions at U(0.3, 0.9), the rest 0.
  const base = model.evaluator.meshes[0];
  const expression = new Float64Array(base.expressionCoefficients.length);
  if (options.expression) {
    const eu = random(seed + 15485863);
    for (let picked = 0; picked < 4; ) {
      const i = Math.floor(eu() * expression.length);
      if (expression[i] !== 0) continue;
      expression[i] = 0.3 + 0.6 * eu();
      picked++;
    }
  }
  base.expressionCoefficients.set(expression);
  model.evaluate(truth, q, undefined, { rest: true, offsets });
  // Centre the body on the optical axis at the depth where its keypoints span ~75 % of the height.
  let [y0, y1] = [Infinity, -Infinity];
  const c = [0, 0, 0];
  for (let k = 0; k < model.count; k++) {
    y0 = Math.min(y0, q[3 * k + 1]);
    y1 = Math.max(y1, q[3 * k + 1]);
    for (let a = 0; a < 3; a++) c[a] += q[3 * k + a] / model.count;
  }
  const depth = (camera.focalPx * (y1 - y0)) / (0.75 * H) / (0.9 + 0.2 * u());
  const shift = [(2 * u() - 1) * 0.1, (2 * u() - 1) * 0.1];
  truth.translation = Float64Array.of(-c[0] + shift[0], -c[1] + shift[1], -c[2] - depth);
  model.evaluate(truth, q, undefined, { rest: true, offsets });
  const clean = new Float64Array(2 * model.count);
  camera.project(q, clean);
  const noise = options.noisePx ?? 2;
  const keypoints = clean.map((v) => v + noise * n());
  const visibility = new Float64Array(model.count).fill(0.95);
  const dropped: number[] = [];
  while (dropped.length < (options.drop ?? 3)) {
    const k = Math.floor(u() * model.count);
    if (!TORSO.includes(k) && !dropped.includes(k)) dropped.push(k);
  }
  for (const k of dropped) visibility[k] = 0;
  const relDepth = Float64Array.from({ length: model.count }, (_, k) => -q[3 * k + 2] * 0.7 - 2.1 + 0.02 * n());
  let face: SyntheticBody['face'];
  const faceInput: Pick<BodyFitInput, 'face'> = {};
  if (options.expression && model.face) {
    const fn = normal(random(seed + 32452843));
    const set = model.face.keypoints;
    set.setRestVertices(model.evaluator.rig, model.evaluator.top);
    set.evaluate(model.evaluator.rig, false);
    const k3 = Float64Array.from(set.positions);
    const uv = new Float64Array(2 * set.count);
    camera.project(k3, uv);
    face = { expression, keypoints3d: k3 };
    faceInput.face = { keypoints: uv.map((v) => v + 0.25 * noise * fn()) };
  }
  base.expressionCoefficients.fill(0);
  let hands: SyntheticBody['hands'];
  const handInputs: Pick<BodyFitInput, 'leftHand' | 'rightHand'> = {};
  if (offsets && model.hands) {
    const hn = normal(random(seed + 104729));
    const rig = model.evaluator.rig;
    const perSide: Partial<Record<HandSide, TrueHand>> = {};
    for (const side of ['left', 'right'] as const) {
      const set = model.hands.keypoints[side];
      set.evaluate(rig, false);
      const k3 = Float64Array.from(set.positions);
      const uv = new Float64Array(2 * set.count);
      camera.project(k3, uv);
      perSide[side] = { coefficients: handCoefficients[side] as Float64Array, keypoints3d: k3, clean: uv };
      handInputs[side === 'left' ? 'leftHand' : 'rightHand'] = { keypoints: uv.map((v) => v + 0.5 * noise * hn()) };
    }
    hands = { ...(perSide as Record<HandSide, TrueHand>), offsets };
  }
  return {
    hands,
    face,
    seed,
    truth,
    camera,
    focal35mm,
    clean,
    dropped,
    input: {
      keypoints,
      visibility,
      depth: relDepth,
      imageWidth: W,
      imageHeight: H,
      focalLength35mm: focal35mm,
      ...handInputs,
      ...faceInput,
    },
  };
}

/** The error measures of one fit against its truth. */
export interface FitErrors {
  /** Mean 2D distance of the fitted keypoints to the noiseless projections, visible keypoints, px. */
  reprojectionPx: number;
  /** The same over the dropped keypoints, px. */
  droppedPx: number;
  /** Mean 3D body-joint error after Procrustes (similarity), mm. */
  paMpjpe: number;
  /** Mean 3D body-joint error with the root joints aligned, mm. */
  mpjpe: number;
  /** |stature − true stature|, mm (the rest-pose mesh's height). */
  statureMm: number;
  /** RMS error of the 16 part scales, log2 units. */
  scaleRms: number;
  /** RMS error of the 60 bone lengths, mm. */
  lengthRmsMm: number;
}

/** Root and the decoder's joints: the body joints the errors are over. */
function bodyJoints(model: BodyKeypointModel): number[] {
  return [0, ...model.decoder.joints];
}

/** `[n,3]` world positions of `joints` (default: the root and the decoder's) at `state`, metres. */
export function jointsOf(model: BodyKeypointModel, state: BodyState, joints = bodyJoints(model)): Float64Array {
  model.evaluate(state, new Float64Array(3 * model.count));
  const all = model.evaluator.rig.jointPositions;
  return Float64Array.from(joints.flatMap((j) => [all[3 * j], all[3 * j + 1], all[3 * j + 2]]));
}

/** Height (y extent) of the body's vertices in the rest pose with `state`'s skeleton, metres; and ℓ. */
function restBody(model: BodyKeypointModel, state: BodyState): { stature: number; attributes: Float32Array } {
  const ev = model.evaluator;
  ev.setParams({ skeleton: { coefficients: state.skeleton }, pose: { rotations: [], translation: [0, 0, 0] } });
  ev.evaluate();
  const p = ev.positions;
  let [y0, y1] = [Infinity, -Infinity];
  for (let i = 0; i < p.length / 3; i++) {
    y0 = Math.min(y0, p[3 * i + 1]);
    y1 = Math.max(y1, p[3 * i + 1]);
  }
  return { stature: y1 - y0, attributes: ev.rig.attributes.slice() };
}

/** The errors of `fitted` (with its projected keypoints `projected` `[33,2]`) against `body`. */
export function errorsOf(
  model: BodyKeypointModel,
  body: SyntheticBody,
  fitted: BodyState,
  projected: ArrayLike<number>,
): FitErrors {
  let [vis, nVis, drop] = [0, 0, 0];
  for (let k = 0; k < model.count; k++) {
    const d = Math.hypot(projected[2 * k] - body.clean[2 * k], projected[2 * k + 1] - body.clean[2 * k + 1]);
    if (body.dropped.includes(k)) drop += d / body.dropped.length;
    else {
      vis += d;
      nVis++;
    }
  }
  const jf = jointsOf(model, fitted);
  const jt = jointsOf(model, body.truth);
  let mpjpe = 0;
  const n = jf.length / 3;
  for (let i = 0; i < n; i++) {
    let d2 = 0;
    for (let c = 0; c < 3; c++) d2 += (jf[3 * i + c] - jf[c] - (jt[3 * i + c] - jt[c])) ** 2;
    mpjpe += Math.sqrt(d2) / n;
  }
  const rf = restBody(model, fitted);
  const rt = restBody(model, body.truth);
  let [ss, ls] = [0, 0];
  for (let a = 0; a < 16; a++) ss += (rf.attributes[a] - rt.attributes[a]) ** 2 / 16;
  for (let a = 16; a < rf.attributes.length; a++)
    ls += (rf.attributes[a] - rt.attributes[a]) ** 2 / (rf.attributes.length - 16);
  return {
    reprojectionPx: vis / nVis,
    droppedPx: drop,
    paMpjpe: 1000 * procrustesError(jf, jt),
    mpjpe: 1000 * mpjpe,
    statureMm: 1000 * Math.abs(rf.stature - rt.stature),
    scaleRms: Math.sqrt(ss),
    lengthRmsMm: 1000 * Math.sqrt(ls),
  };
}

/**
 * A hand's errors at the fitted body `fitted` with angle `offsets` (null: the mean hands of stage 1):
 * the 21 keypoints' mean 3D distance with both wrists aligned (mm) and mean 2D distance to the
 * noiseless projections (px).
 */
export function handErrorsOf(
  model: BodyKeypointModel,
  body: SyntheticBody,
  fitted: BodyState,
  offsets: Float64Array | null,
  side: HandSide,
): { alignedMm: number; px: number } {
  const truth = body.hands?.[side];
  if (!truth || !model.hands) throw new Error('handErrorsOf: the body has no hands');
  model.poseRig(fitted, offsets, { rest: true });
  const set = model.hands.keypoints[side];
  set.evaluate(model.evaluator.rig, false);
  const q = set.positions;
  const uv = new Float64Array(2 * set.count);
  body.camera.project(q, uv);
  let [mm, px] = [0, 0];
  for (let k = 0; k < set.count; k++) {
    let d2 = 0;
    for (let c = 0; c < 3; c++)
      d2 += (q[3 * k + c] - q[c] - (truth.keypoints3d[3 * k + c] - truth.keypoints3d[c])) ** 2;
    mm += (1000 * Math.sqrt(d2)) / set.count;
    px += Math.hypot(uv[2 * k] - truth.clean[2 * k], uv[2 * k + 1] - truth.clean[2 * k + 1]) / set.count;
  }
  return { alignedMm: mm, px };
}

/**
 * The face's errors at the fitted body with `expression` (null: none): the 22 face keypoints' mean 3D
 * distance to the truth after a similarity Procrustes (mm; what the expression changes, with the head
 * pose and size taken out), and the RMS error of the 52 coefficients.
 */
export function faceErrorsOf(
  model: BodyKeypointModel,
  body: SyntheticBody,
  fitted: BodyState,
  offsets: Float64Array | null,
  expression: Float64Array | null,
): { alignedMm: number; coefficientRms: number } {
  const truth = body.face;
  const face = model.face;
  if (!truth || !face) throw new Error('faceErrorsOf: the body has no expression');
  const base = model.evaluator.meshes[0];
  base.expressionCoefficients.fill(0);
  if (expression) base.expressionCoefficients.set(expression);
  model.poseRig(fitted, offsets, { rest: true });
  face.keypoints.setRestVertices(model.evaluator.rig, model.evaluator.top);
  face.keypoints.evaluate(model.evaluator.rig, false);
  const q = Float64Array.from(face.keypoints.positions);
  base.expressionCoefficients.fill(0);
  let se = 0;
  for (let i = 0; i < truth.expression.length; i++) se += ((expression?.[i] ?? 0) - truth.expression[i]) ** 2;
  return {
    alignedMm: 1000 * procrustesError(q, truth.keypoints3d),
    coefficientRms: Math.sqrt(se / truth.expression.length),
  };
}
