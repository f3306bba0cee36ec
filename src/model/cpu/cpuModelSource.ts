import type { AtlasModel } from '../AtlasModel';
import { toGpuSource } from '../toGpuSource';
import type { CpuModelSource } from './CpuEvaluator';

/**
 * The CPU evaluator's view of a loaded model: the GPU path's source (same arrays, no copies) plus the
 * skeleton (`skeleton.parents`/`restRotations`/`restOffsets`/`basis`, `attributes.joint`/`directions`,
 * kinds from `skeletalAttributes[].kind`) and the attributes' slider ranges as their limits.
 */
export function toCpuSource(model: AtlasModel): CpuModelSource {
  const attrs = model.meta.skeletalAttributes;
  return {
    ...toGpuSource(model),
    skeleton: {
      parents: model.tensor('skeleton.parents') as Int32Array,
      restRotations: model.f32('skeleton.restRotations'),
      restOffsets: model.f32('skeleton.restOffsets'),
      attributeKinds: Uint32Array.from(attrs, (a) => (a.kind === 'scale' ? 0 : 1)),
      attributeJoints: Uint32Array.from(model.tensor('attributes.joint')),
      attributeDirections: model.f32('attributes.directions'),
      skeletonBasis: model.f32('skeleton.basis'),
    },
    attributeMin: Float32Array.from(attrs, (a) => a.min),
    attributeMax: Float32Array.from(attrs, (a) => a.max),
  };
}
