// `npm run bench`: runs the benchmark page (bench/index.html) in headless Chromium with WebGPU,
// prints a table and writes bench/results/<date>-<host>.json.
//   node bench/run.mjs                  SwiftShader (works without a GPU)
//   node bench/run.mjs --hardware-gpu   the machine's own GPU through Vulkan
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { cpus, hostname, release, tmpdir, totalmem } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { createServer } from 'vite';
import { baseArgs, chromeMissingHint, chromePath, hasChromium, webgpuArgs } from '../tests/support/chromium.mjs';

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
const url = `${server.resolvedUrls.local[0]}bench/index.html`;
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
}
const dir = join(root, 'bench', 'results');
mkdirSync(dir, { recursive: true });
const file = join(dir, `${report.date.slice(0, 19).replace(/:/g, '-')}-${report.machine.host}.json`);
writeFileSync(file, `${JSON.stringify(report, null, 2)}\n`);
console.log(`\nwrote ${file.slice(root.length)}`);
