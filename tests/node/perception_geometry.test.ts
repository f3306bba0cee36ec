/**
 * The perception pipeline's pure stages on constructed cases, each against an independent statement
 * of what MediaPipe's calculator does: anchors against the graphs' SSD options (and the detectors'
 * output sizes), decoding, weighted NMS, the rotated ROI, the crop and its inverse, heatmap refinement
 * and the landmark un-projection.
 */
import { describe, expect, it } from 'vitest';
import { cropToTensor, warpToImage } from '../../src/fit/perception/cropToTensor';
import { decodeDetections, POSE_DETECTION_DECODER, sigmoid } from '../../src/fit/perception/decodeDetections';
import {
  decodeLandmarks,
  projectLandmarks,
  projectWorldLandmarks,
  refineFromHeatmap,
  removeLandmarkLetterbox,
} from '../../src/fit/perception/landmarks';
import { personRoi } from '../../src/fit/perception/PosePipeline';
import {
  alignmentRect,
  keypointBounds,
  normalizeRadians,
  POSE_ALIGNMENT,
  padToAspect,
  pointsDetection,
  projectDetection,
  removeDetectionLetterbox,
  toPixelRect,
  transformRect,
  wholeImageRect,
} from '../../src/fit/perception/roi';
import { generateAnchors, POSE_DETECTION_ANCHORS, type SsdAnchorOptions } from '../../src/fit/perception/ssdAnchors';
import type { Detection } from '../../src/fit/perception/types';
import { intersectionOverUnion, weightedNms } from '../../src/fit/perception/weightedNms';

function detection(
  score: number,
  xmin: number,
  ymin: number,
  width: number,
  height: number,
  kp: number[] = [],
): Detection {
  return { score, xmin, ymin, width, height, keypoints: Float32Array.from(kp) };
}

describe('SSD anchors', () => {
  it("match the pose detector's 2254 outputs, two per cell of 28², 14², and six per cell of 7²", () => {
    const a = generateAnchors(POSE_DETECTION_ANCHORS);
    expect(a.length / 4).toBe(2254);
    // First: cell (0,0) of the stride-8 map; the interpolated anchor shares its centre.
    expect(Array.from(a.subarray(0, 8))).toEqual([0.5 / 28, 0.5 / 28, 1, 1, 0.5 / 28, 0.5 / 28, 1, 1].map(Math.fround));
    // Stride 16 starts after 28·28·2 anchors; x runs fastest.
    expect(Array.from(a.subarray(1568 * 4, 1568 * 4 + 2))).toEqual([0.5 / 14, 0.5 / 14].map(Math.fround));
    expect(Array.from(a.subarray(1570 * 4, 1570 * 4 + 2))).toEqual([1.5 / 14, 0.5 / 14].map(Math.fround));
    // Last: cell (6,6) of the merged stride-32 layers.
    expect(Array.from(a.subarray(-4))).toEqual([6.5 / 7, 6.5 / 7, 1, 1].map(Math.fround));
  });

  it('give the palm (192², 2016) and face (128², 896) detectors their output sizes', () => {
    const options = (size: number, strides: number[]): SsdAnchorOptions => ({
      ...POSE_DETECTION_ANCHORS,
      inputWidth: size,
      inputHeight: size,
      strides,
    });
    expect(generateAnchors(options(192, [8, 16, 16, 16])).length / 4).toBe(2016);
    expect(generateAnchors(options(128, [8, 16, 16, 16])).length / 4).toBe(896);
  });

  it('have the scales of SSD where the sizes are not fixed', () => {
    const a = generateAnchors({ ...POSE_DETECTION_ANCHORS, fixedAnchorSize: false, aspectRatios: [1, 4] });
    // Layer 0 of 5: scale 0.1484375; ratio 4 → w = s·2, h = s/2; interpolated: √(s0·s1) square.
    const s0 = 0.1484375;
    const s1 = s0 + (0.75 - s0) / 4;
    expect(a[2]).toBeCloseTo(s0, 6);
    expect(a[4 + 2]).toBeCloseTo(s0 * 2, 6);
    expect(a[4 + 3]).toBeCloseTo(s0 / 2, 6);
    expect(a[8 + 2]).toBeCloseTo(Math.sqrt(s0 * s1), 6);
    // The last layer's interpolated anchor uses scale 1 as the next one.
    expect(a[a.length - 2]).toBeCloseTo(Math.sqrt(0.75), 6);
  });
});

