/**
 * The pose panel in the served app (WebGPU on SwiftShader): a preset changes the picture and the
 * sliders; a clip plays (its time runs, the picture moves) and pause stops both.
 */
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { changedPixels, expectBodyDrawn, readCanvas, serveApp, settledCanvas, waitForBody } from './support';

/** The clip time the timeline shows, seconds. */
async function clipTime(page: Page): Promise<number> {
  const text = (await page.getByTestId('clip-time').textContent()) ?? '';
  return Number(text.split('/')[0]);
}

describe('pose and motion', () => {
  const app = serveApp();

  it('a preset changes the picture; a clip plays, moving the body, and pause stops it', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      await page.getByText('Pose', { exact: true }).click();
      const rest = await settledCanvas(page);
      await page.getByRole('button', { name: 'T-pose', exact: true }).click();
      await expect
        .poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 20_000 })
        .toBeGreaterThan(0);
      const tPose = await settledCanvas(page);
      // Measured 10,899 pixels changed by the raised arms (SwiftShader, default model); 10x margin.
      expect(changedPixels(rest, tPose)).toBeGreaterThan(1089);
      // The sliders show the preset: the left upper arm's z angle is raised.
      expect(Number(await page.getByLabel('z angle', { exact: true }).inputValue())).toBeGreaterThan(40);

      await page.getByRole('button', { name: 'Play', exact: true }).click();
      await expect.poll(() => clipTime(page), { timeout: 20_000 }).toBeGreaterThan(0);
      const first = await readCanvas(page);
      await expect
        .poll(async () => changedPixels(first, await readCanvas(page)), { timeout: 20_000 })
        .toBeGreaterThan(0);
      // Measured 28,493 and 29,346 pixels from the T-pose to the walk (two runs); 10x margin on the lower.
      expect(changedPixels(tPose, await readCanvas(page))).toBeGreaterThan(2849);

      await page.getByRole('button', { name: 'Pause', exact: true }).click();
      const paused = await clipTime(page);
      const still = await settledCanvas(page);
      await page.waitForTimeout(1500);
      expect(await clipTime(page)).toBe(paused);
      // Measured: not one pixel moves once paused.
      expect(changedPixels(still, await readCanvas(page))).toBe(0);
      expect(await page.getByRole('button', { name: 'Play', exact: true }).count()).toBe(1);
    });
  });
});
