import type { GpuModelSource } from '../gpu/BodyModelGpu';
import type { AtlasModel } from './AtlasModel';

/** The GPU path's view of a loaded model (no copies except the 16→8-bit joint indices). */
export function toGpuSource(model: AtlasModel): GpuModelSource {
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
  };
}
