import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import {
  type CanvasPixels,
  changedPixels,
  drawnOver,
  expectBodyDrawn,
  readCanvas,
  serveApp,
  settledCanvas,
  waitForBody,
} from './support';

/** Lit skin, as `pictureProblem` tells the torso: red above green above blue. */
const isSkin = ([r, g, b]: number[]) => r > 90 && r > g && g > b;
/** The overlay's blue, as it draws a bone a dragged slider shortens (towards 0x2b6de0). */
const isBlue = ([r, g, b]: number[]) => b > 150 && b - r > 60 && b - g > 30;

/** The box around the skin-coloured pixels: the body on screen, in pixels. */
function bodyBox(c: CanvasPixels) {
  let [left, top, right, bottom] = [c.width, c.height, -1, -1];
  for (let y = 0; y < c.height; y++) {
    for (let x = 0; x < c.width; x++) {
      const i = (y * c.width + x) * 4;
      if (!isSkin([c.data[i], c.data[i + 1], c.data[i + 2]])) continue;
      left = Math.min(left, x);
      right = Math.max(right, x);
      top = Math.min(top, y);
      bottom = Math.max(bottom, y);
    }
  }
  return { left, top, right, bottom };
}

/** Where `a` and `b` differ (by more than 8 in some channel, as `changedPixels` counts), `[x, y]` pixels. */
function changedAt(a: CanvasPixels, b: CanvasPixels): [number, number][] {
  const at: [number, number][] = [];
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(...[0, 1, 2].map((k) => Math.abs(a.data[i + k] - b.data[i + k])));
    if (d > 8) at.push([(i / 4) % a.width, Math.floor(i / 4 / a.width)]);
  }
  return at;
}

const openGroup = (page: Page, title: string) => page.locator('summary', { hasText: title }).click();
const slider = (page: Page, parameter: string) => page.locator(`[data-parameter="${parameter}"]`);

/** The visible sliders: each one's label and model name. */
async function visibleSliders(page: Page): Promise<{ label: string; parameter: string }[]> {
  return page.locator('[data-testid="customizer"] input[type="range"][data-parameter]:visible').evaluateAll((inputs) =>
    inputs.map((i) => ({
      label: i.getAttribute('aria-label') ?? '',
      parameter: i.getAttribute('data-parameter') ?? '',
    })),
  );
}

