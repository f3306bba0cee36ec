/**
 * The perception Worker for real in Chromium: `PerceptionClient` starts `perception.worker.ts` (vite's
 * module Worker), which loads onnxruntime-web from this origin's `/ort/` and the models from
 * `/models/perception/`, and returns the pose of a fixture image (an `ImageBitmap`, transferred)
 * that agrees with MediaPipe's as in Node (perception_pose.test.ts). Without the models it skips,
 * saying so: the node tests are the ones that fail under CI for a missing model.
 */
import { describe, expect, it } from 'vitest';
import { PerceptionClient } from '../../src/fit/perception/PerceptionClient';
import { PerceptionError } from '../../src/fit/perception/PerceptionError';
import reference from '../fixtures/perception/reference/body-front.json';
import tiltedReference from '../fixtures/perception/reference/body-tilted.json';

const IMAGE = new URL('/tests/fixtures/perception/images/body-front.png', location.href);
const TILTED = new URL('/tests/fixtures/perception/images/body-tilted.png', location.href);

describe('perception Worker in Chromium', () => {
  it('returns the pose MediaPipe finds, and errors the page can word', async (ctx) => {
    const probe = await fetch(new URL('/models/perception/pose_landmark_full.onnx', location.href), { method: 'HEAD' });
    if (!probe.ok) {
      ctx.skip(`perception models missing from public/models/perception/ (HTTP ${probe.status})`);
      return;
    }
    const client = new PerceptionClient();
    try {
      const bitmap = await createImageBitmap(await (await fetch(IMAGE)).blob());
      const stages: string[] = [];
      const r = (await client.perceive(bitmap, { onProgress: (s) => stages.push(s) })).pose;
      expect(stages).toEqual(['load', 'detect', 'landmarks', 'done']);
      expect(bitmap.width, 'the bitmap was transferred').toBe(0);
      let worst = 0;
      for (let i = 0; i < 33; i++) {
        const [x, y] = reference.landmarks[i];
        worst = Math.max(
          worst,
          Math.hypot((r.pose.landmarks[i * 5] - x) * 360, (r.pose.landmarks[i * 5 + 1] - y) * 360),
        );
      }
      // Same bound as in Node (measured there: 0.684 px; the same TypeScript and wasm kernels run here).
      expect(worst).toBeLessThan(7);
      expect(r.pose.mask.length).toBe(360 * 360);
      // The tilted body's one hand, through the same Worker (hand models loaded on this first request).
      const tilted = await createImageBitmap(await (await fetch(TILTED)).blob());
      const withHands = await client.perceive(tilted, { hands: true });
      expect(withHands.hands?.hands.length).toBe(tiltedReference.hands.length);
      const blank = new ImageData(new Uint8ClampedArray(40 * 30 * 4).fill(255), 40, 30);
      const e = await client.perceive(blank).catch((x: unknown) => x);
      expect(e).toBeInstanceOf(PerceptionError);
      expect((e as PerceptionError).code).toBe('no-person');
    } finally {
      client.dispose();
    }
  });
});
