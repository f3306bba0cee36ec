/**
 * One body's chain on the GPU against the literal formulas on the CPU, on a small synthetic model
 * (no correctives) at every level, after each kind of change: which stages each update records, and
 * that a pose or expression change reuses what the GPU kept, shown by overwriting the model's
 * template on the GPU in between.
 */
import { describe, expect, it } from 'vitest';
import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { LEVEL_NAMES, type LevelName } from '../../src/model/lod';
import { evaluateOnGpu, fillOnGpu, referenceBody, subdivisionStages } from '../support/referenceBody';
import { makeSyntheticModel } from '../support/syntheticModel';
import { makeRandom, makeSkinProblem, maxAbsDiff } from '../support/syntheticSkin';

// Measured on SwiftShader, worst over the updates below: positions 1.8e-7 m at every level; normals
// (against the literal normals of the literal positions, so tiny faces amplify f32 differences)
// 1.2e-6 at base, 4.2e-6 at high, 8.9e-6 at ultra. About 10x margin on each.
const POSITION_BOUND = 1.5e-6;
const NORMAL_BOUND: Record<LevelName, number> = { base: 1e-5, high: 4e-5, ultra: 8e-5 };

describe('BodyEvaluator in Chromium', () => {
  it.each([...LEVEL_NAMES] as LevelName[])(
    'matches the CPU chain within 1.5e-6 m at the %s level and records only the stages downstream of a change',
    async (level) => {
      const got = await requestGpuDevice();
      if (!got.ok) throw new Error(got.message);
      const source = makeSyntheticModel(3);
      const model = new BodyModelGpu(got.device, source);
      const body = new BodyEvaluator(model, level, GPUBufferUsage.COPY_SRC);
      const rnd = makeRandom(17);
      let surface = Float32Array.from({ length: 6 }, () => rnd() * 2 - 1);
      let expressions = Float32Array.from({ length: 3 }, () => rnd());
      let transforms = makeSkinProblem(1, 5, 4).transforms;
      const subdivide = subdivisionStages(level);
      const check = async (stages: string[], what: string) => {
        const gpu = await evaluateOnGpu(body);
        expect(body.lastStages, what).toEqual(stages);
        const want = referenceBody(source, level, surface, expressions, transforms);
        expect(maxAbsDiff(gpu.positions, want.positions), what).toBeLessThan(POSITION_BOUND);
        expect(maxAbsDiff(gpu.normals, want.normals), what).toBeLessThan(NORMAL_BOUND[level]);
      };

      body.setSurface(surface);
      body.setExpressions(expressions);
      body.setSkinTransforms(transforms);
      await check(['surface', 'expressions', ...subdivide, 'skin', 'normals'], 'first evaluation');
      expect(body.dirty).toBe(false);
      expect(body.encode(got.device.createCommandEncoder())).toBe(false);
      expect(body.lastStages).toEqual([]);

      surface = Float32Array.from({ length: 6 }, () => rnd() * 2 - 1);
      body.setSurface(surface);
      await check(['surface', 'expressions', ...subdivide, 'skin', 'normals'], 'surface change');

      // From here on the template on the GPU is garbage: only a stage that rereads it can go wrong.
      fillOnGpu(got.device, model.template, 1e3);
      transforms = makeSkinProblem(1, 5, 9).transforms;
      body.setSkinTransforms(transforms);
      await check(['skin', 'normals'], 'pose change, from the kept rest shape');

      expressions = Float32Array.from({ length: 3 }, () => rnd());
      body.setExpressions(expressions);
      await check(['expressions', ...subdivide, 'skin', 'normals'], 'expression change, from the kept identity');

      // The surface stage starts from the template again, so it now gives the garbage back.
      body.setSurface(surface);
      const gpu = await evaluateOnGpu(body);
      const want = referenceBody(source, level, surface, expressions, transforms);
      expect(maxAbsDiff(gpu.positions, want.positions)).toBeGreaterThan(100);

      expect(() => body.setSurface(new Float32Array([Number.NaN]))).toThrow(/NaN/);
      expect(() => body.setSurface(new Float32Array(7))).toThrow(/has 6/);
      body.destroy(true);
      model.destroy();
      got.device.destroy();
    },
  );
});
