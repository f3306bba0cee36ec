// `npm run bench`: runs the benchmark page (bench/index.html) in headless Chromium with WebGPU,
// prints a table and writes bench/results/<date>-<host>.json.
//   node bench/run.mjs                  SwiftShader (works without a GPU)
//   node bench/run.mjs --hardware-gpu   the machine's own GPU through Vulkan
//   node bench/run.mjs --suites=body --frames=5   a subset, fewer frames
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { cpus, hostname, release, tmpdir, totalmem } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { build, createServer } from 'vite';
import { baseArgs, chromeMissingHint, chromePath, hasChromium, webgpuArgs } from '../tests/support/chromium.mjs';
import { benchViewer } from './viewerSuite.mjs';
import { benchWidget } from './widgetSuite.mjs';

const root = new URL('..', import.meta.url).pathname;
const hardware = process.argv.includes('--hardware-gpu');
if (!hasChromium()) {
  console.error(chromeMissingHint);
  process.exit(1);
}
const gpuArgs = hardware
  ? ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--ignore-gpu-blocklist']
  : webgpuArgs;
const args = [...baseArgs, ...gpuArgs];

// The kinematics suite loads the benchmark build of the wasm module (synthetic bodies included).
execFileSync('node', [join(root, 'wasm', 'build.mjs'), '--bench'], { stdio: ['ignore', 'inherit', 'inherit'] });

const server = await createServer({
  configFile: join(root, 'vite.config.ts'),
  server: { port: 0, open: false, host: '127.0.0.1' },
  logLevel: 'error',
});
await server.listen();
// --suites=skinning,body and --frames=N pass through to the page (bench/main.ts).
const query = new URLSearchParams();
for (const a of process.argv.slice(2)) {
  const m = /^--(suites|frames)=(.+)$/.exec(a);
  if (m) query.set(m[1], m[2]);
}
const url = `${server.resolvedUrls.local[0]}bench/index.html?${query}`;
// --suites=… names the suites to run; without it, all of them.
const wanted = query.get('suites')?.split(',');
const profile = mkdtempSync(join(tmpdir(), 'atlas-bench-'));
const context = await chromium.launchPersistentContext(profile, { executablePath: chromePath, headless: true, args });
let outcome;
try {
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') console.error(`[page] ${m.text()}`);
  });
  await page.goto(url);
  await page.waitForFunction(() => window.atlasBench !== undefined, null, { timeout: 20 * 60_000, polling: 500 });
  outcome = await page.evaluate(() => window.atlasBench);
  // The app itself, on its own page (bench/viewerSuite.mjs).
  if (outcome.ok && (!wanted || wanted.includes('viewer'))) {
    outcome.result.suites.push(await benchViewer(context, server.resolvedUrls.local[0], profile));
  }
  // <atlas-body> on a page of its own (bench/widgetSuite.mjs); --cycles=N --updates=N for a quick look,
  // --widget-only=frames|cycles|updates for one part.
  if (outcome.ok && (!wanted || wanted.includes('widget'))) {
    const count = (name) => Number(process.argv.find((a) => a.startsWith(`--${name}=`))?.split('=')[1]) || undefined;
    const only = process.argv.find((a) => a.startsWith('--widget-only='))?.split('=')[1];
    const options = { cycles: count('cycles'), updates: count('updates'), only };
    outcome.result.suites.push(await benchWidget(context, server.resolvedUrls.local[0], options));
  }
} finally {
  const browserVersion = context.browser()?.version() ?? 'unknown';
  await context.close();
  await server.close();
  rmSync(profile, { recursive: true, force: true });
  if (outcome) outcome.browserVersion = browserVersion;
}
if (!outcome.ok) {
  console.error(`Benchmark page failed: ${outcome.error}`);
  process.exit(1);
}