describe('the customizer controls on WebGPU', () => {
  const app = serveApp();

  // One page for the whole story: each app start costs tens of seconds on SwiftShader.
  it("search filters by label and model name; dragging the left lower-leg slider highlights its bones and changes only the body's lower left; Reset of its group restores the picture; arrow keys and Tab work", async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      const search = page.getByLabel('search sliders');
      await search.fill('thigh');
      const thigh = await visibleSliders(page);
      expect(thigh.length).toBeGreaterThan(0);
      for (const s of thigh) expect(`${s.label} ${s.parameter}`).toMatch(/thigh/i);
      expect(thigh.filter((s) => s.parameter.startsWith('length.')).map((s) => s.label)).toEqual([
        'Left thigh length',
        'Right thigh length',
      ]);
      expect(await page.locator('summary', { hasText: 'Arms' }).count()).toBe(0);
      await search.fill('scale.head');
      expect(await visibleSliders(page)).toEqual([{ label: 'Head size', parameter: 'scale.head' }]);
      await search.fill('no such slider');
      expect(await visibleSliders(page)).toEqual([]);
      expect(await page.getByText('No slider matches “no such slider”.').isVisible()).toBe(true);
      await search.fill('');
      expect(await page.locator('[data-testid="customizer"] summary').count()).toBeGreaterThan(11);

      // An open jaw first, so that Reset of the legs' group can be seen to leave other groups alone.
      await expectBodyDrawn(page);
      const rest = await settledCanvas(page);
      await openGroup(page, 'Head and face');
      await page.getByLabel('Jaw open', { exact: true }).fill('100');
      await expect
        .poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 30_000 })
        .toBeGreaterThan(0);
      await page.getByLabel('link left and right').uncheck();
      await openGroup(page, 'Legs and feet');
      const left = slider(page, 'length.lowerleg.L');
      await left.scrollIntoViewIfNeeded();
      const jaw = await settledCanvas(page);
      const box = await left.boundingBox();
      if (!box) throw new Error('the slider is not on the page');
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width * 0.2, box.y + box.height / 2, { steps: 4 });
      // While held, the overlay (off otherwise) draws the shortened bones blue. Measured 96 blue
      // pixels (SwiftShader, default model, 448×564 canvas); a tenth of that as the bound.
      const held = await settledCanvas(page);
      expect(drawnOver(jaw, held).filter(isBlue).length).toBeGreaterThan(9);
      await page.mouse.up();
      const after = await settledCanvas(page);
      // Released, the overlay is gone again (measured 0 blue pixels).
      expect(drawnOver(jaw, after).filter(isBlue).length).toBe(0);
      // Measured −7.3 cm for a drag from the middle to a fifth of the slider; linking off, the right stays.
      expect(Number(await left.inputValue())).toBeLessThan(-3);
      expect(await slider(page, 'length.lowerleg.R').inputValue()).toBe('0');
      const body = bodyBox(jaw);
      const changed = changedAt(jaw, after);
      // Measured 1,253 pixels changed; a tenth as the bound.
      expect(changed.length).toBeGreaterThan(125);
      // The body's left is +X, the screen's right (the camera looks at its front). Measured: the
      // highest change 0.72 of the body's height below its top (the knee), the leftmost 24.5 px right
      // of the body's middle; bounds: below 0.6, and right of the middle.
      const centre = (body.left + body.right) / 2;
      const height = body.bottom - body.top;
      for (const [x, y] of changed) {
        expect((y - body.top) / height, `changed pixel at ${x},${y}`).toBeGreaterThan(0.6);
        expect(x, `changed pixel at ${x},${y}`).toBeGreaterThan(centre);
      }

      // Linked again, the right lower leg follows the left.
      await page.getByLabel('link left and right').check();
      await left.fill('-5');
      expect(await slider(page, 'length.lowerleg.R').inputValue()).toBe('-5');
      await page.getByRole('button', { name: 'Reset legs and feet' }).click();
      // Measured: not one pixel differs from the picture with only the jaw open; the jaw stays open.
      await expect.poll(async () => changedPixels(jaw, await readCanvas(page)), { timeout: 30_000 }).toBe(0);
      expect(changedPixels(jaw, await settledCanvas(page))).toBe(0);
      expect(await left.inputValue()).toBe('0');
      expect(await slider(page, 'length.lowerleg.R').inputValue()).toBe('0');
      expect(await page.getByLabel('Jaw open', { exact: true }).inputValue()).toBe('100');

      // Keyboard: an arrow key moves a focused slider by a hundredth of its range (−7.47 … 9.95 cm in
      // the shipped model: 0.1742 cm), its twin with it; Tab moves on, and the focused slider shows the
      // focus ring.
      const range = await left.evaluate(
        (e) => Number((e as HTMLInputElement).max) - Number((e as HTMLInputElement).min),
      );
      await left.focus();
      await page.keyboard.press('ArrowRight');
      expect(Number(await left.inputValue())).toBeCloseTo(range / 100, 3);
      expect(Number(await slider(page, 'length.lowerleg.R').inputValue())).toBeCloseTo(range / 100, 3);
      await page.keyboard.press('Tab');
      const focused = await page.evaluate(() => {
        const e = document.activeElement as HTMLElement;
        return { parameter: e.dataset.parameter, outline: getComputedStyle(e).outlineStyle };
      });
      expect(focused).toEqual({ parameter: 'length.foot.L', outline: 'solid' });
    });
  });
});
