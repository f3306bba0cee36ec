/**
 * Ground truth of a render and the error measures of a fit against it (docs/fitting.md, "Evaluation"),
 * all from the CPU evaluator at the base level (the level the render page draws): the body joints
 * (root and the pose prior's 37), the 33 body keypoints, the vertices and the 60 bone lengths.
 */
import type { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { FitCamera } from '../../src/fit/solve/FitCamera';
import type { BodyParams } from '../../src/model/BodyParameters';
import { procrustesDistances, procrustesError } from '../../tests/node/procrustes';
import { type BodyPart, partMeans } from './bodyParts';
import type { RenderScene } from './renderScene';

/** What the render's JSON holds beside the scene, for readers without the evaluator. */
export interface RenderTruth {
  /** `[38]` rig indices of the body joints the 3D errors are over (the root, then the decoder's). */
  jointIndices: number[];
  /** `[38,3]` row-major, camera frame, metres: those joints. */
  joints: number[];
  /** `[33,3]` row-major, camera frame, metres: the model's body keypoints (BlazePose order). */
  keypoints3d: number[];
  /** `[33,2]` row-major, pixels (origin top-left, v down): their projections. */
  keypoints2d: number[];
  /** Vertex count of the base level; the vertices come from the evaluator at `parameters`. */
  vertexCount: number;
}

/** A body evaluated for the measures: `[n,3]` joints, `[33,3]` keypoints, `[V,3]` vertices, `[A]` attributes. */
interface Evaluated {
  joints: Float64Array;
  keypoints: Float64Array;
  vertices: Float64Array;
  attributes: Float64Array;
}

/** The rig indices of the body joints: the root and the decoder's 37. */
export function bodyJoints(model: BodyKeypointModel): number[] {
  return [0, ...model.decoder.joints];
}

/** `params` with every group at its full length (the evaluator keeps what a shorter array leaves out). */
function complete(model: BodyKeypointModel, params: BodyParams): BodyParams {
  const ev = model.evaluator;
  const base = ev.meshes[0];
  const full = (values: ArrayLike<number> | undefined, length: number) => {
    const out = new Array<number>(length).fill(0);
    for (let i = 0; i < Math.min(length, values?.length ?? 0); i++) out[i] = (values as ArrayLike<number>)[i];
    return out;
  };
  return {
    surface: full(params.surface, base.surfaceCoefficients.length),
    expression: full(params.expression, base.expressionCoefficients.length),
    skeleton: {
      coefficients: full(params.skeleton?.coefficients, ev.rig.componentCount),
      attributeOffsets: full(params.skeleton?.attributeOffsets, ev.rig.attributeCount),
    },
    pose: {
      rotations: full(params.pose?.rotations, 3 * ev.rig.jointCount),
      translation: full(params.pose?.translation, 3),
    },
  };
}

/**
 * Evaluates the body at `params` (missing groups zero), then puts the evaluator's surface and
 * expressions back to zero: the solver shares the evaluator and takes the surface to be the mean, so
 * a truth's β^s left in it would leak into the next fit.
 */
export function evaluateBody(model: BodyKeypointModel, params: BodyParams): Evaluated {
  const ev = model.evaluator;
  ev.setParams(complete(model, params));
  ev.evaluate();
  model.keypoints.setRestVertices(ev.rig, ev.top);
  model.keypoints.evaluate(ev.rig, false);
  const all = ev.rig.jointPositions;
  const out = {
    joints: Float64Array.from(bodyJoints(model).flatMap((j) => [all[3 * j], all[3 * j + 1], all[3 * j + 2]])),
    keypoints: Float64Array.from(model.keypoints.positions),
    vertices: Float64Array.from(ev.positions),
    attributes: Float64Array.from(ev.rig.attributes),
  };
  ev.meshes[0].surfaceCoefficients.fill(0);
  ev.meshes[0].expressionCoefficients.fill(0);
  return out;
}

/** The camera of a render. */
export function cameraOf(scene: Pick<RenderScene, 'width' | 'height' | 'camera'>): FitCamera {
  return new FitCamera(scene.width, scene.height, scene.camera.focalPx);
}

/** The ground truth written beside a render. */
export function truthOf(model: BodyKeypointModel, scene: RenderScene): RenderTruth {
  const e = evaluateBody(model, scene.parameters);
  const uv = new Float64Array(2 * model.count);
  cameraOf(scene).project(e.keypoints, uv);
  return {
    jointIndices: bodyJoints(model),
    joints: Array.from(e.joints),
    keypoints3d: Array.from(e.keypoints),
    keypoints2d: Array.from(uv),
    vertexCount: e.vertices.length / 3,
  };
}

/** A fit's errors against a render's truth. */
export interface RenderErrors {
  /** Mean body-joint error after a similarity Procrustes, mm. */
  paMpjpe: number;
  /** Mean vertex error after a similarity Procrustes, mm. */
  paPve: number;
  /** Mean body-joint error with the root joints aligned, mm. */
  mpjpe: number;
  /** Mean 2D distance of the fitted keypoints' projections to the true ones (all 33), px. */
  keypointPx: number;
  /** Mean |fitted − true| over the 60 bone lengths, mm. */
  boneMm: number;
  /** The PA-PVE's vertices averaged per body part (the same alignment), mm; where `parts` was given. */
  parts?: Record<BodyPart, number>;
}

/**
 * The errors of the body at `fitted` against the render's truth (`truth` from {@link evaluateBody});
 * with `parts` (`[V]` from `vertexParts`) the PA-PVE per body part too.
 */
export function errorsOf(
  model: BodyKeypointModel,
  scene: RenderScene,
  truth: Evaluated,
  fitted: BodyParams,
  parts?: Uint8Array,
): RenderErrors {
  const f = evaluateBody(model, fitted);
  const camera = cameraOf(scene);
  const [uf, ut] = [new Float64Array(2 * model.count), new Float64Array(2 * model.count)];
  camera.project(f.keypoints, uf);
  camera.project(truth.keypoints, ut);
  let px = 0;
  for (let k = 0; k < model.count; k++)
    px += Math.hypot(uf[2 * k] - ut[2 * k], uf[2 * k + 1] - ut[2 * k + 1]) / model.count;
  let mpjpe = 0;
  const n = f.joints.length / 3;
  for (let i = 0; i < n; i++) {
    let d2 = 0;
    for (let c = 0; c < 3; c++)
      d2 += (f.joints[3 * i + c] - f.joints[c] - (truth.joints[3 * i + c] - truth.joints[c])) ** 2;
    mpjpe += Math.sqrt(d2) / n;
  }
  // The attributes: 16 part scales, then the bone lengths (metres).
  let bone = 0;
  const A = f.attributes.length;
  for (let a = 16; a < A; a++) bone += Math.abs(f.attributes[a] - truth.attributes[a]) / (A - 16);
  const distances = procrustesDistances(f.vertices, truth.vertices).map((d) => 1000 * d);
  const errors: RenderErrors = {
    paMpjpe: 1000 * procrustesError(f.joints, truth.joints),
    paPve: distances.reduce((s, d) => s + d, 0) / distances.length,
    mpjpe: 1000 * mpjpe,
    keypointPx: px,
    boneMm: 1000 * bone,
  };
  if (parts) errors.parts = partMeans(distances, parts);
  return errors;
}
