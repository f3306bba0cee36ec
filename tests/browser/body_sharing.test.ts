/**
 * Bodies sharing one model on the GPU: level data is uploaded when a body first needs it and once for
 * all bodies, and each body keeps its own parameters and results, also after another is destroyed.
 */
import { describe, expect, it } from 'vitest';
import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { readFloats } from '../support/gpuReadback';
import { evaluateOnGpu, referenceBody } from '../support/referenceBody';
import { makeSyntheticModel } from '../support/syntheticModel';
import { makeRandom, makeSkinProblem, maxAbsDiff } from '../support/syntheticSkin';

// Measured on SwiftShader at the high level: 1.2e-7 m and 1.4e-7 m for the two bodies, 1.2e-7 m for
// the survivor; about 10x margin.
const POSITION_BOUND = 1.5e-6;

describe('bodies sharing a BodyModelGpu in Chromium', () => {
  it('uploads a level when the first body at it is made, and once for two bodies', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const model = new BodyModelGpu(got.device, makeSyntheticModel(3));
    expect(model.uploadedLevels).toEqual([]);
    const coarse = new BodyEvaluator(model, 'base');
    expect(model.uploadedLevels).toEqual(['base']);
    const first = new BodyEvaluator(model, 'high');
    expect(model.uploadedLevels).toEqual(['base', 'high']);
    const high = model.level('high');
    const second = new BodyEvaluator(model, 'high');
    expect(model.uploadedLevels).toEqual(['base', 'high']);
    expect(model.level('high')).toBe(high);
    for (const body of [coarse, first, second]) body.destroy(true);
    model.destroy();
    got.device.destroy();
  });

  it('gives two bodies with different parameters each its own result, and one survives the other', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const device = got.device;
    const source = makeSyntheticModel(5);
    const model = new BodyModelGpu(device, source);
    const rnd = makeRandom(23);
    const bodies = [0, 1].map((i) => {
      const evaluator = new BodyEvaluator(model, 'high', GPUBufferUsage.COPY_SRC);
      const params = {
        surface: Float32Array.from({ length: 6 }, () => rnd() * 4 - 2),
        expressions: Float32Array.from({ length: 3 }, () => rnd()),
        transforms: makeSkinProblem(1, 5, 30 + i).transforms,
      };
      evaluator.setSurface(params.surface);
      evaluator.setExpressions(params.expressions);
      evaluator.setSkinTransforms(params.transforms);
      return { evaluator, params };
    });
    // Both in one submission, so that anything one body's passes share with the other's shows.
    const encoder = device.createCommandEncoder();
    for (const { evaluator } of bodies) evaluator.encode(encoder);
    device.queue.submit([encoder.finish()]);
    const wants = bodies.map(({ params: p }) => referenceBody(source, 'high', p.surface, p.expressions, p.transforms));
    for (const [i, { evaluator }] of bodies.entries()) {
      const positions = await readFloats(device, evaluator.positions, evaluator.renderCount * 3);
      expect(maxAbsDiff(positions, wants[i].positions), `body ${i}`).toBeLessThan(POSITION_BOUND);
    }
    // The two bodies differ (measured 1.3 m apart at worst), so a swap of their results would show.
    expect(maxAbsDiff(wants[0].positions, wants[1].positions)).toBeGreaterThan(0.13);

    bodies[0].evaluator.destroy(true);
    const [, survivor] = bodies;
    survivor.params.transforms = makeSkinProblem(1, 5, 40).transforms;
    survivor.evaluator.setSkinTransforms(survivor.params.transforms);
    const gpu = await evaluateOnGpu(survivor.evaluator);
    const p = survivor.params;
    const want = referenceBody(source, 'high', p.surface, p.expressions, p.transforms);
    expect(maxAbsDiff(gpu.positions, want.positions)).toBeLessThan(POSITION_BOUND);
    survivor.evaluator.destroy(true);
    model.destroy();
    device.destroy();
  });
});
