import type { AtlasModel } from '../model/AtlasModel';
import { MeshSlicer } from './MeshSlicer';

/** How far [m], in x and z, from the vertical through the shoulder joint the acromion vertex may lie. */
export const ACROMION_RADIUS = 0.015;

/** The spine polyline, bottom up, whose point at a plane's height lies inside the torso's section. */
export const SPINE_JOINTS = ['root', 'spine05', 'spine04', 'spine03', 'spine02', 'spine01', 'neck01'] as const;

/** Landmarks picked once on the template (docs/measurements.md, "Landmarks"), as mesh vertex indices. */
export interface Landmarks {
  /** The body part's vertices: `[start, start + count)` (the eyes are left out). */
  body: { start: number; count: number };
  /** `[T,3]` the body part's triangles (of its quads). */
  triangles: Uint32Array;
  /** `[M]` midline vertices (their own mirror twins): the crotch is the lowest of them. */
  midline: Uint32Array;
  /** Acromion vertices, left then right: the top of each shoulder over the humeral head. */
  acromion: [number, number];
  /** Middle fingertip vertices, left then right (the hand keypoints' `middle_finger_tip`). */
  fingertips: [number, number];
  /** Joint index by name. */
  joint: (name: string) => number;
}

function fingertip(model: AtlasModel, set: string): number {
  const k = model.keypointSet(set);
  const row = k.names.indexOf('middle_finger_tip');
  if (row < 0) throw new Error(`measurements: keypoint set ${set} has no middle_finger_tip`);
  // The row's heaviest entry: a vertex of the fingertip (an index past the joints).
  let best = -1;
  for (let e = k.indptr[row]; e < k.indptr[row + 1]; e++) if (best < 0 || k.weights[e] > k.weights[best]) best = e;
  const vertex = best < 0 ? -1 : k.indices[best] - model.counts.J;
  if (vertex < 0) throw new Error(`measurements: ${set} middle_finger_tip is not on a mesh vertex`);
  return vertex;
}

/**
 * Picks the landmarks on `model`'s template.
 * @param restJoints `[J,3]` joint positions of the template skeleton, metres
 * @throws Error naming what the model lacks (a body part, a joint, a keypoint, a vertex over the shoulder)
 */
export function pickLandmarks(model: AtlasModel, restJoints: Float32Array): Landmarks {
  const part = model.meta.mesh.parts.find((p) => p.name === 'body');
  if (!part) throw new Error('measurements: the model has no mesh part named "body"');
  const names = model.meta.joints.map((j) => j.name);
  const joint = (name: string) => {
    const j = names.indexOf(name);
    if (j < 0) throw new Error(`measurements: the model has no joint ${name}`);
    return j;
  };
  for (const name of [...SPINE_JOINTS, 'upperarm01.L', 'upperarm01.R', 'lowerarm01.L', 'lowerarm01.R']) joint(name);
  const start = part.vertexStart;
  const end = start + part.vertexCount;
  const mirror = model.tensor('mesh.mirror') as Uint32Array;
  const x = model.template;
  const midline: number[] = [];
  for (let i = start; i < end; i++) if (mirror[i] === i) midline.push(i);
  if (midline.length === 0) throw new Error('measurements: the body has no midline vertex (mesh.mirror)');
  const g = joint('upperarm01.L') * 3;
  let left = -1;
  for (let i = start; i < end; i++) {
    const near =
      Math.abs(x[i * 3] - restJoints[g]) < ACROMION_RADIUS &&
      Math.abs(x[i * 3 + 2] - restJoints[g + 2]) < ACROMION_RADIUS &&
      x[i * 3 + 1] > restJoints[g + 1];
    if (near && (left < 0 || x[i * 3 + 1] > x[left * 3 + 1])) left = i;
  }
  if (left < 0) throw new Error('measurements: no body vertex above the left shoulder joint (upperarm01.L)');
  return {
    body: { start, count: part.vertexCount },
    triangles: MeshSlicer.trianglesOfQuads(model.faces, part.faceStart, part.faceCount),
    midline: Uint32Array.from(midline),
    acromion: [left, mirror[left]],
    fingertips: [fingertip(model, 'leftHand'), fingertip(model, 'rightHand')],
    joint,
  };
}
