/**
 * Dragging a joint in the viewport (`src/ui/viewport/JointDragger.ts`), in the served app: with the
 * skeleton shown, a drag on the left elbow turns `lowerarm01.L` alone, changes only the pixels of the
 * left arm, leaves the camera where it was, shows the new angles on the pose sliders, is one undo step
 * (Ctrl+Z gives the pose and the picture back exactly) and stops at the joint's limits; a drag on empty
 * space still orbits. The same drag works on the CPU + WebGL fallback.
 */
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import type { Body } from '../../src/scene/Body';
import { noWebgpuArgs, webgpuArgs } from '../support/chromium.mjs';
import {
  type CanvasPixels,
  changedPixels,
  drawnOver,
  expectBodyDrawn,
  fetchModelJson,
  serveApp,
  settledCanvas,
  statusText,
  waitForBody,
} from './support';

const JOINT = 'lowerarm01.L';

/**
 * What the page's viewer holds: joint `name`'s angles (radians, float32 values) and where it is drawn,
 * every angle and joint position, the camera, the frames drawn.
 */
async function viewerState(page: Page, name = JOINT) {
  return page.evaluate((name) => {
    const viewer = window.atlasViewer;
    const body = viewer?.scene.children.find((c) => c.name === 'body') as Body | undefined;
    if (!viewer || !body) throw new Error('no viewer or body on the page');
    const j = body.params.names.joint.indexOf(name);
    return {
      joint: j,
      angles: Array.from(body.params.rotations.subarray(j * 3, j * 3 + 3)),
      rotations: Array.from(body.params.rotations),
      positions: Array.from(body.jointPositions),
      names: [...body.params.names.joint],
      camera: [...viewer.camera.position.toArray(), ...viewer.camera.quaternion.toArray()],
      screen: viewer.jointDragger.screenPosition(body, j),
      wrist: viewer.jointDragger.screenPosition(body, body.params.names.joint.indexOf('wrist.L')),
      frames: viewer.stats.frames,
    };
  }, name);
}

/** Presses on joint `name`, drags by (dx, dy) CSS px in a few steps, releases, and moves the pointer off the body. */
async function dragJoint(page: Page, dx: number, dy: number, name = JOINT): Promise<void> {
  const canvas = await page.getByTestId('viewer-canvas').boundingBox();
  const { screen } = await viewerState(page, name);
  if (!canvas || !screen) throw new Error('the joint is not on the screen');
  const [x, y] = [canvas.x + screen.x, canvas.y + screen.y];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx / 2, y + dy / 2, { steps: 3 });
  await page.mouse.move(x + dx, y + dy, { steps: 3 });
  await page.mouse.up();
  await page.mouse.move(canvas.x + 4, canvas.y + 4);
}

/** Where `a` and `b` differ by more than 8 in some channel, `[x, y]` pixels. */
function changedAt(a: CanvasPixels, b: CanvasPixels): [number, number][] {
  const at: [number, number][] = [];
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((k) => Math.abs(a.data[i + k] - b.data[i + k])));
    if (d > 8) at.push([(i / 4) % a.width, Math.floor(i / 4 / a.width)]);
  }
  return at;
}

/** The joint limits of `JOINT` from the served model, float32 radians. */
async function limitsOf(url: string, joint: number): Promise<{ lower: number[]; upper: number[] }> {
  const model = await fetchModelJson(url);
  const names = model.learned.jointLimits;
  if (!names) throw new Error('model.json has no joint limits');
  const read = async (tensor: string) => {
    const where = model.tensors[tensor];
    const file = new DataView(await (await fetch(new URL(`models/default/${where.file}`, url))).arrayBuffer());
    const headerLength = Number(file.getBigUint64(0, true));
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(file.buffer, 8, headerLength)));
    const start = 8 + headerLength + (header[tensor].data_offsets[0] as number);
    return [0, 1, 2].map((k) => file.getFloat32(start + (joint * 3 + k) * 4, true));
  };
  return { lower: await read(names.lower), upper: await read(names.upper) };
}

