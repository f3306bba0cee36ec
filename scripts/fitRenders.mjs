// The photo fitter's rendered evaluation set (docs/fitting.md, "Evaluation").
//   node scripts/fitRenders.mjs render [--count=12] [--first=1000] [--out=.cache/fit-renders] [--size=720x960]
//     draws `count` random bodies (seeds first, first + 1, …; held out from the tests' 1–119) with the
//     app's renderer in headless Chromium (WebGPU on SwiftShader) and writes render-<seed>.png with its
//     ground truth render-<seed>.json (bench/fit/renderScene.ts, bench/fit/truth.ts).
//   node scripts/fitRenders.mjs evaluate [--dir=.cache/fit-renders] [--count=N] [--fast] [--configurations=JSON] [--json=FILE]
//     fits every render of the folder with perception then the solver, in Node: keypoints only, + depth,
//     + mask (where the solver has stage 3), and prints the tables (bench/fit/evaluateRenders.ts).
//     --configurations replaces the ablation's rows, e.g. '[{"label":"+ mask","depth":true,"mask":true}]'
//     (`FitConfiguration`: `mask` hands perception's person mask to the solver, `options` go to fitBody);
//     --json writes every render's outcomes.
//   node scripts/fitRenders.mjs summarise --json=FILE [--dir=.cache/fit-renders]
//     the tables of an evaluate run's JSON (written after every render, so also of a run cut short).
//   node scripts/fitRenders.mjs noise [--dir=.cache/fit-val]
//     perception alone: each body keypoint's RMS detection error in units of the person's size
//     (bench/fit/detectionNoise.ts), on the validation renders, for stage 1's per-keypoint noise.
// The TypeScript loads through vite's SSR module loader, as vitest does.
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { chromium } from 'playwright-core';
import { createServer } from 'vite';
import { baseArgs, chromeMissingHint, chromePath, hasChromium, webgpuArgs } from '../tests/support/chromium.mjs';

const root = new URL('..', import.meta.url).pathname;
const [command = 'render', ...rest] = process.argv.slice(2);
const option = (name, fallback) => {
  const a = rest.find((x) => x === `--${name}` || x.startsWith(`--${name}=`));
  return a === undefined ? fallback : a.includes('=') ? a.slice(a.indexOf('=') + 1) : true;
};
if (!['render', 'evaluate', 'noise', 'summarise'].includes(command)) {
  console.error(`unknown command "${command}": expected render, evaluate, noise or summarise`);
  process.exit(2);
}

const server = await createServer({
  configFile: join(root, 'vite.config.ts'),
  server: { port: 0, host: '127.0.0.1', open: false, hmr: false },
  logLevel: 'error',
});
try {
  if (command === 'render') await render();
  else if (command === 'summarise') {
    const { summariseJson } = await server.ssrLoadModule('/bench/fit/evaluationTables.ts');
    const file = option('json');
    if (typeof file !== 'string') throw new Error('summarise needs --json=FILE (what evaluate --json wrote)');
    await summariseJson(resolve(file), resolve(option('dir', join(root, '.cache/fit-renders'))), (line) =>
      console.log(line),
    );
  } else if (command === 'noise') {
    const { measureDetectionNoise } = await server.ssrLoadModule('/bench/fit/detectionNoise.ts');
    const noise = await measureDetectionNoise(resolve(option('dir', join(root, '.cache/fit-val'))), (line) =>
      console.log(line),
    );
    const round = (a) => a.map((v) => Number(v.toFixed(4)));
    console.log(
      JSON.stringify({
        rms: round(noise.rms),
        median: round(noise.median),
        count: noise.count,
        renders: noise.renders,
      }),
    );
  } else {
    const { evaluateRenderFolder } = await server.ssrLoadModule('/bench/fit/evaluateRenders.ts');
    await evaluateRenderFolder(resolve(option('dir', join(root, '.cache/fit-renders'))), {
      count: option('count') ? Number(option('count')) : undefined,
      fast: option('fast', false) === true,
      json: option('json') ? resolve(option('json')) : undefined,
      configurations: option('configurations') ? JSON.parse(option('configurations')) : undefined,
      print: (line) => console.log(line),
    });
  }
} finally {
  await server.close();
}

async function render() {
  const count = Number(option('count', 12));
  const first = Number(option('first', 1000));
  const [width, height] = String(option('size', '720x960')).split('x').map(Number);
  if (!(count > 0 && width >= 64 && height >= 64)) throw new Error(`bad --count ${count} or --size ${width}x${height}`);
  const out = resolve(option('out', join(root, '.cache/fit-renders')));
  mkdirSync(out, { recursive: true });
  if (!hasChromium()) throw new Error(chromeMissingHint);
  const { loadFitModel } = await server.ssrLoadModule('/bench/fit/evaluateRenders.ts');
  const { makeRenderScene } = await server.ssrLoadModule('/bench/fit/renderScene.ts');
  const { truthOf } = await server.ssrLoadModule('/bench/fit/truth.ts');
  const model = await loadFitModel();
  await server.listen();
  const profile = mkdtempSync(join(tmpdir(), 'atlas-fit-renders-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromePath,
    headless: true,
    args: [...baseArgs, ...webgpuArgs],
    viewport: { width, height },
    deviceScaleFactor: 1,
  });
  try {
    const page = await context.newPage();
    page.on('console', (m) => {
      if (m.type() === 'error') console.error(`[page] ${m.text()}`);
    });
    await page.goto(`${server.resolvedUrls.local[0]}bench/fit/render.html`);
    await page.waitForFunction(() => window.atlasFitRender !== undefined, null, { timeout: 5 * 60_000 });
    const status = await page.evaluate(() => (window.atlasFitRender.ok ? null : window.atlasFitRender.error));
    if (status) throw new Error(`the render page failed: ${status}`);
    for (let seed = first; seed < first + count; seed++) {
      const t = performance.now();
      const scene = makeRenderScene(model, seed, { width, height });
      await page.evaluate((s) => window.atlasFitRender.render(s), scene);
      const png = await page.locator('#view').screenshot({ type: 'png' });
      const name = `render-${seed}`;
      writeFileSync(join(out, `${name}.png`), png);
      writeFileSync(join(out, `${name}.json`), `${JSON.stringify({ ...scene, truth: truthOf(model, scene) })}\n`);
      console.log(`${name}.png ${width}×${height} in ${Math.round(performance.now() - t)} ms`);
    }
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
    model.dispose();
  }
  console.log(`wrote ${count} renders to ${out}`);
}
