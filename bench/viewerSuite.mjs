// The `viewer` suite of `npm run bench`: the app itself (index.html, as `npm start` serves it) in the
// bench's Chromium. Per level: from a slider's `input` event to the end of the frame that shows it
// (the viewer's draw done and the GPU queue idle), the level switch, and an idle page over 5 s
// (frames drawn, the viewer's draw time, the page's main-thread task time from the DevTools
// protocol), beside the same 5 s redrawn every animation frame as the viewer did before it drew on
// demand.
import { setTimeout as sleep } from 'node:timers/promises';

const LEVELS = ['base', 'high', 'ultra'];
const IDLE_MS = 5000;

const median = (values) => {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};

/** Sets a range or select element's value as a user would and times until the next frame's GPU work is done. */
function timeToFrame({ selector, value, kind }) {
  const viewer = window.atlasViewer;
  const element = document.querySelector(selector);
  if (!viewer || !element) throw new Error(`no viewer or no ${selector}`);
  return new Promise((resolve) => {
    const stop = viewer.onFrame(async () => {
      stop();
      await viewer.device?.queue.onSubmittedWorkDone();
      resolve(performance.now() - started);
    });
    const proto = kind === 'select' ? HTMLSelectElement.prototype : HTMLInputElement.prototype;
    const setter = Object.getOwnPropertyDescriptor(proto, 'value').set;
    const started = performance.now();
    setter.call(element, String(value));
    element.dispatchEvent(new Event(kind === 'select' ? 'change' : 'input', { bubbles: true }));
  });
}

/** Frames, the viewer's draw ms and the main thread's task ms over `ms` of the page left alone. */
async function idle(page, cdp, ms) {
  const read = async () => {
    const { metrics } = await cdp.send('Performance.getMetrics');
    const task = metrics.find((m) => m.name === 'TaskDuration')?.value ?? Number.NaN;
    const stats = await page.evaluate(() => ({ ...window.atlasViewer.stats }));
    return { task: task * 1000, frames: stats.frames, drawMs: stats.drawMs };
  };
  const a = await read();
  await sleep(ms);
  const b = await read();
  return { frames: b.frames - a.frames, drawMs: b.drawMs - a.drawMs, taskMs: b.task - a.task };
}

/**
 * Runs the suite on a fresh page of `context` at `url` (the app's root).
 * @returns {Promise<import('./types').BenchSuite>}
 */
export async function benchViewer(context, url, repeats = 5) {
  const page = await context.newPage();
  try {
    await page.goto(url);
    await page
      .getByText("correctives' MLP on")
      .first()
      .waitFor({ timeout: 10 * 60_000 });
    const cdp = await context.newCDPSession(page);
    await cdp.send('Performance.enable');
    await page.getByText('Skeletal attributes').click();
    await sleep(1500);
    const rows = [];
    const facts = [];
    const slider = { selector: 'input[aria-label="length.lowerleg.L"]', kind: 'range' };
    const level = { selector: 'select[aria-label="level of detail"]', kind: 'select' };
    for (const name of LEVELS) {
      if (name !== 'base') {
        const ms = await page.evaluate(timeToFrame, { ...level, value: name });
        rows.push({ label: `level switch to ${name}, to its first frame`, medianMs: ms, runs: 1 });
      }
      const times = [];
      for (let i = 0; i < repeats; i++) {
        times.push(await page.evaluate(timeToFrame, { ...slider, value: i % 2 ? 0.05 : -0.05 }));
      }
      rows.push({ label: `slider input to its frame, ${name}`, medianMs: median(times), runs: repeats });
      await sleep(500);
      const still = await idle(page, cdp, IDLE_MS);
      facts.push(
        { label: `idle 5 s at ${name}: frames drawn`, value: still.frames, unit: 'frames', goal: '0' },
        { label: `idle 5 s at ${name}: main-thread task time`, value: still.taskMs, unit: 'ms' },
      );
    }
    // The viewer before it drew on demand: every animation frame, for the same 5 s (at ultra).
    await page.evaluate(() => window.atlasViewer.renderer.setAnimationLoop(() => window.atlasViewer.draw()));
    const continuous = await idle(page, cdp, IDLE_MS);
    await page.evaluate(() => window.atlasViewer.renderer.setAnimationLoop(null));
    facts.push(
      { label: 'redrawn every frame 5 s at ultra: frames drawn', value: continuous.frames, unit: 'frames' },
      { label: 'redrawn every frame 5 s at ultra: viewer draw time', value: continuous.drawMs, unit: 'ms' },
      { label: 'redrawn every frame 5 s at ultra: main-thread task time', value: continuous.taskMs, unit: 'ms' },
    );
    return {
      name: 'viewer',
      method:
        'The app (index.html) in this Chromium: a length.lowerleg.L input event, or a level picked, to the end of the next frame with the GPU queue idle (performance.now in the page); idle rows: 5 s untouched, frames from the viewer, main-thread TaskDuration from the DevTools protocol.',
      rows,
      facts,
    };
  } finally {
    await page.close();
  }
}