describe('detection decoding', () => {
  const anchors = generateAnchors(POSE_DETECTION_ANCHORS);
  const n = POSE_DETECTION_DECODER.numBoxes;

  it('offsets box and keypoints from the anchor in input pixels, and keeps only scores ≥ 0.5', () => {
    const boxes = new Float32Array(n * 12);
    const scores = new Float32Array(n).fill(-10);
    const i = 1570;
    // x, y, w, h then 4 keypoints (x, y), all in pixels of the 224² input.
    boxes.set([22.4, -11.2, 44.8, 67.2, 0, 0, 2.24, 4.48, -2.24, 0, 0, 22.4], i * 12);
    scores[i] = 2;
    scores[7] = 0; // sigmoid 0.5 is kept (MediaPipe drops only scores below the threshold)
    const out = decodeDetections(boxes, scores, anchors, POSE_DETECTION_DECODER);
    expect(out.length).toBe(2);
    const d = out[1];
    const [ax, ay] = [anchors[i * 4], anchors[i * 4 + 1]];
    expect(d.score).toBeCloseTo(sigmoid(2), 12);
    expect(d.width).toBeCloseTo(0.2, 6);
    expect(d.height).toBeCloseTo(0.3, 6);
    expect(d.xmin + d.width / 2).toBeCloseTo(ax + 0.1, 6);
    expect(d.ymin + d.height / 2).toBeCloseTo(ay - 0.05, 6);
    const want = [ax, ay, ax + 0.01, ay + 0.02, ax - 0.01, ay, ax, ay + 0.1];
    want.forEach((v, k) => {
      expect(d.keypoints[k]).toBeCloseTo(v, 6);
    });
  });

  it('drops boxes of negative size and clips scores at ±100', () => {
    const boxes = new Float32Array(n * 12);
    const scores = new Float32Array(n).fill(-1000);
    boxes[3 * 12 + 2] = -1;
    scores[3] = 5;
    scores[4] = 1000;
    const out = decodeDetections(boxes, scores, anchors, POSE_DETECTION_DECODER);
    expect(out.length).toBe(1);
    expect(out[0].score).toBe(sigmoid(100));
  });

  it('refuses arrays of the wrong length', () => {
    expect(() => decodeDetections(new Float32Array(12), new Float32Array(1), anchors, POSE_DETECTION_DECODER)).toThrow(
      /expected 2254×12 box values, 2254 scores and 2254×4 anchor values; got 12, 1 and 9016/,
    );
  });
});

describe('weighted non-maximum suppression', () => {
  it('merges boxes overlapping the best one above the threshold, weighted by score', () => {
    const a = detection(0.9, 0, 0, 1, 1, [0, 0]);
    const b = detection(0.6, 0.2, 0, 1, 1, [1, 1]); // IoU 0.8 / 1.2 = 0.667
    const c = detection(0.8, 5, 5, 1, 1, [5, 5]); // disjoint
    const d = detection(0.7, 0.75, 0, 1, 1, [2, 2]); // IoU with a: 0.25 / 1.75 = 0.143 → its own group
    expect(intersectionOverUnion(a, b)).toBeCloseTo(0.8 / 1.2, 12);
    const out = weightedNms([b, c, a, d], 0.3);
    expect(out.map((o) => o.score)).toEqual([0.9, 0.8, 0.7]);
    const w = 0.9 + 0.6;
    expect(out[0].xmin).toBeCloseTo((0.6 * 0.2) / w, 12);
    expect(out[0].width).toBeCloseTo((0.9 * 1 + 0.6 * 1.2) / w - (0.6 * 0.2) / w, 12);
    expect(out[0].keypoints[0]).toBeCloseTo(0.6 / w, 6);
    expect(out[1].xmin).toBeCloseTo(5, 12);
    expect(out[1].width).toBeCloseTo(1, 12);
    expect(out[1].keypoints[0]).toBeCloseTo(5, 6);
    expect(out[2].xmin).toBeCloseTo(0.75, 12); // d overlaps a (and b) too little to merge
  });

  it('keeps a box whose IoU equals the threshold apart', () => {
    const a = detection(0.9, 0, 0, 1, 1);
    const b = detection(0.8, 0.5, 0, 1, 1); // IoU 0.5 / 1.5 = 1/3
    expect(weightedNms([a, b], intersectionOverUnion(a, b)).length).toBe(2);
    expect(weightedNms([a, b], 0.33).length).toBe(1);
  });
});

