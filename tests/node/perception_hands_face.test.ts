/**
 * `HandPipeline` and `FacePipeline` (onnxruntime-web's wasm EP in Node, the shipped fp16 ONNX files)
 * against MediaPipe 0.10.14's hands (`model_complexity: 1`) and face mesh (no attention) on the
 * fixture images (`tests/fixtures/perception/reference/`, `tools/perception/mediapipe_reference.py`,
 * the same networks as TFLite). Bounds are about ten times the largest differences measured over all
 * hands (4, on body-front, -side, -tilted) and faces (2, on astronaut and astronaut-tilted), which
 * are beside them; and the face found from the pose, holistic's way, against MediaPipe's holistic
 * (`model_complexity: 1`, no face refinement). Without the models the tests skip and say how to make
 * them; under `CI` they fail.
 */
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { FacePipeline } from '../../src/fit/perception/FacePipeline';
import { HandPipeline } from '../../src/fit/perception/HandPipeline';
import {
  FACE_DETECTION_MODEL,
  FACE_LANDMARK_MODEL,
  HAND_LANDMARK_MODEL,
  PALM_DETECTION_MODEL,
} from '../../src/fit/perception/modelSpecs';
import { PosePipeline } from '../../src/fit/perception/PosePipeline';
import type { Detection, NormalizedRect } from '../../src/fit/perception/types';
import {
  fixtureImage,
  loadModelFile,
  missingModels,
  poseReferences,
  type ReferenceDetection,
  type ReferenceRect,
} from './perceptionFixtures';

ort.env.wasm.numThreads = 1;

/**
 * Measured maxima. Hands: mean 0.249 px and max 0.745 px (body-tilted), z 9.1e-4, world 3.0e-3 m,
 * handedness score 5.6e-3, ROI 4.9e-4, palm box/keypoints/score 1.0e-3. Faces: mean 0.019 px, max
 * 0.056 px, z 9.3e-5, ROI 7.5e-5, detection 4.2e-5.
 */
const HAND_BOUNDS = { mean: 2.5, max: 7.5, z: 9e-3, world: 0.03, handedness: 0.056, roi: 5e-3, palm: 0.01 };
const FACE_BOUNDS = { mean: 0.2, max: 0.6, z: 1e-3, roi: 1e-3, detection: 5e-4 };
/**
 * Face from the pose, measured on the shipped models: mean ≤ 0.154 px, max ≤ 0.423 px on five images
 * (astronaut the largest), z 6.2e-4; the side view, 1.17 / 2.22 px, is a borderline (below).
 */
const HOLISTIC_FACE_BOUNDS = { mean: 1.9, max: 4.3, z: 6.2e-3 };
/**
 * The side view's eyes nearly coincide, so the face search box turns by 0.40 rad and the detector's best
 * score sits at MediaPipe's 0.5 threshold (0.5005 with the shipped fp16 models, 0.4975 with an earlier
 * conversion): either outcome is accepted, and each is checked (found: held to the bounds above; missed:
 * the best score within 0.01 of the threshold).
 */
const HOLISTIC_BORDERLINE = new Set(['body-side.png']);

