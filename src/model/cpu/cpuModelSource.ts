import type { AtlasModel } from '../AtlasModel';
import { toGpuSource } from '../toGpuSource';
import type { CorrectiveSet, CpuModelSource } from './CpuEvaluator';

/** The model's pose correctives in the evaluator's layout, or undefined when it has none. */
export function correctivesOf(model: AtlasModel): CorrectiveSet | undefined {
  const pc = model.meta.learned.poseCorrectives;
  if (!pc) return undefined;
  const u32 = (n: string) => model.tensor(`poseCorrectives.${n}`) as Uint32Array;
  const f32 = (n: string) => model.f32(`poseCorrectives.${n}`);
  return {
    sizes: {
      groupCount: pc.groups,
      neighbourCount: pc.neighbourEntries,
      hiddenWidth: pc.hiddenWidth,
      outputWidth: pc.outputWidth,
      vertexEntryCount: pc.vertexEntries,
    },
    activation: pc.activation,
    groupJointStart: u32('groupJointStart'),
    groupJoints: u32('groupJoints'),
    w1: f32('w1'),
    b1: f32('b1'),
    w2: f32('w2'),
    b2: f32('b2'),
    groupVertexStart: u32('groupVertexStart'),
    groupVertices: u32('groupVertices'),
    p: f32('P'),
  };
}

/**
 * The CPU evaluator's view of a loaded model: the GPU path's source (same arrays, no copies) plus the
 * skeleton (`skeleton.parents`/`restRotations`/`restOffsets`/`basis`, `attributes.joint`, the length
 * entries `attributes.lengthStart`/`lengthJoints`/`lengthDirections`, kinds from `skeletalAttributes[].kind`), the attributes' slider ranges as their limits, and where the
 * model has them its joint limits (`learned.jointLimits`) and pose correctives (`learned.poseCorrectives`).
 */
export function toCpuSource(model: AtlasModel): CpuModelSource {
  const attrs = model.meta.skeletalAttributes;
  const limits = model.meta.learned.jointLimits;
  return {
    ...toGpuSource(model),
    skeleton: {
      parents: model.tensor('skeleton.parents') as Int32Array,
      restRotations: model.f32('skeleton.restRotations'),
      restOffsets: model.f32('skeleton.restOffsets'),
      attributeKinds: Uint32Array.from(attrs, (a) => (a.kind === 'scale' ? 0 : 1)),
      attributeJoints: Uint32Array.from(model.tensor('attributes.joint')),
      lengthStart: model.tensor('attributes.lengthStart') as Uint32Array,
      lengthJoints: Uint32Array.from(model.tensor('attributes.lengthJoints')),
      lengthDirections: model.f32('attributes.lengthDirections'),
      skeletonBasis: model.f32('skeleton.basis'),
    },
    attributeMin: Float32Array.from(attrs, (a) => a.min),
    attributeMax: Float32Array.from(attrs, (a) => a.max),
    rotationMin: limits ? model.f32(limits.lower) : undefined,
    rotationMax: limits ? model.f32(limits.upper) : undefined,
    correctives: correctivesOf(model),
  };
}
