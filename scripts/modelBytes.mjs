// How many bytes the viewer downloads before its first frame and in all (issue 11, item 7), raw and
// gzip (level 6, as bench/run.mjs counts the wire), per file and per group:
//   node scripts/modelBytes.mjs [MODEL_DIR] [--build]
// MODEL_DIR: a model folder (default public/models/default). --build also counts the app's own files
// (vite build: code, wasm, styles; public/assets: skin masks), which arrive before the first frame too.
// Groups: "before the first frame" = model.json + model.safetensors (src/model/loadModel.ts,
// loadModelProgressive), "viewer loads" = model.json + every .safetensors (the viewer skips the ONNX
// graphs), "whole folder" = every file. Goals: ≤ 4 MB before the first body, ≤ 15 MiB gzip in all.
import { mkdtempSync, readdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { gzipSync } from 'node:zlib';

const root = new URL('..', import.meta.url).pathname;
const args = process.argv.slice(2);
const dir = resolve(args.find((a) => !a.startsWith('--')) ?? join(root, 'public', 'models', 'default'));
const CORE = ['model.json', 'model.safetensors'];

const sizeOf = (path) => {
  const bytes = readFileSync(path);
  return [bytes.length, gzipSync(bytes, { level: 6 }).length];
};
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const mb = (n) => `${(n / 1e6).toFixed(2)} MB = ${(n / 2 ** 20).toFixed(2)} MiB`;
const line = (label, [raw, gz]) =>
  console.log(`${label.padEnd(44)} ${mb(raw).padStart(24)}  gzip ${mb(gz).padStart(24)}`);

const files = readdirSync(dir)
  .filter((f) => statSync(join(dir, f)).isFile())
  .sort();
const sizes = Object.fromEntries(files.map((f) => [f, sizeOf(join(dir, f))]));
const total = (pick) => files.filter(pick).reduce((acc, f) => add(acc, sizes[f]), [0, 0]);

console.log(`Model folder ${dir} (format version ${JSON.parse(readFileSync(join(dir, 'model.json'))).version})`);
for (const f of files) line(`  ${f}`, sizes[f]);
const first = total((f) => CORE.includes(f));
const viewer = total((f) => f === 'model.json' || f.endsWith('.safetensors'));
const whole = total(() => true);
line('model: before the first frame', first);
line('model: what the viewer loads', viewer);
line('model: whole folder', whole);

let app = [0, 0];
if (args.includes('--build')) {
  const { build } = await import('vite');
  const dist = mkdtempSync(join(tmpdir(), 'atlas-dist-'));
  await build({
    configFile: join(root, 'vite.config.ts'),
    logLevel: 'error',
    build: { outDir: dist, emptyOutDir: true },
  });
  const walk = (d) => {
    for (const name of readdirSync(d)) {
      const path = join(d, name);
      if (statSync(path).isDirectory()) {
        if (name !== 'models') walk(path);
      } else app = add(app, sizeOf(path));
    }
  };
  walk(dist);
  rmSync(dist, { recursive: true, force: true });
  line('app: code, wasm, styles, assets', app);
  line('all before the first frame (app + core)', add(app, first));
  line('all the viewer loads (app + model)', add(app, viewer));
}
const goals = [
  [`before the first frame ≤ 4 MB (gzip ${mb(add(app, first)[1])})`, add(app, first)[1] <= 4e6],
  [`whole model folder ≤ 15 MiB gzip (${mb(whole[1])})`, whole[1] <= 15 * 2 ** 20],
];
for (const [what, met] of goals) console.log(`${met ? 'met    ' : 'NOT MET'}  ${what}`);
