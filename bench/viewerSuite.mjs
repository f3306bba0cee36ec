// The `viewer` suite of `npm run bench`: the app itself (index.html, as `npm start` serves it) in the
// bench's Chromium. Per level: from a slider's `input` event to the end of the frame that shows it
// (the viewer's draw done and the GPU queue idle), the level switch, and an idle page over 5 s
// (frames drawn, the viewer's draw time, the page's main-thread task time from the DevTools
// protocol), beside the same 5 s redrawn every animation frame as the viewer did before it drew on
// demand.
import { readdirSync, readFileSync } from 'node:fs';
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

/**
 * CPU time (user + system, ms) of every process of the Chromium whose profile is `profile` (Linux:
 * /proc/<pid>/stat; NaN elsewhere). With SwiftShader the GPU process draws on the CPU, so this is
 * what an idle or a redrawing page costs the machine.
 */
function chromiumCpuMs(profile) {
  if (!profile) return Number.NaN;
  let ticks = 0;
  let found = false;
  for (const pid of readdirSync('/proc').filter((d) => /^\d+$/.test(d))) {
    try {
      if (!readFileSync(`/proc/${pid}/cmdline`, 'utf8').includes(profile)) continue;
      // Fields after the command's closing parenthesis: utime and stime are the 12th and 13th.
      const stat = readFileSync(`/proc/${pid}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      ticks += Number(fields[11]) + Number(fields[12]);
      found = true;
    } catch {
      // The process ended meanwhile.
    }
  }
  // USER_HZ is 100 on Linux.
  return found ? ticks * 10 : Number.NaN;
}

/** Frames, the viewer's draw ms, the main thread's task ms and Chromium's CPU ms over `ms` left alone. */
async function idle(page, cdp, ms, profile) {
  const read = async () => {
    const { metrics } = await cdp.send('Performance.getMetrics');
    const task = metrics.find((m) => m.name === 'TaskDuration')?.value ?? Number.NaN;
    const stats = await page.evaluate(() => ({ ...window.atlasViewer.stats }));
    return { task: task * 1000, frames: stats.frames, drawMs: stats.drawMs, cpu: chromiumCpuMs(profile) };
  };
  const a = await read();
  await sleep(ms);
  const b = await read();
  return { frames: b.frames - a.frames, drawMs: b.drawMs - a.drawMs, taskMs: b.task - a.task, cpuMs: b.cpu - a.cpu };
}

/**
 * Runs the suite on a fresh page of `context` at `url` (the app's root).
 * @param profile the context's user-data-dir, to find its processes' CPU time
 * @returns {Promise<import('./types').BenchSuite>}
 */
export async function benchViewer(context, url, profile, repeats = 5) {
  const page = await context.newPage();
  await page.setViewportSize({ width: 1280, height: 720 });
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
      await sleep(1500);
      const still = await idle(page, cdp, IDLE_MS, profile);
      // The viewer before it drew on demand: every animation frame, for the same 5 s.
      await page.evaluate(() => window.atlasViewer.renderer.setAnimationLoop(() => window.atlasViewer.draw()));
      const continuous = await idle(page, cdp, IDLE_MS, profile);
      await page.evaluate(() => window.atlasViewer.renderer.setAnimationLoop(null));
      await sleep(1500);
      facts.push(
        { label: `idle 5 s at ${name}: frames drawn`, value: still.frames, unit: 'frames', goal: '0' },
        { label: `idle 5 s at ${name}: viewer draw time`, value: still.drawMs, unit: 'ms' },
        { label: `idle 5 s at ${name}: main-thread task time`, value: still.taskMs, unit: 'ms' },
        { label: `idle 5 s at ${name}: Chromium CPU time, all processes`, value: still.cpuMs, unit: 'ms' },
        { label: `every frame 5 s at ${name}: frames drawn`, value: continuous.frames, unit: 'frames' },
        { label: `every frame 5 s at ${name}: viewer draw time`, value: continuous.drawMs, unit: 'ms' },
        { label: `every frame 5 s at ${name}: main-thread task time`, value: continuous.taskMs, unit: 'ms' },
        { label: `every frame 5 s at ${name}: Chromium CPU time, all processes`, value: continuous.cpuMs, unit: 'ms' },
      );
    }
    return {
      name: 'viewer',
      method:
        "The app (index.html, 1280×720 page) in this Chromium: a length.lowerleg.L input event, or a level picked, to the end of the next frame with the GPU queue idle (performance.now in the page); idle: 5 s untouched, then 5 s redrawn every animation frame as before drawing on demand (frames and draw time from the viewer, main-thread TaskDuration from the DevTools protocol, CPU time of all the browser's processes from /proc).",
      rows,
      facts,
    };
  } finally {
    await page.close();
  }
}
