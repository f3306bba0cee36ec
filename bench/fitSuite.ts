import { PhotoFitter } from '../src/fit/PhotoFitter';
import { loadPhoto } from '../src/fit/photo/loadPhoto';
import { BodyKeypointModel } from '../src/fit/solve/BodyKeypointModel';
import { type BodyFitInput, type BodyFitOptions, fitBody } from '../src/fit/solve/fitBody';
import { Kinematics } from '../src/kinematics/Kinematics';
import { loadModel } from '../src/model/loadModel';
import { FIT_RENDER_FIXTURES } from './fit/fixtures';
import type { RenderScene } from './fit/renderScene';
import { errorsOf, evaluateBody, type RenderErrors } from './fit/truth';
import { type BenchFact, type BenchSuite, median } from './types';

const FIXTURES = '/tests/fixtures/fit-renders/';

/** Means of a list of error records. */
function meanOf(list: RenderErrors[]): RenderErrors {
  const out = { paMpjpe: 0, paPve: 0, mpjpe: 0, keypointPx: 0, boneMm: 0 };
  for (const e of list) for (const k of Object.keys(out) as (keyof typeof out)[]) out[k] += e[k] / list.length;
  return out;
}

/**
 * The photo fitter on the committed renders in this browser: `PhotoFitter.fit` (perception and the
 * solver in their Workers, hands included, as the app runs it) timed per render, the first fit (models
 * fetched and compiled) apart; then the errors against each render's truth with the depth term (the
 * fit itself) and, on the page's thread, keypoints only (the same input without its depths). The focal
 * length is given as EXIF would give it. The accuracy table on 100 renders is the Node run
 * (`node scripts/fitRenders.mjs evaluate`, docs/fitting.md).
 */
export async function benchFit(): Promise<BenchSuite> {
  const modelUrl = new URL('/models/default/model.json', location.href).href;
  const fitter = new PhotoFitter(modelUrl);
  const [atlas, kinematics] = await Promise.all([loadModel(new URL(modelUrl)), Kinematics.load()]);
  const model = BodyKeypointModel.create(kinematics, atlas);
  const times = { total: [] as number[], perception: [] as number[], solve: [] as number[] };
  let first = 0;
  const withDepth: RenderErrors[] = [];
  const keypointsOnly: RenderErrors[] = [];
  const failures: string[] = [];
  // Whether the app's fit ran stage 3 (the surface from the mask): its row's label then says so.
  let withMask = false;
  try {
    // The first fit of the page fetches and compiles the models: timed alone, then every render again.
    for (const name of [FIT_RENDER_FIXTURES[0], ...FIT_RENDER_FIXTURES]) {
      const [png, scene] = await Promise.all([
        fetch(`${FIXTURES}${name}.png`).then((r) => r.blob()),
        fetch(`${FIXTURES}${name}.json`).then((r) => r.json() as Promise<RenderScene>),
      ]);
      const loaded = await loadPhoto(png);
      const photo = { ...loaded, exif: { ...loaded.exif, focalLength35mm: scene.camera.focal35mm } };
      const t0 = performance.now();
      let result: Awaited<ReturnType<PhotoFitter['fit']>>;
      try {
        result = await fitter.fit(photo);
      } catch (error) {
        failures.push(`${name}: ${String(error)}`);
        continue;
      } finally {
        loaded.bitmap.close();
      }
      const ms = performance.now() - t0;
      if (first === 0) {
        first = ms;
        continue;
      }
      times.total.push(ms);
      times.perception.push(result.milliseconds.perception);
      times.solve.push(result.milliseconds.solve);
      const truth = evaluateBody(model, scene.parameters);
      withDepth.push(errorsOf(model, scene, truth, result.fit.parameters));
      if (result.fit.energies.some((e) => (e.stage as string) === 'surface')) withMask = true;
      // Keypoints only: the same input without its depths (nor the mask, where the app passes one).
      const plainInput: BodyFitInput & { mask?: unknown } = { ...result.input, depth: undefined };
      delete plainInput.mask;
      const plain = await fitBody(model, plainInput, { terms: { depth: false, mask: false } } as BodyFitOptions);
      keypointsOnly.push(errorsOf(model, scene, truth, plain.parameters));
    }
  } finally {
    fitter.dispose();
    model.dispose();
  }
  const size = '360×480';
  const facts: BenchFact[] = [];
  for (const [label, list] of [
    [withMask ? 'E_kps2d + E_depth + E_mask (the app)' : 'E_kps2d + E_depth (the app)', withDepth],
    ['E_kps2d only', keypointsOnly],
  ] as const) {
    if (list.length === 0) continue;
    const m = meanOf(list);
    facts.push(
      { label: `${label}: PA-MPJPE, mean of ${list.length}`, value: m.paMpjpe, unit: 'mm', goal: '≤ 45 mm' },
      { label: `${label}: PA-PVE`, value: m.paPve, unit: 'mm', goal: '≤ 50 mm' },
      { label: `${label}: MPJPE (root aligned)`, value: m.mpjpe, unit: 'mm' },
      { label: `${label}: 2D keypoints`, value: m.keypointPx, unit: 'px' },
      { label: `${label}: bone lengths`, value: m.boneMm, unit: 'mm' },
    );
  }
  facts.push({ label: 'renders not fitted', value: failures.length, unit: '' });
  if (failures.length) console.error(`fit bench failures: ${failures.join('; ')}`);
  const runs = times.total.length;
  return {
    name: 'fit',
    method:
      `PhotoFitter.fit on the ${FIT_RENDER_FIXTURES.length} committed renders (${size}, tests/fixtures/fit-renders/) in its Workers, ` +
      'after a first fit that loads the models; errors against the renders’ truth (bench/fitSuite.ts).',
    rows: [
      { label: 'first fit (models fetched, compiled)', medianMs: first, runs: 1 },
      { label: `PhotoFitter.fit, ${size}`, medianMs: runs ? median(times.total) : undefined, runs },
      { label: '  perception (pose, hands)', medianMs: runs ? median(times.perception) : undefined, runs },
      { label: '  solver (stages 1–3)', medianMs: runs ? median(times.solve) : undefined, runs },
    ],
    facts,
  };
}