describe('regions of interest', () => {
  it('letterboxes a wide image into a square tensor and removes the padding again', () => {
    const { rect, padding } = padToAspect(wholeImageRect(400, 200), 224, 224);
    expect(rect).toEqual({ xCenter: 200, yCenter: 100, width: 400, height: 400, rotation: 0 });
    expect(padding).toEqual({ left: 0, top: 0.25, right: 0, bottom: 0.25 });
    // A point at tensor (0.5, 0.25) is the image's top centre.
    const d = removeDetectionLetterbox(detection(1, 0.25, 0.25, 0.5, 0.5, [0.5, 0.25]), padding);
    expect([d.xmin, d.ymin, d.width, d.height, ...d.keypoints]).toEqual([0.25, 0, 0.5, 1, 0.5, 0]);
  });

  it('turns the hip→head vector upright, square in pixels on a wide image', () => {
    // Hips at (200, 150), head keypoint 60 px to the right: the body lies along +x, turned 90°.
    const d = detection(1, 0, 0, 0, 0, [200 / 400, 150 / 200, 260 / 400, 150 / 200]);
    const r = alignmentRect(d, 400, 200, POSE_ALIGNMENT);
    expect(r.rotation).toBeCloseTo(Math.PI / 2, 12);
    // Keypoints are float32: 1e-4 px.
    expect(r.width * 400).toBeCloseTo(120, 4);
    expect(r.height * 200).toBeCloseTo(120, 4);
    const up = alignmentRect(detection(1, 0, 0, 0, 0, [0.5, 0.75, 0.5, 0.45]), 400, 200, POSE_ALIGNMENT);
    expect(up.rotation).toBeCloseTo(0, 12);
    const roi = personRoi(d, 400, 200);
    expect(roi.width * 400).toBeCloseTo(150, 4);
    expect(roi.height * 200).toBeCloseTo(150, 4);
    expect([roi.xCenter, roi.yCenter]).toEqual([0.5, 0.75]);
  });

  it("projects a detection on a rotated crop back to the image, the box as its corners' bounds", () => {
    // A 100×100 px crop centred at (200, 100) of a 400×200 image, turned a quarter turn.
    const rect = { xCenter: 200, yCenter: 100, width: 100, height: 100, rotation: Math.PI / 2 };
    const d = projectDetection(detection(0.7, 0.5, 0.25, 0.5, 0.25, [1, 0.5]), rect, 400, 200);
    // Crop (u, v) → centre + R·((u − ½)·100, (v − ½)·100): (1, 0.5) → (200, 150) px.
    expect(d.keypoints[0] * 400).toBeCloseTo(200, 4);
    expect(d.keypoints[1] * 200).toBeCloseTo(150, 4);
    // Corners u 0.5..1, v 0.25..0.5: local x 0..50, y −25..0 px; turned: x = 200 − y, y = 100 + x.
    expect([d.xmin * 400, d.ymin * 200, d.width * 400, d.height * 200].map((v) => +v.toFixed(6))).toEqual([
      200, 100, 25, 50,
    ]);
    const bounds = keypointBounds(Float32Array.from([0.2, 0.9, 0.6, 0.1, 0.4, 0.5]), 0.3);
    expect([bounds.xmin, bounds.ymin, bounds.width, bounds.height].map((v) => +v.toFixed(6))).toEqual([
      0.2, 0.1, 0.4, 0.8,
    ]);
    const points = pointsDetection(Float32Array.from([0.1, 0.2, 9, 9, 9, 0.3, 0.4, 9, 9, 9]), 5, 2);
    expect(Array.from(points.keypoints)).toEqual([0.1, 0.2, 0.3, 0.4].map(Math.fround));
  });

  it('shifts along the rotated axes, squares on the long side, scales', () => {
    const r = transformRect({ xCenter: 0.5, yCenter: 0.5, width: 0.2, height: 0.1, rotation: Math.PI / 2 }, 100, 100, {
      scaleX: 2,
      scaleY: 3,
      shiftX: 0.5,
      shiftY: 0,
      squareLong: true,
    });
    // Half the width (10 px) along the rectangle's x axis, which the rotation points down the image.
    expect(r.xCenter).toBeCloseTo(0.5, 12);
    expect(r.yCenter).toBeCloseTo(0.6, 12);
    expect(r.width).toBeCloseTo(0.4, 12);
    expect(r.height).toBeCloseTo(0.6, 12);
    expect(normalizeRadians(3 * Math.PI)).toBeCloseTo(-Math.PI, 12);
    expect(normalizeRadians(-Math.PI / 2 - 2 * Math.PI)).toBeCloseTo(-Math.PI / 2, 12);
  });
});

