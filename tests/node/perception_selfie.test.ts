/**
 * `SelfieSegmenter` (onnxruntime-web's wasm EP in Node, the shipped fp16 ONNX file, ConvTranspose
 * fixed) against MediaPipe 0.10.14's selfie segmentation (general model) on the fixture images
 * (`tests/fixtures/perception/reference/`, the npm package's TFLite file); and the resize it ends
 * with against OpenCV's `INTER_LINEAR` convention on a constructed case. Without the model the
 * comparison skips and says how to make it; under `CI` it fails.
 */
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { SELFIE_SEGMENTATION_MODEL } from '../../src/fit/perception/modelSpecs';
import { resizeBilinear, SelfieSegmenter } from '../../src/fit/perception/SelfieSegmenter';
import { fixtureImage, loadModelFile, missingModels, poseReferences } from './perceptionFixtures';

ort.env.wasm.numThreads = 1;

/** Mean |Δ| over the subsampled mask; measured at most 6.7e-4 (body-tilted; its largest |Δ| 0.074, on the outline). */
const MEAN_BOUND = 6.7e-3;

describe('selfie segmentation', () => {
  it('resizes with pixel centres aligned and edges clamped, as cv::resize does', () => {
    // 2×1 → 4×1: centres at 0.25, 0.75, 1.25, 1.75 of the source → clamped 0, 0.25, 0.75, 1 of the way.
    expect(Array.from(resizeBilinear(Float32Array.from([0, 1]), 2, 1, 4, 1))).toEqual([0, 0.25, 0.75, 1]);
    expect(() => resizeBilinear(new Float32Array(3), 2, 2, 4, 4)).toThrow(/a 2×2 map needs 4 values, has 3/);
  });

  const { missing, message } = missingModels([SELFIE_SEGMENTATION_MODEL.file]);
  if (missing.length > 0) {
    if (process.env.CI) it('has its model', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }
  let segmenter: SelfieSegmenter;
  beforeAll(async () => {
    segmenter = await SelfieSegmenter.create(ort, loadModelFile);
  });
  afterAll(async () => {
    await segmenter?.dispose();
  });

  for (const ref of poseReferences()) {
    it(`${ref.image}: the mask MediaPipe gives, at the image's resolution`, async () => {
      const image = fixtureImage(ref.image);
      const { mask } = await segmenter.run(image);
      expect(mask.length).toBe(image.width * image.height);
      let sum = 0;
      let n = 0;
      ref.selfieMask.forEach((row, y) => {
        row.forEach((v, x) => {
          sum += Math.abs(mask[y * ref.maskStride * image.width + x * ref.maskStride] - v);
          n++;
        });
      });
      expect(n).toBe(Math.ceil(image.height / ref.maskStride) * Math.ceil(image.width / ref.maskStride));
      expect(sum / n, 'mean |difference|').toBeLessThan(MEAN_BOUND);
    });
  }
});
