/**
 * StageTimer on a body's passes: one duration per pass, under the label it was encoded with, none
 * negative, their sum within the round's span and the span within the wall time; a new round per
 * read; and clear errors without timestamp queries or past its capacity.
 */
import { describe, expect, it } from 'vitest';
import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { StageTimer } from '../../src/gpu/StageTimer';
import { makeSyntheticModel } from '../support/syntheticModel';
import { makeSkinProblem } from '../support/syntheticSkin';

async function timedDevice(): Promise<GPUDevice> {
  const got = await requestGpuDevice(navigator.gpu, { optionalFeatures: ['timestamp-query'] });
  if (!got.ok) throw new Error(got.message);
  if (!got.device.features.has('timestamp-query')) throw new Error('this adapter has no timestamp-query');
  return got.device;
}

describe('StageTimer in Chromium', () => {
  it('times each pass under its label, none negative, summing to at most the span', async () => {
    const device = await timedDevice();
    const model = new BodyModelGpu(device, makeSyntheticModel(3));
    const body = new BodyEvaluator(model, 'ultra');
    const timer = new StageTimer(device);
    const round = async () => {
      const t0 = performance.now();
      const encoder = device.createCommandEncoder();
      body.encode(encoder, timer);
      timer.resolve(encoder);
      device.queue.submit([encoder.finish()]);
      await device.queue.onSubmittedWorkDone();
      const wall = performance.now() - t0;
      const times = await timer.read();
      expect([...times.keys()]).toEqual(body.lastStages);
      for (const ms of times.values()) expect(ms).toBeGreaterThanOrEqual(0);
      const sum = [...times.values()].reduce((a, b) => a + b, 0);
      expect(sum).toBeLessThanOrEqual(timer.spanMs);
      // Timestamps are not rounded under --enable-unsafe-webgpu (measured: ns steps), so the GPU's span
      // lies inside the wall time from encoding to the queue's completion.
      expect(timer.spanMs).toBeLessThanOrEqual(wall);
    };
    await round();
    expect(body.lastStages).toEqual(['surface', 'expressions', 'subdivide-high', 'subdivide-ultra', 'skin', 'normals']);
    body.setSkinTransforms(makeSkinProblem(1, 5, 2).transforms);
    await round();
    expect(body.lastStages).toEqual(['skin', 'normals']);
    // Nothing encoded: an empty round.
    await round();
    expect(timer.spanMs).toBe(0);
    timer.destroy();
    body.destroy(true);
    model.destroy();
    device.destroy();
  });

  it('refuses a device without timestamp-query and more passes than its capacity', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    expect(got.device.features.has('timestamp-query')).toBe(false);
    expect(() => new StageTimer(got.device)).toThrow(/lacks timestamp-query/);
    got.device.destroy();
    const device = await timedDevice();
    const timer = new StageTimer(device, 2);
    timer.writes('a');
    timer.writes('b');
    expect(() => timer.writes('c')).toThrow(/more than 2 passes/);
    timer.destroy();
    device.destroy();
  });
});