describe('the crop and its inverse', () => {
  // A linear image: bilinear sampling reproduces it exactly (up to the 1/32-pixel grid and byte rounding).
  const W = 120;
  const H = 90;
  const value = (x: number, y: number) => x + y;
  const data = new Uint8Array(W * H * 4);
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) data.fill(value(x, y), (y * W + x) * 4, (y * W + x) * 4 + 3);
  const image = { width: W, height: H, data };

  it("samples a rotated rectangle at each tensor pixel's place in it", () => {
    const rect = { xCenter: 60, yCenter: 45, width: 40, height: 40, rotation: 0.3 };
    const { tensor, padding } = cropToTensor(image, rect, {
      width: 16,
      height: 16,
      range: [0, 255],
      border: 'zero',
      keepAspectRatio: true,
    });
    expect(padding).toEqual({ left: 0, top: 0, right: 0, bottom: 0 });
    let worst = 0;
    for (let j = 0; j < 16; j++) {
      for (let i = 0; i < 16; i++) {
        const u = (i / 16 - 0.5) * 40;
        const v = (j / 16 - 0.5) * 40;
        const x = 60 + Math.cos(0.3) * u - Math.sin(0.3) * v;
        const y = 45 + Math.sin(0.3) * u + Math.cos(0.3) * v;
        worst = Math.max(worst, Math.abs(tensor[(j * 16 + i) * 3 + 1] - value(x, y)));
      }
    }
    expect(worst).toBeLessThanOrEqual(0.5 + 2 / 32);
  });

  it('reads zeros or the edge outside the image, and maps bytes onto the range', () => {
    const rect = { xCenter: 0, yCenter: 0, width: 8, height: 8, rotation: 0 };
    const opts = { width: 8, height: 8, range: [-1, 1] as const, keepAspectRatio: true };
    const zero = cropToTensor(image, rect, { ...opts, border: 'zero' }).tensor;
    const edge = cropToTensor(image, rect, { ...opts, border: 'replicate' }).tensor;
    expect(zero[0]).toBe(-1); // pixel (-4,-4): outside, 0 → −1
    expect(edge[0]).toBe(-1); // replicated pixel (0,0) = 0 → −1
    expect(edge[(7 * 8 + 7) * 3]).toBeCloseTo((value(3, 3) * 2) / 255 - 1, 6);
    expect(() =>
      cropToTensor({ width: 2, height: 2, data: new Uint8Array(3) }, rect, { ...opts, border: 'zero' }),
    ).toThrow(/image of 2×2 needs 16 RGBA bytes, has 3/);
  });

  it('warps a crop-sized map back onto the image: 1 inside the rectangle, 0 outside', () => {
    const rect = { xCenter: 60, yCenter: 45, width: 40, height: 40, rotation: Math.PI / 6 };
    const mask = warpToImage(new Float32Array(32 * 32).fill(1), 32, 32, rect, W, H);
    const inside = (x: number, y: number) => {
      const dx = x - 60;
      const dy = y - 45;
      const u = Math.cos(rect.rotation) * dx + Math.sin(rect.rotation) * dy;
      const v = -Math.sin(rect.rotation) * dx + Math.cos(rect.rotation) * dy;
      return Math.max(Math.abs(u), Math.abs(v));
    };
    for (const [x, y] of [
      [60, 45],
      [70, 30],
      [45, 55],
    ])
      expect(mask[y * W + x]).toBe(1);
    for (const [x, y] of [
      [10, 10],
      [100, 80],
      [60, 75],
    ]) {
      expect(inside(x, y)).toBeGreaterThan(21);
      expect(mask[y * W + x]).toBe(0);
    }
  });
});

