/**
 * A widget's resources over its life (issue 15, "Memory"): `<atlas-body>` elements created, drawn and
 * removed, and one widget updated many times (through `setParameters` and the `params` attribute), keep
 * the shared device's live buffers and textures (the canvas targets' render targets among them), their
 * bytes, the wasm memory and the JS heap where they were after the first few. A reduced count here; the
 * full 100 cycles and 10,000 updates are the `widget` bench suite's (docs/reliability.md).
 */
import { describe, expect, it } from 'vitest';
import { cdp } from 'vitest/browser';
import { makeRandom } from '../support/syntheticSkin';
import { type WidgetResources, WidgetWorkout } from '../support/widgetWorkout';

const CYCLES = 20;
const UPDATES = 1000;

/** The JS heap after a full collection, bytes (DevTools protocol). */
async function heapBytes(): Promise<number> {
  await cdp().send('HeapProfiler.collectGarbage');
  const usage = (await cdp().send('Runtime.getHeapUsage')) as { usedSize: number };
  return usage.usedSize;
}

describe('a widget leaks nothing', () => {
  it(`over ${CYCLES} create / draw / remove cycles and ${UPDATES} drawn updates`, async () => {
    const workout = await WidgetWorkout.start();
    const cycles: (WidgetResources & { heap: number })[] = [];
    for (let c = 0; c < CYCLES; c++) {
      await workout.unmount(await workout.mount(1));
      cycles.push({ ...(await workout.snapshot()), heap: await heapBytes() });
    }
    console.info('after cycles 1, 5, last:', cycles[0], cycles[4], cycles[CYCLES - 1]);
    const { heap: heap5, ...gpu5 } = cycles[4];
    const { heap: heapLast, ...gpuLast } = cycles[CYCLES - 1];
    // After the first few (three's caches, the model's upload), not one buffer, texture or byte more.
    expect(gpuLast, 'after the last cycle').toEqual(gpu5);
    // Measured: +386,496 B from cycle 5 to 20 (of 24.4 MB; SwiftShader, under load).
    expect(Math.abs(heapLast - heap5), 'JS heap drift over the cycles').toBeLessThan(5e6);

    const [el] = await workout.mount(1);
    const rnd = makeRandom(15);
    const during: (WidgetResources & { heap: number })[] = [];
    for (let u = 0; u < UPDATES; u++) {
      await workout.update(el, u, rnd());
      if (u % 200 === 199) during.push({ ...(await workout.snapshot()), heap: await heapBytes() });
    }
    console.info('during the updates:', during);
    const { heap: heapFirst, ...gpuFirst } = during[0];
    const { heap: heapEnd, ...gpuEnd } = during[during.length - 1];
    expect(gpuEnd, 'after the last update').toEqual(gpuFirst);
    // Measured: +410,644 B from update 200 to 1,000, +35,516 B of it over the last 400.
    expect(Math.abs(heapEnd - heapFirst), 'JS heap drift over the updates').toBeLessThan(4e6);
    await workout.unmount([el]);
    const { heap: heapAfter, ...gpuAfter } = { ...(await workout.snapshot()), heap: await heapBytes() };
    expect(gpuAfter, 'after removing the updated widget').toEqual(gpuLast);
    console.info('after removing it:', gpuAfter, heapAfter);
    workout.stop();
  }, 600_000);
});