function maxAbs(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

const rectValues = (r: NormalizedRect | ReferenceRect) => [r.xCenter, r.yCenter, r.width, r.height, r.rotation];
const detectionValues = (d: Detection) => [d.xmin, d.ymin, d.width, d.height, d.score, ...d.keypoints];
const referenceValues = (d: ReferenceDetection) => [...d.box, d.score, ...d.keypoints.flat()];

/** Mean and max image-pixel distance of `[N,5]` landmarks from the reference's `[N][3]`. */
function pixelDistances(got: Float32Array, want: number[][], w: number, h: number): { mean: number; max: number } {
  let sum = 0;
  let max = 0;
  want.forEach(([x, y], i) => {
    const e = Math.hypot((got[i * 5] - x) * w, (got[i * 5 + 1] - y) * h);
    sum += e;
    max = Math.max(max, e);
  });
  return { mean: sum / want.length, max };
}

const { missing, message } = missingModels([
  PALM_DETECTION_MODEL.file,
  HAND_LANDMARK_MODEL.file,
  FACE_DETECTION_MODEL.file,
  FACE_LANDMARK_MODEL.file,
]);

describe('HandPipeline and FacePipeline against MediaPipe 0.10.14', () => {
  if (missing.length > 0) {
    if (process.env.CI) it('has its models', () => expect.fail(`${message} (CI is set: a missing input fails)`));
    else it.skip(message, () => {});
    return;
  }
  let hands: HandPipeline;
  let faces: FacePipeline;
  let poses: PosePipeline;
  beforeAll(async () => {
    hands = await HandPipeline.create(ort, loadModelFile);
    faces = await FacePipeline.create(ort, loadModelFile);
    poses = await PosePipeline.create(ort, loadModelFile);
  });
  afterAll(async () => {
    await hands?.dispose();
    await faces?.dispose();
    await poses?.dispose();
  });

  const references = poseReferences();
  it('covers hands and faces', () => {
    expect(references.reduce((n, r) => n + r.hands.length, 0)).toBe(4);
    expect(references.reduce((n, r) => n + r.faces.length, 0)).toBe(2);
  });

  for (const ref of references) {
    it(`${ref.image}: the same ${ref.hands.length} hand(s), their landmarks and handedness`, async () => {
      const r = await hands.run(fixtureImage(ref.image));
      expect(r.hands.length).toBe(ref.hands.length);
      r.hands.forEach((hand, k) => {
        const want = ref.hands[k];
        expect(maxAbs(detectionValues(hand.palm), referenceValues(want.detection)), 'palm').toBeLessThan(
          HAND_BOUNDS.palm,
        );
        expect(maxAbs(rectValues(hand.roi), rectValues(want.roi)), 'ROI').toBeLessThan(HAND_BOUNDS.roi);
        const px = pixelDistances(hand.landmarks, want.landmarks, ref.width, ref.height);
        expect(px.mean, 'mean px').toBeLessThan(HAND_BOUNDS.mean);
        expect(px.max, 'max px').toBeLessThan(HAND_BOUNDS.max);
        const z = Array.from({ length: 21 }, (_, i) => hand.landmarks[i * 5 + 2]);
        expect(
          maxAbs(
            z,
            want.landmarks.map((l) => l[2]),
          ),
          'z',
        ).toBeLessThan(HAND_BOUNDS.z);
        expect(maxAbs(hand.worldLandmarks, want.worldLandmarks.flat()), 'world (m)').toBeLessThan(HAND_BOUNDS.world);
        expect(hand.handedness.label).toBe(want.handedness.label);
        expect(Math.abs(hand.handedness.score - want.handedness.score), 'handedness').toBeLessThan(
          HAND_BOUNDS.handedness,
        );
      });
    });

    it(`${ref.image}: the same ${ref.faces.length} face(s) and their 468 landmarks`, async () => {
      const r = await faces.run(fixtureImage(ref.image), { maxFaces: 2 });
      expect(r.faces.length).toBe(ref.faces.length);
      r.faces.forEach((face, k) => {
        const want = ref.faces[k];
        expect(maxAbs(detectionValues(face.detection), referenceValues(want.detection)), 'detection').toBeLessThan(
          FACE_BOUNDS.detection,
        );
        expect(maxAbs(rectValues(face.roi), rectValues(want.roi)), 'ROI').toBeLessThan(FACE_BOUNDS.roi);
        const px = pixelDistances(face.landmarks, want.landmarks, ref.width, ref.height);
        expect(px.mean, 'mean px').toBeLessThan(FACE_BOUNDS.mean);
        expect(px.max, 'max px').toBeLessThan(FACE_BOUNDS.max);
        const z = Array.from({ length: 468 }, (_, i) => face.landmarks[i * 5 + 2]);
        expect(
          maxAbs(
            z,
            want.landmarks.map((l) => l[2]),
          ),
          'z',
        ).toBeLessThan(FACE_BOUNDS.z);
      });
    });
  }

  for (const ref of references) {
    const want = ref.holistic.faceLandmarks;
    it(`${ref.image}: the face found from the pose is holistic's`, async () => {
      expect(want, 'holistic found a face on every fixture').not.toBeNull();
      if (!want) return;
      const image = fixtureImage(ref.image);
      const pose = await poses.run(image);
      const r = await faces.runFromPose(image, pose.pose.landmarks);
      if (HOLISTIC_BORDERLINE.has(ref.image) && r.faces.length === 0) {
        expect(Math.abs(r.bestScore - 0.5), 'best score near the threshold').toBeLessThan(0.01);
        return;
      }
      expect(r.faces.length).toBe(1);
      const px = pixelDistances(r.faces[0].landmarks, want, ref.width, ref.height);
      expect(px.mean, 'mean px').toBeLessThan(HOLISTIC_FACE_BOUNDS.mean);
      expect(px.max, 'max px').toBeLessThan(HOLISTIC_FACE_BOUNDS.max);
      const z = Array.from({ length: 468 }, (_, i) => r.faces[0].landmarks[i * 5 + 2]);
      expect(
        maxAbs(
          z,
          want.map((l) => l[2]),
        ),
        'z',
      ).toBeLessThan(HOLISTIC_FACE_BOUNDS.z);
    });
  }

  it('finds no hand and no face on an empty image, and stops when cancelled', async () => {
    const blank = { width: 48, height: 48, data: new Uint8Array(48 * 48 * 4).fill(128) };
    expect((await hands.run(blank)).hands).toEqual([]);
    expect((await faces.run(blank)).faces).toEqual([]);
    const signal = AbortSignal.abort();
    await expect(hands.run(blank, { signal })).rejects.toMatchObject({ code: 'cancelled' });
    await expect(faces.run(blank, { signal })).rejects.toMatchObject({ code: 'cancelled' });
  });
});
