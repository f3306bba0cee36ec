import { CpuEvaluator } from '../kinematics/CpuEvaluator';
import type { Kinematics } from '../kinematics/Kinematics';
import type { Rig } from '../kinematics/Rig';
import type { BodyParams } from '../model/BodyParameters';
import type { DetailLevel, LevelName } from '../model/lod';
import type { ModelSource } from '../model/ModelSource';
import { decompose, invertAffine, multiply, type Trs } from './affine';
import { checkClip, type PoseClip } from './PoseClip';

/** An expression's offsets at one level, over the vertices it moves. */
export interface SparseDelta {
  /** `[n]` mesh vertices it moves, increasing. */
  rows: Uint32Array;
  /** `[n,3]` row-major offsets of those vertices at weight 1, metres. */
  deltas: Float32Array;
}

/** Which pose the baked joints hold. */
export type BakePose = 'current' | 'rest' | { rotations: Float32Array; translation?: ArrayLike<number> };

/** What {@link bakeBody} takes besides the model. */
export interface BakeOptions {
  /** The level of detail (default `base`). */
  level?: LevelName;
  /** The joints' pose: the parameters' (`current`), zero (`rest`) or given `[J,3]` XYZ Euler radians. */
  pose?: BakePose;
  /** Add the expression to the rest vertices (true) or leave them neutral and give weights (default). */
  bakeExpression?: boolean;
  /** Let the pose pass the model's joint limits (a T-pose does). */
  unlimited?: boolean;
  /** A clip to sample into per-frame joint rotations (the mesh keeps the baked pose's correctives). */
  clip?: PoseClip;
}

/** A clip as joint transforms, ready for a glTF animation. */
export interface SampledClip {
  /** The animation's name. */
  name: string;
  /** `[F]` key times, seconds. */
  times: Float32Array;
  /** `[F,J,4]` row-major local rotations per frame and joint, quaternions x y z w. */
  rotations: Float32Array;
  /** `[F,3]` the root joint's local translation per frame, metres. */
  rootTranslation: Float32Array;
}

/**
 * One body evaluated once on the CPU for export, in the layout a skinned file needs: rest vertices X̃
 * on the template skeleton (surface, the pose correctives of the baked pose and, optionally, the
 * expression added), the joints' local transforms at the baked pose (which carry the skeleton's
 * lengths and scales) and inverse bind matrices T_j(θ̄, t̄)⁻¹, so that LBS with the file's joints
 * reproduces the evaluator's posed vertices: Σ w_j·T_j·IBM_j·X̃ = Σ w_j·G_j·X̃.
 */
export interface BakedBody {
  /** The level the mesh is at. */
  level: DetailLevel;
  /** `[V,3]` rest vertices X̃, metres, row-major. */
  rest: Float32Array;
  /** `[V,3]` the evaluator's posed vertices at the baked pose (expression included), metres. */
  posed: Float32Array;
  /** `[V,3]` the evaluator's unit normals of `posed`. */
  posedNormals: Float32Array;
  /** `[E]` expression weights the file's mesh starts at (zero where the expression is baked). */
  expressionWeights: Float32Array;
  /** `[E]` offsets per expression at this level. */
  expressions: SparseDelta[];
  /** `[J]` local transforms at the baked pose. */
  locals: Trs[];
  /** `[J,16]` column-major inverse bind matrices. */
  inverseBind: Float32Array;
  /** `[J,16]` column-major world transforms T_j at the baked pose. */
  world: Float32Array;
  /** `[J]` parent of each joint, -1 for the root. */
  parents: Int32Array;
  /** The clip of {@link BakeOptions.clip}, sampled. */
  clip?: SampledClip;
}

/** Local transforms `[J]` of the rig's current world transforms (world_parent⁻¹ · world_j). */
export function localTransforms(rig: Rig, parents: Int32Array): Trs[] {
  const world = rig.worldTransforms;
  const locals: Trs[] = [];
  for (let j = 0; j < parents.length; j++) {
    const w = world.subarray(j * 16, j * 16 + 16);
    const p = parents[j];
    locals.push(decompose(p < 0 ? w : multiply(invertAffine(world.subarray(p * 16, p * 16 + 16)), w)));
  }
  return locals;
}

function sampleClip(rig: Rig, parents: Int32Array, clip: PoseClip, translation: ArrayLike<number>): SampledClip {
  const J = parents.length;
  const frames = checkClip(clip, J);
  const times = new Float32Array(frames);
  const rotations = new Float32Array(frames * J * 4);
  const rootTranslation = new Float32Array(frames * 3);
  const root = parents.indexOf(-1);
  for (let f = 0; f < frames; f++) {
    rig.rotations.set(clip.rotations.subarray(f * J * 3, (f + 1) * J * 3));
    rig.translation.set(clip.translation ? clip.translation.subarray(f * 3, f * 3 + 3) : translation);
    rig.update();
    const locals = localTransforms(rig, parents);
    locals.forEach((l, j) => {
      const at = (f * J + j) * 4;
      // Keep each joint's quaternions on one hemisphere, so that interpolation takes the short way.
      const prev = at - J * 4;
      let dot = 0;
      for (let c = 0; c < 4 && f > 0; c++) dot += l.rotation[c] * rotations[prev + c];
      rotations.set(dot < 0 ? l.rotation.map((v) => -v) : l.rotation, at);
    });
    rootTranslation.set(locals[root].translation, f * 3);
    times[f] = f / clip.fps;
  }
  return { name: clip.name ?? 'clip', times, rotations, rootTranslation };
}

