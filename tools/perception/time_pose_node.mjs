// Per-stage timings of PosePipeline in Node (onnxruntime-web's wasm EP, one thread), for
// docs/perception-runtime.md: each fixture image run `--runs` times after one warm-up run, median
// milliseconds per stage printed as a table.
//   node tools/perception/time_pose_node.mjs [--runs=5] [--threads=1]
// Needs public/models/perception/ (pose_detection.onnx, pose_landmark_full.onnx). The TypeScript is
// loaded through vite's SSR module loader, so no build step is needed.
import { readdirSync } from 'node:fs';
import { cpus } from 'node:os';
import { createServer } from 'vite';

const arg = (name, fallback) => {
  const m = process.argv.map((a) => new RegExp(`^--${name}=(\\d+)$`).exec(a)).find(Boolean);
  return m ? Number(m[1]) : fallback;
};
const runs = arg('runs', 5);
const threads = arg('threads', 1);
const root = new URL('../..', import.meta.url).pathname;
const server = await createServer({ root, configFile: false, server: { middlewareMode: true }, logLevel: 'error' });
try {
  const ort = await import('onnxruntime-web');
  ort.env.wasm.numThreads = threads;
  const { PosePipeline } = await server.ssrLoadModule('/src/fit/perception/PosePipeline.ts');
  const fx = await server.ssrLoadModule('/tests/node/perceptionFixtures.ts');
  const pipeline = await PosePipeline.create(ort, fx.loadModelFile);
  const images = readdirSync(new URL('../../tests/fixtures/perception/images/', import.meta.url)).filter((f) =>
    f.endsWith('.png'),
  );
  const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
  console.log(`${cpus()[0].model}, ${threads} thread(s), median of ${runs} runs after a warm-up, ms`);
  let header = false;
  for (const name of images) {
    const image = fx.fixtureImage(name);
    await pipeline.run(image);
    const samples = {};
    for (let i = 0; i < runs; i++) {
      const { timings } = await pipeline.run(image);
      for (const [k, v] of Object.entries(timings)) (samples[k] ??= []).push(v);
    }
    const keys = Object.keys(samples);
    if (!header) {
      console.log(['image', 'size', ...keys].join('\t'));
      header = true;
    }
    const row = keys.map((k) => median(samples[k]).toFixed(1));
    console.log([name, `${image.width}x${image.height}`, ...row].join('\t'));
  }
  await pipeline.dispose();
} finally {
  await server.close();
}