describe('landmarks', () => {
  it('decode to the crop with sigmoid visibility and presence', () => {
    const lm = decodeLandmarks(Float32Array.from([128, 64, -25.6, 0, 2]), {
      count: 1,
      valuesPerLandmark: 5,
      inputWidth: 256,
      inputHeight: 256,
    });
    expect(Array.from(lm)).toEqual([0.5, 0.25, -0.1, 0.5, sigmoid(2)].map(Math.fround));
  });

  it('move to the weighted mean of a confident heatmap window, and stay where it is not', () => {
    const h = 64;
    const w = 64;
    const heatmap = new Float32Array(h * w * 2).fill(-30);
    // Landmark 0 at cell (32, 32); a peak at (34, 33) and half of one at (30, 33), inside its 7×7 window.
    heatmap[(33 * w + 34) * 2] = 30;
    heatmap[(33 * w + 30) * 2] = 0;
    heatmap[(10 * w + 10) * 2 + 1] = -1; // landmark 1's window peaks at sigmoid(−1) < 0.5
    const lm = Float32Array.from([0.5, 0.5, 0, 0, 0, 0.16, 0.16, 0, 0, 0]);
    refineFromHeatmap(lm, heatmap, h, w, 2, { kernelSize: 7, minConfidence: 0.5 });
    expect(lm[0]).toBeCloseTo((34 + 30 * 0.5) / 1.5 / 64, 6);
    expect(lm[1]).toBeCloseTo(33 / 64, 6);
    expect([lm[5], lm[6]]).toEqual([0.16, 0.16].map(Math.fround));
  });

  it('un-project from a rotated ROI square in pixels to the image point that was cropped there', () => {
    const W = 640;
    const H = 360;
    const roi = { xCenter: 0.4, yCenter: 0.6, width: 200 / W, height: 200 / H, rotation: -0.7 };
    const px = toPixelRect(roi, W, H);
    const crop = [0.1, 0.8, 0.73, 0.2, 0.5, 0.5];
    const lm = new Float32Array(15);
    crop.forEach((c, i) => {
      lm[(i >> 1) * 5 + (i & 1)] = c;
    });
    lm[2] = 0.1;
    projectLandmarks(lm, roi);
    for (let k = 0; k < 3; k++) {
      // Where cropToTensor samples crop point (u, v): centre + R·((u − ½)w, (v − ½)h), pixels.
      const u = (crop[2 * k] - 0.5) * px.width;
      const v = (crop[2 * k + 1] - 0.5) * px.height;
      const x = px.xCenter + Math.cos(px.rotation) * u - Math.sin(px.rotation) * v;
      const y = px.yCenter + Math.sin(px.rotation) * u + Math.cos(px.rotation) * v;
      expect(lm[k * 5] * W).toBeCloseTo(x, 3);
      expect(lm[k * 5 + 1] * H).toBeCloseTo(y, 3);
    }
    expect(lm[2]).toBeCloseTo(0.1 * roi.width, 7);
  });

  it('lose the letterbox padding before the projection', () => {
    const lm = Float32Array.from([0.5, 0.25, 0.1, 1, 1]);
    removeLandmarkLetterbox(lm, { left: 0.1, top: 0.25, right: 0.1, bottom: 0.25 });
    expect(lm[0]).toBeCloseTo(0.5, 7);
    expect(lm[1]).toBeCloseTo(0, 7);
    expect(lm[2]).toBeCloseTo(0.125, 7);
  });

  it('turn world landmarks by the ROI rotation, depth unchanged', () => {
    const world = Float32Array.from([1, 0, 0.3]);
    projectWorldLandmarks(world, { xCenter: 0, yCenter: 0, width: 1, height: 1, rotation: Math.PI / 2 });
    expect(world[0]).toBeCloseTo(0, 7);
    expect(world[1]).toBeCloseTo(1, 7);
    expect(world[2]).toBeCloseTo(0.3, 7);
  });
});
