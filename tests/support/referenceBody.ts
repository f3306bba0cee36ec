import type { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { buildDetailLevels, LEVEL_NAMES, type LevelName } from '../../src/model/lod';
import type { MeshSource } from '../../src/model/ModelSource';
import { readFloats } from './gpuReadback';
import { referenceQuadNormals, referenceSubdivide } from './meshFixtures';
import { referenceSkin } from './syntheticSkin';

/** Drawn positions and normals, `[R,3]` each, per render vertex. */
export interface DrawnBody {
  positions: ArrayLike<number>;
  normals: ArrayLike<number>;
}

/**
 * The whole chain from the literal formulas on the CPU, for a model without correctives: blend
 * shapes, subdivision by each level's stencil, 8-influence LBS, area-weighted quad normals.
 */
export function referenceBody(
  source: MeshSource,
  level: LevelName,
  surface: Float32Array,
  expressions: Float32Array,
  transforms: Float32Array,
): DrawnBody {
  const V = source.template.length / 3;
  const rest = Float32Array.from(source.template);
  for (let n = 0; n < surface.length; n++)
    for (let i = 0; i < V * 3; i++) rest[i] += surface[n] * source.surface.basis[n * V * 3 + i];
  const ex = source.expressions;
  if (ex) {
    const K = ex.rows.length;
    for (let n = 0; n < expressions.length; n++) {
      for (let k = 0; k < K; k++)
        for (let a = 0; a < 3; a++) rest[ex.rows[k] * 3 + a] += expressions[n] * ex.basis[(n * K + k) * 3 + a];
    }
  }
  const levels = buildDetailLevels(source.baseMesh, source.influences, level);
  let positions = rest;
  for (const l of levels.slice(1))
    if (l.stencil) positions = Float32Array.from(referenceSubdivide(l.stencil, positions));
  const top = levels[levels.length - 1];
  const skinned = Float32Array.from(referenceSkin({ rest: positions, ...top.influences, transforms }));
  const normals = referenceQuadNormals(skinned, top.mesh.quads);
  const expand = (a: ArrayLike<number>) =>
    Float64Array.from(Array.from(top.render.renderVertices).flatMap((v) => [a[v * 3], a[v * 3 + 1], a[v * 3 + 2]]));
  return { positions: expand(skinned), normals: expand(normals) };
}

/** The subdivision stages a body at `level` records, in order (`subdivide-high`, ...). */
export function subdivisionStages(level: LevelName): string[] {
  return LEVEL_NAMES.slice(1, LEVEL_NAMES.indexOf(level) + 1).map((l) => `subdivide-${l}`);
}

/** Encodes what changed, submits it and reads the drawn buffers back (`COPY_SRC` needed). */
export async function evaluateOnGpu(body: BodyEvaluator): Promise<DrawnBody> {
  const device = body.model.device;
  const encoder = device.createCommandEncoder();
  body.encode(encoder);
  device.queue.submit([encoder.finish()]);
  return {
    positions: await readFloats(device, body.positions, body.renderCount * 3),
    normals: await readFloats(device, body.normals, body.renderCount * 3),
  };
}

/** Writes `value` into every f32 of a `STORAGE` buffer with a compute pass (no `COPY_DST` needed). */
export function fillOnGpu(device: GPUDevice, buffer: GPUBuffer, value: number): void {
  const module = device.createShaderModule({
    code: `@group(0) @binding(0) var<storage, read_write> data: array<f32>;
      @compute @workgroup_size(64) fn main(@builtin(global_invocation_id) id: vec3u) {
        if (id.x < arrayLength(&data)) { data[id.x] = ${value.toExponential()}; }
      }`,
  });
  const pipeline = device.createComputePipeline({ layout: 'auto', compute: { module, entryPoint: 'main' } });
  const group = device.createBindGroup({
    layout: pipeline.getBindGroupLayout(0),
    entries: [{ binding: 0, resource: { buffer } }],
  });
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(Math.ceil(buffer.size / 4 / 64));
  pass.end();
  device.queue.submit([encoder.finish()]);
}
