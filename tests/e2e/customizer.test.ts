import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import {
  changedPixels,
  drawnOver,
  expectBodyDrawn,
  expectLevelSwitching,
  expectTallerFromSlider,
  fetchJointLimitsDegrees,
  fetchModelJson,
  pictureProblem,
  readCanvas,
  serveApp,
  settledCanvas,
  waitForBody,
} from './support';

/** Near-white, as the skeleton overlay draws a bone of template length (0xf2f2f2). */
const isWhite = ([r, g, b]: number[]) => Math.min(r, g, b) > 200;
/** Red, as it draws a lengthened bone (towards 0xe0352b); skin and the yellow joints are neither. */
const isRed = ([r, g, b]: number[]) => r > 150 && r - g > 60 && r - b > 60;

describe('the customizer on WebGPU', () => {
  const app = serveApp();

  it('a skeletal attribute slider reshapes the body; the overlay draws bones white at rest, red when lengthened', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      const rest = await settledCanvas(page);
      await page.getByLabel('skeleton', { exact: true }).check();
      await expect
        .poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 20_000 })
        .toBeGreaterThan(0);
      const bonesAtRest = drawnOver(rest, await settledCanvas(page));
      // Measured 717 white and 0 red pixels (SwiftShader, default model); the bounds are a tenth of
      // what each colour counts where it is expected.
      expect(bonesAtRest.filter(isWhite).length).toBeGreaterThan(71);
      expect(bonesAtRest.filter(isRed).length).toBeLessThan(37);
      await expectTallerFromSlider(page, rest);
      const taller = await settledCanvas(page);
      await page.getByLabel('skeleton', { exact: true }).uncheck();
      await expect
        .poll(async () => changedPixels(taller, await readCanvas(page)), { timeout: 20_000 })
        .toBeGreaterThan(0);
      const bonesLonger = drawnOver(await settledCanvas(page), taller);
      // Measured 369 red and 0 white pixels: 15 % longer bones are drawn at 60 % of full red.
      expect(bonesLonger.filter(isRed).length).toBeGreaterThan(36);
      expect(bonesLonger.filter(isWhite).length).toBeLessThan(72);
    });
  });

  it('pose sliders span each joint limit in the served model files, lower and upper', async () => {
    const model = await fetchModelJson(app.url());
    const limits = await fetchJointLimitsDegrees(app.url(), model);
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await page.getByText('Pose', { exact: true }).click();
      // The same float32 radians, in degrees by the same formula: equal exactly (measured so).
      for (const [j, joint] of model.joints.entries()) {
        await page.getByLabel('joint', { exact: true }).selectOption({ label: joint.name });
        const expected = ['x', 'y', 'z'].map((axis, k) => ({
          axis,
          min: limits.lower[j * 3 + k],
          max: limits.upper[j * 3 + k],
        }));
        await expect
          .poll(() =>
            Promise.all(
              ['x', 'y', 'z'].map(async (axis) => {
                const slider = page.getByLabel(`${axis} angle`, { exact: true });
                return {
                  axis,
                  min: Number(await slider.getAttribute('min')),
                  max: Number(await slider.getAttribute('max')),
                };
              }),
            ),
          )
          .toEqual(expected);
      }
    });
  });

  it('expression and pose sliders change the picture; Reset brings the rest picture back', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      const rest = await settledCanvas(page);
      await page.locator('summary', { hasText: 'Head and face' }).click();
      await page.getByLabel('Jaw open', { exact: true }).fill('100');
      await expect
        .poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 20_000 })
        .toBeGreaterThan(0);
      const jaw = await settledCanvas(page);
      // Measured 552 pixels changed (SwiftShader, default model, 448×564 canvas); 10x margin.
      expect(changedPixels(rest, jaw)).toBeGreaterThan(55);
      await page.getByText('Pose', { exact: true }).click();
      await page.getByLabel('z angle', { exact: true }).fill('60');
      await expect.poll(async () => changedPixels(jaw, await readCanvas(page)), { timeout: 20_000 }).toBeGreaterThan(0);
      const arm = await settledCanvas(page);
      // Measured 5,361 pixels changed by the raised arm; 10x margin.
      expect(changedPixels(jaw, arm)).toBeGreaterThan(536);
      expect(pictureProblem(arm)).toBe('');
      await page.getByRole('button', { name: 'Reset', exact: true }).click();
      // Measured: not one pixel differs from the rest picture, at any level.
      await expect.poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 20_000 }).toBe(0);
      expect(changedPixels(rest, await settledCanvas(page))).toBe(0);
      expect(await page.getByLabel('Jaw open', { exact: true }).inputValue()).toBe('0');
    });
  });

  it("the level picker switches base, high, ultra and back; the status line gives each level's vertex count", async () => {
    const model = await fetchModelJson(app.url());
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      // Measured 1,008 (high) and 1,199 (ultra) pixels changed from base by the smoother surface (SwiftShader,
      // default model); 10x margin.
      await expectLevelSwitching(page, model, 100);
    });
  });
});
