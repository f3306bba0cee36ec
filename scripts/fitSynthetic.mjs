// The fitter's synthetic evaluation (docs/fitting.md): fits N synthetic bodies (default 20, seeds from
// 100: held out from the tests' 1-5) with and without the depth term and prints the error tables.
//   node scripts/fitSynthetic.mjs [bodies] [first seed] [weights as JSON, e.g. '{"keypointNoise":0.003}']
//                                 [stage 1's schedule as JSON, e.g. '[{"prior":1,"iterations":60}]']
// Loads the TypeScript through vite's SSR module loader, as vitest does.
import { createServer } from 'vite';

const count = Number(process.argv[2] ?? 20);
const first = Number(process.argv[3] ?? 100);
const weights = JSON.parse(process.argv[4] ?? '{}');
const schedule = process.argv[5] ? JSON.parse(process.argv[5]) : undefined;
const server = await createServer({
  server: { middlewareMode: true, hmr: false, ws: false },
  appType: 'custom',
  logLevel: 'error',
});
try {
  const { runSyntheticSet } = await server.ssrLoadModule('/tests/node/fitSyntheticSet.ts');
  await runSyntheticSet(count, first, (line) => console.log(line), weights, schedule);
} finally {
  await server.close();
}
