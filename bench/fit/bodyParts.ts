/**
 * Where a fit's vertex error lies (docs/fitting.md, "Where the PA-PVE comes from"): each base-level
 * vertex belongs to the body part of the joint with its largest skin weight, and a fit's per-vertex
 * distances after the whole body's similarity Procrustes are averaged per part.
 */
import type { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';

/** The parts, in the order of {@link vertexParts}' indices. */
export const BODY_PARTS = ['torso', 'head', 'arms', 'hands', 'legs', 'feet'] as const;

/** One of {@link BODY_PARTS}. */
export type BodyPart = (typeof BODY_PARTS)[number];

/** The part a joint of the rig belongs to, by its name (model.json's `joints[].name`). */
export function partOfJoint(name: string): BodyPart {
  if (/^(neck|head|jaw|eye)/.test(name)) return 'head';
  if (/^(wrist|finger|metacarpal)/.test(name)) return 'hands';
  if (/^(foot|toes)/.test(name)) return 'feet';
  if (/^(shoulder|upperarm|lowerarm)/.test(name)) return 'arms';
  if (/^(upperleg|lowerleg)/.test(name)) return 'legs';
  if (/^(root|spine|clavicle|pelvis)/.test(name)) return 'torso';
  throw new Error(`bodyParts: joint "${name}" has no body part`);
}

/**
 * `[V]` the part index (into {@link BODY_PARTS}) of every base-level vertex: its heaviest influence's joint.
 * @param jointNames `[J]` the rig's joint names in joint order
 * @throws Error when the names do not match the rig's joint count
 */
export function vertexParts(model: BodyKeypointModel, jointNames: readonly string[]): Uint8Array {
  const J = model.evaluator.rig.jointCount;
  if (jointNames.length !== J) throw new Error(`bodyParts: ${jointNames.length} joint names for a rig of ${J}`);
  const jointPart = jointNames.map((n) => BODY_PARTS.indexOf(partOfJoint(n)));
  const mesh = model.evaluator.meshes[0];
  const joints = mesh.skinJoints;
  const weights = mesh.skinWeights;
  const V = model.evaluator.positions.length / 3;
  const k = joints.length / V;
  const out = new Uint8Array(V);
  for (let v = 0; v < V; v++) {
    let best = 0;
    for (let i = 1; i < k; i++) if (weights[v * k + i] > weights[v * k + best]) best = i;
    out[v] = jointPart[joints[v * k + best]];
  }
  return out;
}

/**
 * Mean of `distances` `[V]` over each part's vertices (`parts` `[V]` from {@link vertexParts}), in the
 * distances' unit; a part with no vertex is NaN.
 */
export function partMeans(distances: Float64Array, parts: Uint8Array): Record<BodyPart, number> {
  if (distances.length !== parts.length) {
    throw new Error(`bodyParts: ${distances.length} distances for ${parts.length} vertices`);
  }
  const sum = new Float64Array(BODY_PARTS.length);
  const count = new Float64Array(BODY_PARTS.length);
  for (let v = 0; v < parts.length; v++) {
    sum[parts[v]] += distances[v];
    count[parts[v]]++;
  }
  return Object.fromEntries(BODY_PARTS.map((p, i) => [p, sum[i] / count[i]])) as Record<BodyPart, number>;
}
