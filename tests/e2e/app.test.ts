import type { Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { noWebgpuArgs, webgpuArgs } from '../support/chromium.mjs';

/** The canvas shows a picture: the floor (lit) below the horizon, the background above it. */
async function expectPicture(page: Page): Promise<void> {
  const png = await page.getByTestId('viewer-canvas').screenshot();
  const colors = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const ctx = c.getContext('2d');
    if (!ctx) throw new Error('no 2d context');
    ctx.drawImage(img, 0, 0);
    const px = (x: number, y: number) => Array.from(ctx.getImageData(x * img.width, y * img.height, 1, 1).data);
    return { top: px(0.5, 0.05), floor: px(0.5, 0.93) };
  }, png.toString('base64'));
  expect(colors.top.slice(0, 3)).toEqual([0x1d, 0x20, 0x26]);
  expect(colors.floor.slice(0, 3)).not.toEqual([0x1d, 0x20, 0x26]);
}

describe('the app as `npm start` serves it', () => {
  let server: ViteDevServer;
  let url: string;
  beforeAll(async () => {
    ({ server, url } = await startAppServer());
  });
  afterAll(async () => {
    await server?.close();
  });

  it('starts the WebGPU viewer and asks nothing of other origins', async () => {
    const browser = await launchChromium(webgpuArgs);
    try {
      const page = await browser.context.newPage();
      const foreign: string[] = [];
      const origin = new URL(url).origin;
      page.on('request', (r) => {
        const u = r.url();
        if (!u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
      });
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.goto(url);
      await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
      await expect
        .poll(() => page.getByTestId('viewer-status').textContent(), { timeout: 60_000 })
        .not.toMatch(/Starting/);
      expect(await page.getByTestId('gpu-unavailable').count()).toBe(0);
      const status = (await page.getByTestId('viewer-status').textContent()) ?? '';
      expect(status).not.toMatch(/failed|lost/i);
      expect(errors).toEqual([]);
      expect(foreign).toEqual([]);
      await expectPicture(page);
    } finally {
      await browser.close();
    }
  });

  it('recreates a lost GPU device and draws again, with a message', async () => {
    const browser = await launchChromium(webgpuArgs);
    try {
      const page = await browser.context.newPage();
      await page.goto(url);
      await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
      await page.waitForFunction(() => window.atlasDebug !== undefined);
      await page.evaluate(() => window.atlasDebug?.loseDevice());
      const notice = page.getByTestId('gpu-notice');
      await notice.waitFor({ timeout: 60_000 });
      expect(await notice.textContent()).toMatch(/lost .*recreated/);
      await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
      await expect
        .poll(() => page.getByTestId('viewer-status').textContent(), { timeout: 60_000 })
        .not.toMatch(/Starting|failed/);
    } finally {
      await browser.close();
    }
  });

  it('says in words that WebGPU is missing, and how to get it, instead of a blank canvas', async () => {
    const browser = await launchChromium(noWebgpuArgs);
    try {
      const page = await browser.context.newPage();
      await page.goto(url);
      const notice = page.getByTestId('gpu-unavailable');
      await notice.waitFor({ timeout: 60_000 });
      const text = (await notice.textContent()) ?? '';
      expect(text).toMatch(/cannot start WebGPU/);
      expect(text).toMatch(/--enable-unsafe-webgpu/);
      expect(text).toMatch(/Chrome/);
      expect(await page.getByTestId('viewer-canvas').count()).toBe(0);
    } finally {
      await browser.close();
    }
  });
});
