// The `widget` suite of `npm run bench` (issue 15): `<atlas-body>` on a page of its own
// (bench/widget.html, bench/widgetPage.ts) in the bench's Chromium.
//   Memory: 100 cycles of a widget added, drawn and removed, then 10,000 drawn updates of one widget
//   (setParameters and the params attribute in turn): the shared device's live GPU buffers and textures
//   and their bytes (tests/support/bufferLedger.ts), the wasm memory, and the JS heap after a full
//   collection (DevTools protocol), sampled along the way.
//   Frame cost: with 1, 5 and 20 widgets on the page, from a change of one widget, or of all, to the end
//   of the frame that shows it (every changed widget drawn, the GPU queue idle); and what each extra
//   widget holds (GPU bytes, JS heap).

import { setTimeout as sleep } from 'node:timers/promises';

const CYCLES = 100;
const CYCLE_STEP = 10;
const UPDATES = 10_000;
const UPDATE_STEP = 1000;
const COUNTS = [1, 5, 20];
const RUNS = 10;

const median = (values) => {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};

/**
 * Runs the suite on a fresh page of `context`.
 * @param url the dev server's root URL
 * @param options `cycles`, `updates` (fewer for a quick look); `only`: `frames`, `cycles` or `updates`, one part
 * @returns {Promise<import('./types').BenchSuite>}
 */
