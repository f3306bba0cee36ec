/**
 * `PosePipeline` (onnxruntime-web's wasm EP in Node, the shipped fp16 ONNX files) against MediaPipe
 * 0.10.14's own Pose solution on the same images (`tests/fixtures/perception/reference/`, written by
 * `tools/perception/mediapipe_reference.py` from the same networks as TFLite). Bounds are about ten
 * times the differences measured, which are beside them. Without the models the tests skip and say
 * how to make them; under `CI` they fail instead.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { POSE_DETECTION_MODEL, POSE_LANDMARK_MODEL } from '../../src/fit/perception/modelSpecs';
import { PerceptionError } from '../../src/fit/perception/PerceptionError';
import { PerceptionModel } from '../../src/fit/perception/PerceptionModel';
import { PosePipeline, type PoseResult } from '../../src/fit/perception/PosePipeline';
import { fixtureImage, loadModelFile, missingModels, poseReferences } from './perceptionFixtures';

ort.env.wasm.numThreads = 1;

const FILES = [POSE_DETECTION_MODEL.file, POSE_LANDMARK_MODEL.file];
const { missing, message } = missingModels(FILES);

/**
 * Per image: mean and max distance (image pixels) over the landmarks MediaPipe calls visible
 * (visibility > 0.5). Measured: astronaut 0.372 / 3.80 (14 visible; the crop is mostly outside
 * the image, below it), astronaut-tilted 0.555 / 3.35 (17 visible), bodies-pair 0.250 / 1.42,
 * body-front 0.114 / 0.684, body-side 0.151 / 1.03, body-tilted 0.106 / 0.529.
 */
const PIXEL_BOUNDS: Record<string, { mean: number; max: number }> = {
  'astronaut.png': { mean: 3.7, max: 38 },
  'astronaut-tilted.png': { mean: 5.6, max: 34 },
  'bodies-pair.png': { mean: 2.5, max: 14 },
  'body-front.png': { mean: 1.2, max: 7 },
  'body-side.png': { mean: 1.5, max: 10 },
  'body-tilted.png': { mean: 1.1, max: 5.3 },
};

/** Over all images. Measured: score 6.6e-6, box 9.1e-5, keypoints 1.3e-4 (normalised). */
const DETECTION_BOUNDS = { score: 1e-4, box: 1e-3, keypoints: 1.5e-3 };
/** Measured: centre 2.9e-5, size 8.4e-5 (normalised), rotation 3.0e-5 rad. */
const ROI_BOUNDS = { place: 1e-3, rotation: 3e-4 };
/** Measured: z 3.5e-3 (normalised like x), visibility/presence 2.1e-3, world 1.3e-3 m, mask mean |Δ| 4.2e-4. */
const LANDMARK_BOUNDS = { z: 0.035, probability: 0.021, world: 0.013, maskMean: 4.2e-3 };

