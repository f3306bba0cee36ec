import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { expectBodyDrawn, expectTallerFromSlider, serveApp, statusText, waitForBody } from './support';

/** Destroys the app's GPU device through its development hook, as a driver reset would lose it. */
async function loseDevice(page: Page): Promise<void> {
  await page.waitForFunction(() => window.atlasDebug !== undefined);
  await page.evaluate(() => window.atlasDebug?.loseDevice());
}

describe('a lost GPU device', () => {
  const app = serveApp();

  it('is recreated: a message, the body drawn again, and a slider still reshapes it', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      await loseDevice(page);
      const notice = page.getByTestId('gpu-notice');
      await notice.waitFor({ timeout: 30_000 });
      expect(await notice.textContent()).toMatch(/lost \(destroyed\).*recreated/);
      await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/evaluated on WebGPU/);
      const redrawn = await expectBodyDrawn(page);
      // The customizer now drives the body on the new device.
      await expectTallerFromSlider(page, redrawn);
    });
  });

  it('where no new device can be had, says so and draws the body on the CPU + WebGL fallback', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await page.evaluate(() => {
        GPUAdapter.prototype.requestDevice = () => Promise.reject(new Error('refused by the test'));
      });
      await loseDevice(page);
      const notice = page.getByTestId('gpu-unavailable');
      await notice.waitFor({ timeout: 30_000 });
      const text = (await notice.textContent()) ?? '';
      expect(text).toMatch(/GPU device was lost \(destroyed\) and a new one could not be created/);
      expect(text).toMatch(/refused by the test/);
      expect(text).toMatch(/CPU .*WebGL/);
      await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      await expectBodyDrawn(page);
    });
  });
});
