// Per-stage timings of PosePipeline, HandPipeline, FacePipeline and SelfieSegmenter in Node (onnxruntime-web's wasm EP),
// for docs/perception-runtime.md: each fixture image run `--runs` times after one warm-up run, median
// milliseconds per stage printed as one table per pipeline.
//   node tools/perception/time_pose_node.mjs [--runs=5] [--threads=1]
// Needs the models in public/models/perception/. The TypeScript is loaded through vite's SSR module
// loader, so no build step is needed.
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
  const { HandPipeline } = await server.ssrLoadModule('/src/fit/perception/HandPipeline.ts');
  const { FacePipeline } = await server.ssrLoadModule('/src/fit/perception/FacePipeline.ts');
  const { SelfieSegmenter } = await server.ssrLoadModule('/src/fit/perception/SelfieSegmenter.ts');
  const fx = await server.ssrLoadModule('/tests/node/perceptionFixtures.ts');
  const images = readdirSync(new URL('../../tests/fixtures/perception/images/', import.meta.url))
    .filter((f) => f.endsWith('.png'))
    .sort();
  const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
  console.log(`${cpus()[0].model}, ${threads} thread(s), median of ${runs} runs after a warm-up, ms`);
  for (const Pipeline of [PosePipeline, HandPipeline, FacePipeline, SelfieSegmenter]) {
    const pipeline = await Pipeline.create(ort, fx.loadModelFile);
    console.log(`\n${Pipeline.name}`);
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
      console.log([name, `${image.width}x${image.height}`, ...keys.map((k) => median(samples[k]).toFixed(1))].join('\t'));
    }
    await pipeline.dispose();
  }
} finally {
  await server.close();
}
