import { describe, expect, it } from 'vitest';
import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { buildDetailLevels, type LevelName } from '../../src/model/lod';
import { readFloats } from '../support/gpuReadback';
import { referenceQuadNormals, referenceSubdivide } from '../support/meshFixtures';
import { makeSyntheticModel } from '../support/syntheticModel';
import { makeRandom, makeSkinProblem, maxAbsDiff, referenceSkin } from '../support/syntheticSkin';

/** The whole chain on the CPU from the literal formulas, for comparison. */
function referenceBody(
  source: ReturnType<typeof makeSyntheticModel>,
  level: LevelName,
  surface: Float32Array,
  expressions: Float32Array,
  transforms: Float32Array,
) {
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

describe('BodyEvaluator in Chromium', () => {
  it.each(['base', 'high'] as LevelName[])(
    'matches the CPU chain at the %s level, and redoes only what changed',
    async (level) => {
      const got = await requestGpuDevice();
      if (!got.ok) throw new Error(got.message);
      const source = makeSyntheticModel(3);
      const model = new BodyModelGpu(got.device, source);
      const body = new BodyEvaluator(model, level, GPUBufferUsage.COPY_SRC);
      const rnd = makeRandom(17);
      const surface = Float32Array.from({ length: 6 }, () => rnd() * 2 - 1);
      const expressions = Float32Array.from({ length: 3 }, () => rnd());
      let transforms = makeSkinProblem(1, 5, 4).transforms;
      body.setSurface(surface);
      body.setExpressions(expressions);
      body.setSkinTransforms(transforms);
      const run = async () => {
        const encoder = got.device.createCommandEncoder();
        body.encode(encoder);
        got.device.queue.submit([encoder.finish()]);
        return {
          positions: await readFloats(got.device, body.positions, body.renderCount * 3),
          normals: await readFloats(got.device, body.normals, body.renderCount * 3),
        };
      };
      let gpu = await run();
      let want = referenceBody(source, level, surface, expressions, transforms);
      expect(maxAbsDiff(gpu.positions, want.positions)).toBeLessThan(1e-5);
      expect(maxAbsDiff(gpu.normals, want.normals)).toBeLessThan(1e-4);
      expect(body.dirty).toBe(false);

      // A new pose only: still right, from the kept rest shape.
      transforms = makeSkinProblem(1, 5, 9).transforms;
      body.setSkinTransforms(transforms);
      gpu = await run();
      want = referenceBody(source, level, surface, expressions, transforms);
      expect(maxAbsDiff(gpu.positions, want.positions)).toBeLessThan(1e-5);

      expect(() => body.setSurface(new Float32Array([Number.NaN]))).toThrow(/NaN/);
      expect(() => body.setSurface(new Float32Array(7))).toThrow(/has 6/);
      body.destroy(true);
      model.destroy();
    },
  );
});