/** The middle of the skin-coloured pixels' box (lit skin: red above green above blue), x in pixels. */
function bodyMiddle(c: CanvasPixels): number {
  let [left, right] = [c.width, -1];
  for (let i = 0; i < c.data.length; i += 4) {
    const [r, g, b] = [c.data[i], c.data[i + 1], c.data[i + 2]];
    if (!(r > 90 && r > g && g > b)) continue;
    const x = (i / 4) % c.width;
    left = Math.min(left, x);
    right = Math.max(right, x);
  }
  return (left + right) / 2;
}

describe('dragging a joint in the viewport', () => {
  const app = serveApp();

  it('turns the left elbow alone, only the left arm redrawn, the camera still; one undo step; stops at the limits; empty space orbits', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      // The correctives' hand-over to onnxruntime-web first, so that nothing else changes the picture.
      await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/onnxruntime-web/);
      await expectBodyDrawn(page);
      await page.getByRole('button', { name: 'Skeleton', exact: true }).click();
      await page.getByText('Pose', { exact: true }).click();
      const before = await settledCanvas(page);
      const start = await viewerState(page);
      expect(start.angles).toEqual([0, 0, 0]);

      // Hovering the elbow marks it (a cyan ball, 0x5fe3ff); moving off it takes the mark away.
      const canvasBox = await page.getByTestId('viewer-canvas').boundingBox();
      if (!canvasBox || !start.screen) throw new Error('the elbow is not on the screen');
      await page.mouse.move(canvasBox.x + start.screen.x, canvasBox.y + start.screen.y);
      const hovered = await settledCanvas(page);
      const cyan = drawnOver(before, hovered).filter(([r, g, b]) => b > 200 && g > 180 && r < 150).length;
      // Measured 151 cyan pixels (a 7 px ball: π·7² = 154); a tenth as the bound.
      expect(cyan).toBeGreaterThan(15);
      await page.mouse.move(canvasBox.x + 4, canvasBox.y + 4);
      expect(changedPixels(before, await settledCanvas(page), 0)).toBe(0);

      await dragJoint(page, -30, -40);
      const after = await settledCanvas(page);
      const moved = await viewerState(page);
      // Measured (0.4101, −0.0312, 0.0712) rad: a bend of 23.5°; a tenth of it as the bound.
      expect(moved.angles[0]).toBeGreaterThan(0.04);
      // No other angle changed (no left/right linking for the pose), and the camera did not move.
      moved.rotations.forEach((v, i) => {
        if (Math.floor(i / 3) !== moved.joint) expect(v, `angle ${i}`).toBe(start.rotations[i]);
      });
      expect(moved.camera).toEqual(start.camera);

      // Only the left arm's pixels: the body's left is the screen's right (the camera at its front), and
      // nothing farther from the elbow than the forearm and hand reach.
      const changed = changedAt(before, after);
      const box = await page.getByTestId('viewer-canvas').boundingBox();
      const scale = before.width / (box?.width ?? before.width);
      const [elbow, wrist] = [start.screen, start.wrist];
      if (!elbow || !wrist) throw new Error('the elbow or wrist is not on the screen');
      const forearm = Math.hypot(wrist.x - elbow.x, wrist.y - elbow.y) * scale;
      let far = 0;
      for (const [x, y] of changed) far = Math.max(far, Math.hypot(x - elbow.x * scale, y - elbow.y * scale));
      const middle = bodyMiddle(before);
      // Measured 1,410 pixels changed, the farthest 79.5 px from the elbow (1.9 forearm lengths: the hand
      // beyond the wrist), the leftmost 33 px right of the body's middle (SwiftShader, 448 px wide canvas).
      expect(changed.length).toBeGreaterThan(155);
      expect(far / forearm).toBeLessThan(2.5);
      for (const [x, y] of changed) expect(x, `changed pixel at ${x},${y}`).toBeGreaterThan(middle);

      // The pose panel shows the joint dragged and its new angles.
      await expect.poll(() => page.getByLabel('joint', { exact: true }).inputValue()).toBe(String(moved.joint));
      const shown = await page.locator('.pose-joint .slider-value').allTextContents();
      expect(shown).toEqual(moved.angles.map((r) => `${((r * 180) / Math.PI).toFixed(2)} °`));

      // One drag, one undo step: Ctrl+Z gives back the angles bit for bit and the picture exactly.
      await page.keyboard.press('Control+z');
      await expect.poll(async () => (await viewerState(page)).rotations).toEqual(start.rotations);
      expect(changedPixels(before, await settledCanvas(page), 0)).toBe(0);

      // Past the limits: the hand pulled up and in past the elbow's full bend stops on the bend's upper
      // limit exactly (110°), and a second drag further on stays there; no angle ever leaves its limits.
      // Measured (1.9199, 0.0139, −0.0381) then (1.9199, 0.0102, −0.0422) rad.
      const limits = await limitsOf(app.url(), start.joint);
      await dragJoint(page, -200, -200);
      const bent = await viewerState(page);
      await dragJoint(page, -60, -60);
      const further = await viewerState(page);
      for (const angles of [bent.angles, further.angles]) {
        expect(angles[0]).toBe(limits.upper[0]);
        angles.forEach((v, k) => {
          expect(v).toBeGreaterThanOrEqual(limits.lower[k]);
          expect(v).toBeLessThanOrEqual(limits.upper[k]);
        });
      }
      expect(further.camera).toEqual(start.camera);

      // Idle: nothing is drawn while nothing changes.
      await settledCanvas(page);
      const idle = (await viewerState(page)).frames;
      await page.waitForTimeout(1500);
      expect((await viewerState(page)).frames).toBe(idle);

      // A drag on empty space still turns the camera.
      const canvas = await page.getByTestId('viewer-canvas').boundingBox();
      if (!canvas) throw new Error('no canvas');
      await page.mouse.move(canvas.x + 40, canvas.y + canvas.height / 2);
      await page.mouse.down();
      await page.mouse.move(canvas.x + 140, canvas.y + canvas.height / 2, { steps: 4 });
      await page.mouse.up();
      await expect.poll(async () => (await viewerState(page)).camera).not.toEqual(start.camera);
    });
  }, 240_000);

  it('drags a joint on the CPU + WebGL fallback too, and twists one with Shift', async () => {
    await app.withPage(noWebgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      await expectBodyDrawn(page);
      await page.getByRole('button', { name: 'Skeleton', exact: true }).click();
      const before = await settledCanvas(page);
      const start = await viewerState(page);
      await dragJoint(page, -30, -40);
      const after = await settledCanvas(page);
      const moved = await viewerState(page);
      // Measured (0.9338, −0.0259, 0.0873) rad and 474 pixels changed (the fallback's canvas is framed otherwise).
      expect(moved.angles[0]).toBeGreaterThan(0.04);
      expect(moved.camera).toEqual(start.camera);
      expect(changedPixels(before, after)).toBeGreaterThan(45);
      await page.keyboard.press('Control+z');
      await expect.poll(async () => (await viewerState(page)).rotations).toEqual(start.rotations);
      expect(changedPixels(before, await settledCanvas(page), 0)).toBe(0);

      // Shift: a drag to the right twists the left upper arm about its bone; the bone's end stays put.
      const arm = 'upperarm01.L';
      const untwisted = await viewerState(page, arm);
      await page.keyboard.down('Shift');
      await dragJoint(page, 40, 0, arm);
      await page.keyboard.up('Shift');
      const twisted = await viewerState(page, arm);
      const end = twisted.names.indexOf('upperarm02.L');
      const endMoved = Math.hypot(
        ...[0, 1, 2].map((k) => twisted.positions[end * 3 + k] - untwisted.positions[end * 3 + k]),
      );
      const turned = Math.hypot(...[0, 1, 2].map((k) => twisted.angles[k] - untwisted.angles[k]));
      // Measured: the angles moved by 0.419 (a twist of 40 px · π/300 = 0.419 rad) and the end 7.5e-9 m.
      expect(turned).toBeGreaterThan(0.04);
      expect(endMoved).toBeLessThan(1e-7);
    });
  }, 180_000);
});