function maxAbs(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

describe('PosePipeline against MediaPipe 0.10.14 (pose_landmark_full, static images)', () => {
  if (missing.length > 0) {
    if (process.env.CI) it('has its models', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }
  let pipeline: PosePipeline;
  const results = new Map<string, PoseResult>();
  beforeAll(async () => {
    pipeline = await PosePipeline.create(ort, loadModelFile);
  });
  afterAll(async () => {
    await pipeline?.dispose();
  });

  for (const ref of poseReferences()) {
    describe(ref.image, () => {
      it('is the image the reference was made from', () => {
        const got = createHash('sha256')
          .update(readFileSync(new URL(`../fixtures/perception/images/${ref.image}`, import.meta.url)))
          .digest('hex');
        expect(got, 'rerun tools/perception/mediapipe_reference.py').toBe(ref.sha256);
      });

      it('finds the same people with the same boxes and keypoints', async () => {
        const image = fixtureImage(ref.image);
        const r = await pipeline.run(image);
        results.set(ref.image, r);
        expect(r.detections.length).toBe(ref.detections.length);
        r.detections.forEach((d, i) => {
          const want = ref.detections[i];
          expect(Math.abs(d.score - want.score), 'score').toBeLessThan(DETECTION_BOUNDS.score);
          expect(maxAbs([d.xmin, d.ymin, d.width, d.height], want.box), 'box').toBeLessThan(DETECTION_BOUNDS.box);
          expect(maxAbs(d.keypoints, want.keypoints.flat()), 'keypoints').toBeLessThan(DETECTION_BOUNDS.keypoints);
        });
      });

      it('gives the landmarks, world landmarks and mask MediaPipe gives', () => {
        const r = results.get(ref.image);
        expect(r, 'the detection test ran first').toBeDefined();
        if (!r) return;
        const { width: w, height: h } = ref;
        const { roi } = r.pose;
        const place = [roi.xCenter, roi.yCenter, roi.width, roi.height];
        const wantPlace = [ref.roi.xCenter, ref.roi.yCenter, ref.roi.width, ref.roi.height];
        expect(maxAbs(place, wantPlace), 'ROI centre and size').toBeLessThan(ROI_BOUNDS.place);
        expect(Math.abs(roi.rotation - ref.roi.rotation), 'ROI rotation').toBeLessThan(ROI_BOUNDS.rotation);
        const lm = r.pose.landmarks;
        let sum = 0;
        let max = 0;
        let visible = 0;
        for (let i = 0; i < 33; i++) {
          const want = ref.landmarks[i];
          if (want[3] <= 0.5) continue;
          const e = Math.hypot((lm[i * 5] - want[0]) * w, (lm[i * 5 + 1] - want[1]) * h);
          sum += e;
          max = Math.max(max, e);
          visible++;
        }
        expect(visible).toBeGreaterThan(10);
        const bound = PIXEL_BOUNDS[ref.image];
        expect(bound, `a bound for ${ref.image}`).toBeDefined();
        expect(sum / visible, 'mean pixel distance').toBeLessThan(bound.mean);
        expect(max, 'max pixel distance').toBeLessThan(bound.max);
        const column = (k: number) => Array.from({ length: 33 }, (_, i) => lm[i * 5 + k]);
        const want = (k: number) => ref.landmarks.map((l) => l[k]);
        expect(maxAbs(column(2), want(2)), 'z').toBeLessThan(LANDMARK_BOUNDS.z);
        expect(maxAbs(column(3), want(3)), 'visibility').toBeLessThan(LANDMARK_BOUNDS.probability);
        expect(maxAbs(column(4), want(4)), 'presence').toBeLessThan(LANDMARK_BOUNDS.probability);
        expect(maxAbs(r.pose.worldLandmarks, ref.worldLandmarks.flat()), 'world (m)').toBeLessThan(
          LANDMARK_BOUNDS.world,
        );
        expect(r.pose.mask.length).toBe(w * h);
        let diff = 0;
        let n = 0;
        ref.mask.forEach((row, y) => {
          row.forEach((v, x) => {
            diff += Math.abs(r.pose.mask[y * ref.maskStride * w + x * ref.maskStride] - v);
            n++;
          });
        });
        expect(diff / n, 'mask mean |difference|').toBeLessThan(LANDMARK_BOUNDS.maskMean);
      });
    });
  }

  it('takes the landmarks of the person asked for', async () => {
    const image = fixtureImage('bodies-pair.png');
    const first = results.get('bodies-pair.png') ?? (await pipeline.run(image));
    const second = await pipeline.run(image, { person: 1 });
    expect(second.person).toBe(1);
    // The second person stands right of x = 400/720 (the fixture's layout); the first left of 360/720.
    const xs = (r: PoseResult) => Array.from({ length: 33 }, (_, i) => r.pose.landmarks[i * 5]);
    expect(Math.min(...xs(second))).toBeGreaterThan(0.5);
    expect(Math.max(...xs(first))).toBeLessThan(0.5);
    await expect(pipeline.run(image, { person: 2 })).rejects.toThrow(/person 2: the detector found 2/);
  });

  it('says no person was found, with the best score, on an empty image', async () => {
    const image = { width: 64, height: 48, data: new Uint8Array(64 * 48 * 4).fill(255) };
    const error = await pipeline.run(image).catch((e: unknown) => e);
    expect(error).toBeInstanceOf(PerceptionError);
    expect((error as PerceptionError).code).toBe('no-person');
    expect((error as PerceptionError).bestScore).toBeLessThan(0.5);
    expect((error as Error).message).toMatch(/no person found: the detector's best score is 0\.\d{3}, below 0\.5/);
  });

  it('refuses an image whose bytes do not match its size', async () => {
    const error = await pipeline.run({ width: 10, height: 10, data: new Uint8Array(300) }).catch((e: unknown) => e);
    expect((error as PerceptionError).code).toBe('bad-image');
    expect((error as Error).message).toMatch(/10×10 needs 400 RGBA bytes, has 300/);
  });

  it('stops when its signal aborts, and reports its stages', async () => {
    const controller = new AbortController();
    const stages: string[] = [];
    const run = pipeline.run(fixtureImage('body-front.png'), {
      signal: controller.signal,
      onProgress: (stage) => {
        stages.push(stage);
        if (stage === 'detect') controller.abort();
      },
    });
    const error = await run.catch((e: unknown) => e);
    expect((error as PerceptionError).code).toBe('cancelled');
    expect(stages).toEqual(['detect']);
    const done: string[] = [];
    await pipeline.run(fixtureImage('body-front.png'), { onProgress: (s) => done.push(s) });
    expect(done).toEqual(['detect', 'landmarks', 'done']);
  });

  it('names the file when a model is corrupt, missing or of other shapes', async () => {
    const bytes = await loadModelFile(POSE_DETECTION_MODEL.file);
    const corrupt = await PerceptionModel.create(ort, bytes.subarray(0, 4096), POSE_DETECTION_MODEL).catch((e) => e);
    expect((corrupt as PerceptionError).code).toBe('model-corrupt');
    expect((corrupt as Error).message).toMatch(/^pose_detection\.onnx \(4096 bytes\) is not a model/);
    const wrong = await PerceptionModel.create(ort, bytes, POSE_LANDMARK_MODEL).catch((e) => e);
    expect((wrong as PerceptionError).code).toBe('model-mismatch');
    expect((wrong as Error).message).toMatch(/pose_landmark_full\.onnx: expected one float32 input \[1,256,256,3\]/);
    const absent = await PosePipeline.create(ort, async (file) => {
      throw new Error(`${file}: 404`);
    }).catch((e) => e);
    expect((absent as PerceptionError).code).toBe('model-missing');
    expect((absent as Error).message).toBe(
      'perception model pose_detection.onnx could not be read: pose_detection.onnx: 404',
    );
  });
});
