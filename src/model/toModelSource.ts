import type { AtlasModel } from './AtlasModel';
import type { CorrectiveSet, MeshSource, ModelSource } from './ModelSource';

/** The mesh stages' view of a loaded model (no copies except the 16→8-bit joint indices). */
export function toMeshSource(model: AtlasModel): MeshSource {
  const { V, J, S, E, Ve } = model.counts;
  const skinIndices = model.tensor('skin.indices');
  // WGSL reads joint indices as bytes; the loader has checked they are below J ≤ 256.
  const joints = Uint8Array.from(skinIndices);
  const all = new Uint32Array(V);
  for (let i = 0; i < V; i++) all[i] = i;
  return {
    jointCount: J,
    template: model.template,
    surface: { basis: model.f32('shape.basis'), rows: all, componentCount: S },
    expressions:
      E > 0 && Ve > 0
        ? {
            basis: model.f32('expression.basis'),
            rows: model.tensor('expression.vertexIndices') as Uint32Array,
            componentCount: E,
          }
        : null,
    baseMesh: {
      vertexCount: V,
      quads: model.faces,
      uvQuads: model.tensor('mesh.faceUvs') as Uint32Array,
      uvs: model.f32('mesh.uvs'),
    },
    influences: { joints, weights: model.f32('skin.weights'), jointCount: J },
    parts: model.meta.mesh.parts,
    correctives: correctivesOf(model),
  };
}

/** The model's pose correctives in the evaluators' layout, or undefined when it has none. */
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
 * The evaluators' view of a loaded model: the mesh stages' source (same arrays, no copies) plus the
 * skeleton (`skeleton.parents`/`restRotations`/`restOffsets`/`basis`, `attributes.joint`, the length
 * entries `attributes.lengthStart`/`lengthJoints`/`lengthDirections`, kinds from
 * `skeletalAttributes[].kind`), the attributes' slider ranges as their limits, and where the model has
 * them its joint limits (`learned.jointLimits`) and pose correctives (`learned.poseCorrectives`).
 */
export function toModelSource(model: AtlasModel): ModelSource {
  const attrs = model.meta.skeletalAttributes;
  const limits = model.meta.learned.jointLimits;
  return {
    ...toMeshSource(model),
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
  };
}
