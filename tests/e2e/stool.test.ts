/**
 * The stool under a seated body, in the served app (WebGPU on SwiftShader): "Sitting" puts one under
 * the body (the pixels it adds lie below the seat), its checkbox takes it away again, and another
 * preset turns it off.
 */
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { changedPixels, expectBodyDrawn, serveApp, settledCanvas, statusText, waitForBody } from './support';

describe('a stool under a seated body', () => {
  const app = serveApp();

  it('comes with the sitting preset, goes with its checkbox and with another preset', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/onnxruntime-web/);
      await expectBodyDrawn(page);
      await page.getByText('Pose', { exact: true }).click();
      const checkbox = page.getByLabel('stool under a seated body');
      expect(await checkbox.isChecked()).toBe(false);
      await page.getByRole('button', { name: 'Sitting', exact: true }).click();
      expect(await checkbox.isChecked()).toBe(true);
      const withStool = await settledCanvas(page);
      await checkbox.uncheck();
      const without = await settledCanvas(page);
      // What the stool adds: below the seat, the upper half of the canvas untouched.
      let upper = 0;
      let count = 0;
      for (let i = 0; i < withStool.data.length; i += 4) {
        const d = Math.max(...[0, 1, 2].map((k) => Math.abs(withStool.data[i + k] - without.data[i + k])));
        if (d <= 8) continue;
        count++;
        const y = Math.floor(i / 4 / withStool.width) / withStool.height;
        if (y < 0.5) upper++;
      }
      // Measured 14,023 pixels, none in the upper half, the lowest at 0.87 of the height (the floor); a tenth as the bound.
      expect(count).toBeGreaterThan(1402);
      expect(upper).toBe(0);
      await checkbox.check();
      expect(changedPixels(withStool, await settledCanvas(page), 0)).toBe(0);
      await page.getByRole('button', { name: 'T-pose', exact: true }).click();
      expect(await checkbox.isChecked()).toBe(false);
    });
  }, 240_000);
});
