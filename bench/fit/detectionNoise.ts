/**
 * Perception's keypoint error per keypoint on a folder of renders (`node scripts/fitRenders.mjs noise
 * --dir=…`): for each of the 33 body keypoints, the RMS distance of its visible detections to the true
 * projections in units of the person's size S (the solver's unit: `KeypointObservations.scale`), from
 * which stage 1's per-keypoint noise is chosen (docs/fitting.md). Run it on the validation renders,
 * never on the test ones.
 */
import { readdirSync } from 'node:fs';
import { fitInput } from '../../src/fit/PhotoFitter';
import { observationsOf } from '../../src/fit/solve/fitBody';
import { loadFitModel, loadPosePipeline, readRender } from './evaluateRenders';
import { cameraOf, evaluateBody } from './truth';

/** The measured noise: `[33]` error / S per keypoint (RMS and median), and how many detections each is over. */
export interface DetectionNoise {
  /** `[33]` RMS of ‖detection − truth‖ / S over the renders where the keypoint was visible. */
  rms: number[];
  /** `[33]` their median (robust to the few renders where perception swaps left and right). */
  median: number[];
  /** `[33]` visible detections counted. */
  count: number[];
  /** Renders read. */
  renders: number;
}

/** Measures {@link DetectionNoise} over every render of `dir` (perception only, no fit). */
export async function measureDetectionNoise(dir: string, print: (line: string) => void): Promise<DetectionNoise> {
  const names = readdirSync(dir)
    .filter((f) => /^render-\d+\.json$/.test(f))
    .map((f) => f.slice(0, -5));
  if (names.length === 0) throw new Error(`no render-<seed>.json in ${dir}`);
  const model = await loadFitModel();
  const pipeline = await loadPosePipeline();
  const sum = new Float64Array(model.count);
  const all: number[][] = Array.from({ length: model.count }, () => []);
  const count = new Array<number>(model.count).fill(0);
  try {
    for (const name of names) {
      const { scene, image } = readRender(dir, name);
      const pose = await pipeline.run(image);
      const input = fitInput({ width: scene.width, height: scene.height, exif: {} }, { pose });
      const o = observationsOf(input, model.count);
      const truth = evaluateBody(model, scene.parameters);
      const t2d = new Float64Array(2 * model.count);
      cameraOf(scene).project(truth.keypoints, t2d);
      for (let k = 0; k < model.count; k++) {
        if (o.weights[k] === 0) continue;
        const d = Math.hypot(o.points[2 * k] - t2d[2 * k], o.points[2 * k + 1] - t2d[2 * k + 1]) / o.scale;
        sum[k] += d * d;
        all[k].push(d);
        count[k]++;
      }
      print(`${name}: perceived`);
    }
  } finally {
    await pipeline.dispose();
    model.dispose();
  }
  const median = all.map((d) => {
    const v = d.sort((a, b) => a - b);
    return v.length === 0
      ? Number.NaN
      : v.length % 2
        ? v[v.length >> 1]
        : 0.5 * (v[v.length / 2 - 1] + v[v.length / 2]);
  });
  return {
    rms: Array.from(sum, (s, k) => Math.sqrt(s / Math.max(1, count[k]))),
    median,
    count,
    renders: names.length,
  };
}
