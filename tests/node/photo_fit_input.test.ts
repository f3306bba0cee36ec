import { describe, expect, it } from 'vitest';
import {
  faceMeshPixels,
  fitInput,
  MIN_EYE_SPAN_PIXELS,
  MIN_PERSON_PIXELS,
  PhotoFitError,
} from '../../src/fit/PhotoFitter';
import type { PerceptionResult } from '../../src/fit/perception/protocol';

const W = 400;
const H = 600;

/** A perception result whose 33 pose landmarks are `points` (normalised x, y; visibility `vis`), with `hands`. */
function perceived(points: [number, number][], vis: number[], hands: [number, number][][] = []): PerceptionResult {
  const landmarks = new Float32Array(33 * 5);
  points.forEach(([x, y], i) => {
    landmarks.set([x, y, 0.01 * i, vis[i], 1], 5 * i);
  });
  const handLandmarks = hands.map((pts) => {
    const l = new Float32Array(21 * 5);
    pts.forEach(([x, y], i) => {
      l.set([x, y, 0, 0, 0], 5 * i);
    });
    return l;
  });
  return {
    pose: {
      detections: [],
      person: 0,
      pose: {
        landmarks,
        auxiliary: new Float32Array(10),
        worldLandmarks: new Float32Array(99),
        mask: new Float32Array(0),
        presence: 1,
        roi: { xCenter: 0.5, yCenter: 0.5, width: 1, height: 1, rotation: 0 },
        timings: { preprocess: 0, inference: 0, decode: 0, mask: 0 },
      },
      timings: {},
    },
    hands: {
      palms: [],
      hands: handLandmarks.map((landmarks) => ({
        landmarks,
        worldLandmarks: new Float32Array(63),
        presence: 1,
        handedness: { label: 'Left' as const, score: 1 },
        palm: { score: 1, xmin: 0, ymin: 0, width: 0, height: 0, keypoints: new Float32Array(14) },
        roi: { xCenter: 0, yCenter: 0, width: 0, height: 0, rotation: 0 },
      })),
      timings: {},
    },
  };
}

/** A standing person from y = 0.1 to 0.9 of the photo; left wrist (15) at (0.7, 0.5), right (16) at (0.3, 0.5). */
function standing(): [number, number][] {
  return Array.from({ length: 33 }, (_, i): [number, number] => {
    if (i === 15) return [0.7, 0.5];
    if (i === 16) return [0.3, 0.5];
    return [0.5, 0.1 + (0.8 * i) / 32];
  });
}

/** A 21-point hand whose wrist (point 0) is at (x, y) and which spans ~0.06 of the photo. */
function hand(x: number, y: number): [number, number][] {
  return Array.from({ length: 21 }, (_, i): [number, number] => [x + 0.003 * i, y + 0.003 * i]);
}

describe('fitInput: perception to the solver', () => {
  it('gives pixels, visibility and relative depth, and the EXIF focal length', () => {
    const vis = new Array(33).fill(0.9);
    const input = fitInput({ width: W, height: H, exif: { focalLength35mm: 28 } }, perceived(standing(), vis));
    expect(input.imageWidth).toBe(W);
    expect(input.focalLength35mm).toBe(28);
    expect(input.keypoints[2 * 15]).toBeCloseTo(0.7 * W, 3);
    expect(input.keypoints[2 * 15 + 1]).toBeCloseTo(0.5 * H, 3);
    expect(input.depth?.[10]).toBeCloseTo(0.1 * W, 3);
    expect(input.visibility[3]).toBeCloseTo(0.9, 6);
  });

  it("keeps a hand only at one of the person's wrists, on that side, and leaves out a stranger's", () => {
    const vis = new Array(33).fill(0.9);
    const near = hand(0.701, 0.502);
    const stranger = hand(0.05, 0.05);
    const input = fitInput({ width: W, height: H, exif: {} }, perceived(standing(), vis, [stranger, near]));
    expect(input.leftHand?.keypoints[0]).toBeCloseTo(0.701 * W, 3);
    expect(input.rightHand).toBeUndefined();
  });

  it('refuses a person whose visible landmarks span fewer than MIN_PERSON_PIXELS of height', () => {
    const small = standing().map(([x, y]): [number, number] => [x, 0.5 + (y - 0.5) * 0.1]);
    const vis = new Array(33).fill(0.9);
    const run = () => fitInput({ width: W, height: H, exif: {} }, perceived(small, vis));
    expect(run).toThrow(PhotoFitError);
    expect(run).toThrow(`at least ${MIN_PERSON_PIXELS} are needed`);
  });
});

describe('faceMeshPixels: the face mesh for the expressions', () => {
  /** A perception result with a face mesh whose outer eye corners (33, 263) are `span` pixels apart. */
  function withFace(span: number): PerceptionResult {
    const result = perceived(standing(), new Array(33).fill(0.9));
    const landmarks = new Float32Array(468 * 5).fill(0.5);
    landmarks[5 * 33] = 0.5 - span / 2 / W;
    landmarks[5 * 263] = 0.5 + span / 2 / W;
    const box = { score: 1, xmin: 0, ymin: 0, width: 0, height: 0, keypoints: new Float32Array(12) };
    const roi = { xCenter: 0, yCenter: 0, width: 0, height: 0, rotation: 0 };
    return {
      ...result,
      face: { detections: [], faces: [{ detection: box, roi, presence: 1, landmarks }], timings: {}, bestScore: 1 },
    };
  }

  it(`gives [468,2] pixels when the eyes are ${MIN_EYE_SPAN_PIXELS} px apart or more, nothing below`, () => {
    const big = faceMeshPixels(withFace(MIN_EYE_SPAN_PIXELS + 1), W, H);
    expect(big?.length).toBe(936);
    expect(big?.[2 * 263] ?? 0).toBeCloseTo(0.5 * W + (MIN_EYE_SPAN_PIXELS + 1) / 2, 3);
    expect(faceMeshPixels(withFace(MIN_EYE_SPAN_PIXELS - 1), W, H)).toBeUndefined();
    expect(faceMeshPixels(perceived(standing(), new Array(33).fill(0.9)), W, H)).toBeUndefined();
  });
});
