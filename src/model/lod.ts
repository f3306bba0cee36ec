import { catmullClarkStep, type QuadMesh } from './catmullClark';
import type { SkinInfluences, SubdivisionStencil } from './meshData';
import { buildRenderMesh, type RenderMesh } from './renderMesh';

/** Influences kept per vertex at every level. */
export const LOD_INFLUENCES = 8;

/** One level of detail, derived at load from the base mesh (nothing of it is stored in the model). */
export interface DetailLevel {
  /** `base`, `high`, `ultra`. */
  name: string;
  /** Quad mesh of this level. */
  mesh: QuadMesh;
  /** Stencil from the previous level's vertices to this one's; `null` at the base. */
  stencil: SubdivisionStencil | null;
  /** Skin weights at this level's own resolution. */
  influences: SkinInfluences;
  /** What the renderer draws. */
  render: RenderMesh;
}

/**
 * Skin weights at a finer level: each fine vertex blends its stencil's coarse weights (so a vertex
 * halfway between two bones gets both), then keeps the 8 largest and renormalises them.
 */
export function subdivideInfluences(stencil: SubdivisionStencil, coarse: SkinInfluences): SkinInfluences {
  const n = LOD_INFLUENCES;
  const joints = new Uint8Array(stencil.rowCount * n);
  const weights = new Float32Array(stencil.rowCount * n);
  const sum = new Float64Array(coarse.jointCount);
  const touched: number[] = [];
  for (let r = 0; r < stencil.rowCount; r++) {
    for (let k = stencil.rowOffsets[r]; k < stencil.rowOffsets[r + 1]; k++) {
      const c = stencil.cols[k];
      for (let i = 0; i < n; i++) {
        const w = coarse.weights[c * n + i] * stencil.weights[k];
        if (w === 0) continue;
        const j = coarse.joints[c * n + i];
        if (sum[j] === 0) touched.push(j);
        sum[j] += w;
      }
    }
    touched.sort((a, b) => sum[b] - sum[a] || a - b);
    const kept = touched.slice(0, n);
    const total = kept.reduce((acc, j) => acc + sum[j], 0);
    kept.forEach((j, i) => {
      joints[r * n + i] = j;
      weights[r * n + i] = sum[j] / total;
    });
    for (const j of touched) sum[j] = 0;
    touched.length = 0;
  }
  return { joints, weights, jointCount: coarse.jointCount };
}

/** Level names in order of refinement. */
export const LEVEL_NAMES = ['base', 'high', 'ultra'] as const;

/** A level's name. */
export type LevelName = (typeof LEVEL_NAMES)[number];

/**
 * Builds levels `base` .. `upTo`, each by one Catmull-Clark step from the one before.
 * @param base the model's base quad mesh
 * @param influences the base mesh's skin weights
 */
export function buildDetailLevels(base: QuadMesh, influences: SkinInfluences, upTo: LevelName): DetailLevel[] {
  const levels: DetailLevel[] = [
    { name: 'base', mesh: base, stencil: null, influences, render: buildRenderMesh(base) },
  ];
  for (let l = 1; l <= LEVEL_NAMES.indexOf(upTo); l++) {
    const prev = levels[l - 1];
    const step = catmullClarkStep(prev.mesh);
    levels.push({
      name: LEVEL_NAMES[l],
      mesh: step.mesh,
      stencil: step.stencil,
      influences: subdivideInfluences(step.stencil, prev.influences),
      render: buildRenderMesh(step.mesh),
    });
  }
  return levels;
}