export async function benchWidget(context, url, { cycles = CYCLES, updates = UPDATES, only } = {}) {
  const page = await context.newPage();
  // Twenty 160×200 widgets in three rows, all within the viewport (a widget out of view does not draw).
  await page.setViewportSize({ width: 1280, height: 800 });
  try {
    await page.goto(`${url}bench/widget.html`);
    await page.waitForFunction(() => window.atlasWidgetBench !== undefined, null, { timeout: 10 * 60_000 });
    // A dependency vite had not bundled yet reloads the page once it has: wait for that to pass.
    await sleep(3000);
    await page.waitForFunction(() => window.atlasWidgetBench !== undefined, null, { timeout: 10 * 60_000 });
    const cdp = await context.newCDPSession(page);
    const sample = async () => {
      const resources = await page.evaluate(() => window.atlasWidgetBench.snapshot());
      await cdp.send('HeapProfiler.collectGarbage');
      const { usedSize } = await cdp.send('Runtime.getHeapUsage');
      return { ...resources, heap: usedSize };
    };
    await page.evaluate(() => window.atlasWidgetBench.start());
    const facts = [];
    const rows = [];
    const fact = (label, value, unit) => facts.push({ label, value, unit });
    const resourceFacts = (when, s) => {
      fact(`${when}: live GPU buffers`, s.buffers, 'bufs');
      fact(`${when}: GPU buffer bytes`, s.bufferBytes, 'B');
      fact(`${when}: live GPU textures`, s.textures, 'texs');
      fact(`${when}: GPU texture bytes`, s.textureBytes, 'B');
      fact(`${when}: wasm memory`, s.wasmBytes, 'B');
      fact(`${when}: JS heap after GC`, s.heap, 'B');
    };

    const empty = await sample();
    const held = {};
    const times = {};
    if (!only || only === 'frames') {
      for (const n of COUNTS) {
        await page.evaluate((k) => window.atlasWidgetBench.mount(k), n);
        held[n] = await sample();
        console.log(`widget suite: ${n} widgets hold`, JSON.stringify(held[n]));
        for (const which of ['one', 'all']) {
          times[`${n} ${which}`] = median(
            await page.evaluate(([w, r]) => window.atlasWidgetBench.timeChanges(w, r), [which, RUNS]),
          );
          console.log(`widget suite: ${n} widgets, ${which} changing: ${times[`${n} ${which}`].toFixed(1)} ms`);
        }
      }
      await page.evaluate(() => window.atlasWidgetBench.unmountAll());
      for (const n of COUNTS) {
        rows.push({ label: `${n} widgets, one changes: change to frame`, medianMs: times[`${n} one`], runs: RUNS });
        rows.push({ label: `${n} widgets, all change: change to frame`, medianMs: times[`${n} all`], runs: RUNS });
      }
      for (const n of COUNTS.slice(1)) {
        fact(`${n} widgets / 1, one changes`, times[`${n} one`] / times['1 one'], '×');
        fact(`${n} widgets / 1, all change`, times[`${n} all`] / times['1 all'], '×');
      }
      const last = COUNTS[COUNTS.length - 1];
      const per = (key) => (held[last][key] - held[1][key]) / (last - 1);
      fact(
        'first widget: GPU buffer + texture bytes',
        held[1].bufferBytes + held[1].textureBytes - empty.bufferBytes - empty.textureBytes,
        'B',
      );
      fact('first widget: JS heap', held[1].heap - empty.heap, 'B');
      fact(`each extra widget (1 → ${last}): GPU buffers`, per('buffers'), 'bufs');
      fact(`each extra widget (1 → ${last}): GPU buffer bytes`, per('bufferBytes'), 'B');
      fact(`each extra widget (1 → ${last}): GPU textures`, per('textures'), 'texs');
      fact(`each extra widget (1 → ${last}): GPU texture bytes`, per('textureBytes'), 'B');
      fact(`each extra widget (1 → ${last}): JS heap`, per('heap'), 'B');
    }
    if (!only || only === 'cycles') {
      const byCycle = [];
      const started = performance.now();
      for (let c = 0; c < cycles; c += CYCLE_STEP) {
        await page.evaluate((n) => window.atlasWidgetBench.cycles(n), Math.min(CYCLE_STEP, cycles - c));
        byCycle.push(await sample());
        console.log(`widget suite: after ${c + CYCLE_STEP} cycles`, JSON.stringify(byCycle.at(-1)));
      }
      rows.push({
        label: 'widget added, loaded, drawn, removed',
        medianMs: (performance.now() - started) / cycles,
        runs: cycles,
      });
      resourceFacts(`after ${CYCLE_STEP} cycles`, byCycle[0]);
      resourceFacts(`after ${cycles} cycles`, byCycle[byCycle.length - 1]);
      fact(`JS heap, cycle ${CYCLE_STEP} to ${cycles}`, byCycle[byCycle.length - 1].heap - byCycle[0].heap, 'B');
    }
    if (!only || only === 'updates') {
      await page.evaluate(() => window.atlasWidgetBench.mount(1));
      const byUpdate = [];
      const started = performance.now();
      for (let u = 0; u < updates; u += UPDATE_STEP) {
        await page.evaluate((n) => window.atlasWidgetBench.updates(n), Math.min(UPDATE_STEP, updates - u));
        byUpdate.push(await sample());
        console.log(`widget suite: after ${u + UPDATE_STEP} updates`, JSON.stringify(byUpdate.at(-1)));
      }
      rows.push({
        label: 'one update, set to drawn',
        medianMs: (performance.now() - started) / updates,
        runs: updates,
      });
      resourceFacts(`after ${UPDATE_STEP} updates`, byUpdate[0]);
      resourceFacts(`after ${updates} updates`, byUpdate[byUpdate.length - 1]);
      fact(`JS heap, update ${UPDATE_STEP} to ${updates}`, byUpdate[byUpdate.length - 1].heap - byUpdate[0].heap, 'B');
      await page.evaluate(() => window.atlasWidgetBench.unmountAll());
    }
    return {
      name: 'widget',
      method:
        'bench/widget.html: <atlas-body> widgets of 160×200 CSS px (device pixel ratio 1) on one 1280×800 page, the default model at base. Memory: live buffers and textures of the shared GPUDevice (createBuffer/createTexture wrapped, bytes as asked for), wasm memory, JS heap after HeapProfiler.collectGarbage. Frame cost: an expression value set on one widget or all, to every changed widget drawn and the queue idle (performance.now in the page), median of 10.',
      rows,
      facts,
    };
  } finally {
    await page.close();
  }
}