function expressionDeltas(source: ModelSource, levels: readonly DetailLevel[]): SparseDelta[] {
  const basis = source.expressions;
  if (!basis) return [];
  const Ve = basis.rows.length;
  const out: SparseDelta[] = [];
  for (let k = 0; k < basis.componentCount; k++) {
    let dense = new Float32Array(levels[0].mesh.vertexCount * 3);
    for (let i = 0; i < Ve; i++) {
      const v = basis.rows[i];
      for (let c = 0; c < 3; c++) dense[v * 3 + c] = basis.basis[(k * Ve + i) * 3 + c];
    }
    // Subdivision is linear, so a finer level's offsets are its stencil applied to the coarser ones.
    for (const level of levels.slice(1)) {
      const st = level.stencil;
      if (!st) continue;
      const fine = new Float32Array(st.rowCount * 3);
      for (let r = 0; r < st.rowCount; r++) {
        for (let k: number = st.rowOffsets[r]; k < st.rowOffsets[r + 1]; k++) {
          const col = st.cols[k] * 3;
          const w = st.weights[k];
          if (dense[col] === 0 && dense[col + 1] === 0 && dense[col + 2] === 0) continue;
          fine[r * 3] += w * dense[col];
          fine[r * 3 + 1] += w * dense[col + 1];
          fine[r * 3 + 2] += w * dense[col + 2];
        }
      }
      dense = fine;
    }
    const rows: number[] = [];
    for (let v = 0; v < dense.length / 3; v++) {
      if (dense[v * 3] !== 0 || dense[v * 3 + 1] !== 0 || dense[v * 3 + 2] !== 0) rows.push(v);
    }
    const deltas = new Float32Array(rows.length * 3);
    rows.forEach((v, i) => {
      deltas.set(dense.subarray(v * 3, v * 3 + 3), i * 3);
    });
    out.push({ rows: Uint32Array.from(rows), deltas });
  }
  return out;
}

/**
 * Evaluates `params` once on the CPU reference evaluator and returns what a skinned export needs.
 * @param params every group of the body's parameters (`BodyParameters.getParams()`)
 * @throws KinematicsError for parameters the evaluator rejects (NaN, wrong lengths); nothing is kept
 */
export function bakeBody(
  kinematics: Kinematics,
  source: ModelSource,
  params: BodyParams,
  options: BakeOptions = {},
): BakedBody {
  const evaluator = CpuEvaluator.create(kinematics, source, options.level ?? 'base');
  try {
    const rig = evaluator.rig;
    if (options.unlimited) {
      rig.rotationMin.fill(Number.NEGATIVE_INFINITY);
      rig.rotationMax.fill(Number.POSITIVE_INFINITY);
    }
    const pose = options.pose ?? 'current';
    const J = source.jointCount;
    const rotations =
      pose === 'current' ? (params.pose?.rotations ?? []) : pose === 'rest' ? new Float32Array(J * 3) : pose.rotations;
    const translation =
      pose === 'current'
        ? (params.pose?.translation ?? [0, 0, 0])
        : pose === 'rest'
          ? [0, 0, 0]
          : (pose.translation ?? [0, 0, 0]);
    evaluator.setParams({ ...params, pose: { rotations, translation } });
    evaluator.evaluate();
    const level = evaluator.levels[evaluator.levels.length - 1];
    const rest = evaluator.top.restVertices.slice();
    const posed = evaluator.positions.slice();
    const posedNormals = evaluator.normals.slice();
    const world = rig.worldTransforms.slice();
    const skinning = rig.skinningTransforms;
    const inverseBind = new Float32Array(J * 16);
    for (let j = 0; j < J; j++) {
      // G_j = T_j·T_j(θ̄, t̄)⁻¹, so T_j(θ̄, t̄)⁻¹ = T_j⁻¹·G_j whatever the pose.
      inverseBind.set(
        multiply(invertAffine(world.subarray(j * 16, j * 16 + 16)), skinning.subarray(j * 16, j * 16 + 16)),
        j * 16,
      );
    }
    const parents = source.skeleton.parents;
    const locals = localTransforms(rig, parents);
    const expressions = expressionDeltas(source, evaluator.levels);
    const weights = Float32Array.from(params.expression ?? []);
    const expressionWeights = new Float32Array(expressions.length);
    // With the expression baked, X̃ keeps Σβ^f·F and the file's weights start at zero; else X̃ goes
    // back to the neutral face and the weights carry β^f.
    if (!options.bakeExpression) {
      expressions.forEach((e, k) => {
        const w = weights[k] ?? 0;
        expressionWeights[k] = w;
        if (w === 0) return;
        e.rows.forEach((v, i) => {
          for (let c = 0; c < 3; c++) rest[v * 3 + c] -= w * e.deltas[i * 3 + c];
        });
      });
    }
    const clip = options.clip ? sampleClip(rig, parents, options.clip, translation) : undefined;
    return {
      level,
      rest,
      posed,
      posedNormals,
      expressionWeights,
      expressions,
      locals,
      inverseBind,
      world,
      parents,
      clip,
    };
  } finally {
    evaluator.dispose();
  }
}