const { adapter, suites } = outcome.result;
if (suites.some((s) => s.name === 'kinematics')) {
  // The same Rust code and synthetic bodies built natively, measured in this run beside the wasm figures.
  console.log('Timing the native build of the kinematics benchmarks (cargo --release)…');
  const native = execFileSync(
    'cargo',
    ['run', '--quiet', '--release', '--features', 'synthetic', '--example', 'bench_native'],
    { cwd: join(root, 'wasm'), encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] },
  );
  suites.push({
    name: 'kinematics (native)',
    method:
      'wasm/examples/bench_native.rs: the kinematics suite on the same synthetic bodies, native x86_64 (SSE2), one thread.',
    rows: JSON.parse(native).rows,
  });
}
// Everything the viewer downloads: the production build (code, wasm, styles) and public/ (model,
// textures), as files and gzip-compressed as a server would send them.
if (!wanted || wanted.includes('download')) {
  console.log('Measuring the download size of the production build (vite build)…');
  const dist = mkdtempSync(join(tmpdir(), 'atlas-dist-'));
  await build({
    configFile: join(root, 'vite.config.ts'),
    logLevel: 'error',
    build: { outDir: dist, emptyOutDir: true },
  });
  // The viewer loads model.json and the safetensors; the ONNX graphs are for other runtimes and the fitter,
  // and onnxruntime-web's files (dist/ort/, the vite config's ortFiles plugin) for the correctives once
  // something turns onnxruntime-web on.
  const GRAPHS = 'model ONNX graphs (not loaded by the viewer)';
  const ORT = 'onnxruntime-web wasm + glue, dist/ort/ (not loaded by the viewer)';
  const sizes = { code: [0, 0], model: [0, 0], assets: [0, 0], [GRAPHS]: [0, 0], [ORT]: [0, 0] };
  // Per file of dist/ort/ and the corrective graph: [files, gzip] bytes.
  const ortBytes = new Map();
  const walk = (dir) => {
    for (const name of readdirSync(dir)) {
      const path = join(dir, name);
      if (statSync(path).isDirectory()) {
        walk(path);
        continue;
      }
      const bytes = readFileSync(path);
      const pair = [bytes.length, gzipSync(bytes, { level: 6 }).length];
      const kind = path.endsWith('.onnx')
        ? GRAPHS
        : path.slice(dist.length).startsWith('/ort/')
          ? ORT
          : path.includes('/models/')
            ? 'model'
            : path.includes('/assets/skin/')
              ? 'assets'
              : 'code';
      if (kind === ORT || path.endsWith('pose_correctives.onnx')) ortBytes.set(name, pair);
      sizes[kind][0] += pair[0];
      sizes[kind][1] += pair[1];
    }
  };
  walk(dist);
  rmSync(dist, { recursive: true, force: true });
  const mib = (b) => b / 2 ** 20;
  // What turning onnxruntime-web on for the correctives adds: its wasm and glue (as the build serves
  // them), its JavaScript (the bundle `loadOrt` imports, minified already: measured from the package,
  // since the viewer does not import it yet) and the corrective graph.
  const ortDist = join(root, 'node_modules', 'onnxruntime-web', 'dist');
  const fileBytes = (path) => {
    const bytes = readFileSync(path);
    return [bytes.length, gzipSync(bytes, { level: 6 }).length];
  };
  const added = {
    'wasm EP': ['ort.wasm.bundle.min.mjs', 'ort-wasm-simd-threaded.wasm', 'ort-wasm-simd-threaded.mjs'],
    'WebGPU EP (JSEP)': ['ort.bundle.min.mjs', 'ort-wasm-simd-threaded.jsep.wasm', 'ort-wasm-simd-threaded.jsep.mjs'],
  };
  const addedFacts = Object.entries(added).flatMap(([ep, names]) => {
    const total = [0, 0];
    for (const name of [...names, 'pose_correctives.onnx']) {
      const pair = ortBytes.get(name) ?? (name.startsWith('ort.') ? fileBytes(join(ortDist, name)) : undefined);
      if (!pair) throw new Error(`${name} is not in the build (dist/ort/ or the model)`);
      total[0] += pair[0];
      total[1] += pair[1];
    }
    return [
      { label: `ORT correctives, ${ep}: JS + wasm + glue + graph, files`, value: mib(total[0]), unit: 'MiB' },
      { label: `ORT correctives, ${ep}: JS + wasm + glue + graph, gzip`, value: mib(total[1]), unit: 'MiB' },
    ];
  });
  suites.push({
    name: 'download',
    method:
      'Files of `vite build` (index.html, JS, CSS, wasm, dist/ort/) and of public/ that it copies; gzip level 6 for the wire.',
    rows: [],
    facts: Object.entries(sizes)
      .flatMap(([kind, [raw, gz]]) => [
        { label: `${kind}, files`, value: mib(raw), unit: 'MiB' },
        { label: `${kind}, gzip`, value: mib(gz), unit: 'MiB' },
      ])
      .concat(
        ['files', 'gzip'].map((form, i) => ({
          label: `viewer loads, ${form}`,
          value: mib(
            Object.entries(sizes)
              .filter(([kind]) => !kind.includes('not loaded'))
              .reduce((a, [, pair]) => a + pair[i], 0),
          ),
          unit: 'MiB',
        })),
      )
      .concat(addedFacts),
  });
}
const report = {
  date: new Date().toISOString(),
  machine: {
    host: hostname(),
    cpu: cpus()[0]?.model ?? 'unknown',
    cores: cpus().length,
    memoryGiB: Math.round(totalmem() / 2 ** 30),
    os: `${process.platform} ${release()}`,
  },
  browser: { name: 'Chromium', version: outcome.browserVersion, path: chromePath, args: gpuArgs },
  adapter,
  suites,
};

const fmt = (x) => (x === undefined ? '—' : x < 0.1 ? x.toFixed(4) : x < 1 ? x.toFixed(3) : x.toFixed(2));
console.log(`\nATLAS Web benchmarks, ${report.date}`);
console.log(`machine: ${report.machine.cpu} (${report.machine.cores} cores), ${report.machine.os}`);
console.log(
  `browser: Chromium ${report.browser.version}; adapter: ${Object.values(adapter).filter(Boolean).join(' / ')}`,
);
for (const suite of suites) {
  console.log(`\n${suite.name}: ${suite.method}`);
  console.log(
    `${'what'.padEnd(48)} ${'vertices'.padStart(9)} ${'median ms'.padStart(10)} ${'GPU ms'.padStart(9)} ${'runs'.padStart(5)}`,
  );
  for (const r of suite.rows) {
    console.log(
      `${r.label.padEnd(48)} ${String(r.vertices ?? '').padStart(9)} ${fmt(r.medianMs).padStart(10)} ${fmt(r.gpuMedianMs).padStart(9)} ${String(r.runs).padStart(5)}`,
    );
  }
  for (const f of suite.facts ?? []) {
    const value = Math.abs(f.value) < 1e-3 && f.value !== 0 ? f.value.toExponential(1) : fmt(f.value);
    console.log(`  ${f.label.padEnd(58)} ${value.padStart(9)} ${f.unit.padEnd(4)}${f.goal ? ` goal ${f.goal}` : ''}`);
  }
}
const dir = join(root, 'bench', 'results');
mkdirSync(dir, { recursive: true });
const file = join(dir, `${report.date.slice(0, 19).replace(/:/g, '-')}-${report.machine.host}.json`);
writeFileSync(file, `${JSON.stringify(report, null, 2)}\n`);
console.log(`\nwrote ${file.slice(root.length)}`);
