/**
 * The photo fitter end to end on renders of the body with ground truth (`tests/fixtures/fit-renders/`,
 * made by `node scripts/fitRenders.mjs render` with the app's renderer): perception in onnxruntime-web,
 * then the solver with stage 1 cut short (`FAST_SCHEDULE`), keypoints only and with the depth term.
 * Perception and the solver are deterministic here (one wasm thread, float64), so the bounds sit 1.5×
 * above the measured values (beside them): 10× would not notice a fitter that got twice as bad. Without
 * the perception models the test skips and says how to make them; under `CI` it fails instead.
 */
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import {
  evaluateRender,
  FAST_SCHEDULE,
  type FitConfiguration,
  loadFitModel,
  loadPosePipeline,
  type RenderOutcome,
  readRender,
  summarise,
} from '../../bench/fit/evaluateRenders';
import { FIT_RENDER_FIXTURES } from '../../bench/fit/fixtures';
import { truthOf } from '../../bench/fit/truth';
import type { PosePipeline } from '../../src/fit/perception/PosePipeline';
import type { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { missingModels } from './perceptionFixtures';

/**
 * Keypoints only and + depth, without the hands (this test runs the pose pipeline alone); the mask and
 * vertex-centric rows of `CONFIGURATIONS` are measured by `node scripts/fitRenders.mjs evaluate`.
 */
const ROWS: FitConfiguration[] = [
  { label: 'E_kps2d + priors', depth: false },
  { label: 'E_kps2d + E_depth + priors', depth: true },
];
const DIR = join(new URL('.', import.meta.url).pathname, '../fixtures/fit-renders');
const { missing, message } = missingModels(['pose_detection.onnx', 'pose_landmark_full.onnx']);

/**
 * Bounds on the means over the four fixtures, per configuration: 1.5× what was measured (beside each,
 * `npx vitest run --project node tests/node/fit_renders.test.ts`, which prints every render's errors).
 */
const BOUNDS: Record<string, { paMpjpe: number; paPve: number; keypointPx: number; boneMm: number }> = {
  // Measured: PA-MPJPE 35.4 mm, PA-PVE 50.8 mm, 2D 5.32 px, bone lengths 7.19 mm (35.1, 50.8, 5.31, 7.32 when first measured, before the model's rebuild of 052d8a3).
  'E_kps2d + priors': { paMpjpe: 53, paPve: 76, keypointPx: 8.0, boneMm: 11 },
  // Measured: PA-MPJPE 36.4 mm, PA-PVE 52.1 mm, 2D 5.30 px, bone lengths 6.35 mm (36.1, 51.5, 5.30, 6.49 when first measured).
  'E_kps2d + E_depth + priors': { paMpjpe: 54, paPve: 77, keypointPx: 8.0, boneMm: 9.7 },
};

describe('the photo fitter on rendered bodies (perception + solver, fast schedule)', () => {
  if (missing.length > 0) {
    if (process.env.CI) it('has its models', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }
  let model: BodyKeypointModel;
  let pipeline: PosePipeline;
  beforeAll(async () => {
    [model, pipeline] = await Promise.all([loadFitModel(), loadPosePipeline()]);
  });
  afterAll(async () => {
    await pipeline?.dispose();
    model?.dispose();
  });

  it("has the truth the evaluator computes from each render's parameters", () => {
    for (const name of FIT_RENDER_FIXTURES) {
      const { scene } = readRender(DIR, name);
      const stored = scene.truth;
      if (!stored) throw new Error(`${name}.json has no truth`);
      const now = truthOf(model, scene);
      let worst = 0;
      for (let i = 0; i < now.keypoints2d.length; i++)
        worst = Math.max(worst, Math.abs(now.keypoints2d[i] - stored.keypoints2d[i]));
      // Measured 0 (the same wasm, the same float64 arithmetic).
      expect(worst, `${name}: keypoints moved since the render was made`).toBeLessThan(1e-6);
    }
  });

  it('fits every render within its bounds', { timeout: 240_000 }, async () => {
    const all: RenderOutcome[][] = ROWS.map(() => []);
    for (const name of FIT_RENDER_FIXTURES) {
      const outcomes = await evaluateRender(model, pipeline, readRender(DIR, name), ROWS, {
        schedule: FAST_SCHEDULE,
      });
      outcomes.forEach((o, i) => {
        all[i].push(o);
      });
      console.log(`${name}: ${JSON.stringify(outcomes, (_, v) => (typeof v === 'number' ? Number(v.toFixed(2)) : v))}`);
    }
    ROWS.forEach((c, i) => {
      const s = summarise(all[i]);
      console.log(`${c.label}: ${JSON.stringify(s.means)}`);
      expect(s.failed, `${c.label}: renders not fitted`).toBe(0);
      const bound = BOUNDS[c.label];
      for (const k of ['paMpjpe', 'paPve', 'keypointPx', 'boneMm'] as const) {
        expect(s.means[k], `${c.label}: mean ${k}`).toBeLessThan(bound[k]);
      }
    });
  });
});
