import type { Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { noWebgpuArgs, webgpuArgs } from '../support/chromium.mjs';

const BACKGROUND = [0x1d, 0x20, 0x26];

/** The viewer canvas's pixels, from a screenshot: `px(x, y)` at fractions of its size gives RGB. */
interface CanvasPixels {
  /** RGB at fractions (x, y) of the canvas size. */
  px(x: number, y: number): number[];
  /** Highest row (fraction of the height) with anything but background in the middle fifth. */
  topOfBody(): number;
  /** Near-white pixels in the box [x0,x1]×[y0,y1] (fractions). */
  countWhite(x0: number, x1: number, y0: number, y1: number): number;
}

async function readCanvas(page: Page): Promise<CanvasPixels> {
  const png = await page.getByTestId('viewer-canvas').screenshot();
  const { width, height, data } = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = new OffscreenCanvas(img.width, img.height);
    const ctx = c.getContext('2d');
    if (!ctx) throw new Error('no 2d context');
    ctx.drawImage(img, 0, 0);
    return {
      width: img.width,
      height: img.height,
      data: Array.from(ctx.getImageData(0, 0, img.width, img.height).data),
    };
  }, png.toString('base64'));
  const at = (x: number, y: number) => {
    const i = (y * width + x) * 4;
    return [data[i], data[i + 1], data[i + 2]];
  };
  const isBackground = (c: number[]) => c.every((v, k) => Math.abs(v - BACKGROUND[k]) <= 2);
  return {
    px: (x, y) => at(Math.floor(x * (width - 1)), Math.floor(y * (height - 1))),
    topOfBody: () => {
      for (let y = 0; y < height; y++) {
        for (let x = Math.floor(width * 0.4); x < width * 0.6; x++) if (!isBackground(at(x, y))) return y / height;
      }
      return 1;
    },
    countWhite: (x0, x1, y0, y1) => {
      let n = 0;
      for (let y = Math.floor(y0 * height); y < y1 * height; y++) {
        for (let x = Math.floor(x0 * width); x < x1 * width; x++) if (Math.min(...at(x, y)) > 200) n++;
      }
      return n;
    },
  };
}

/** The canvas shows the scene: background above the body, the floor below it, skin in the middle. */
async function expectPicture(page: Page): Promise<void> {
  const canvas = await readCanvas(page);
  expect(canvas.px(0.5, 0.02)).toEqual(BACKGROUND);
  expect(canvas.px(0.5, 0.97)).not.toEqual(BACKGROUND);
  // The torso: skin-coloured (red above green above blue), lit.
  const [r, g, b] = canvas.px(0.5, 0.45);
  expect(r).toBeGreaterThan(90);
  expect(r).toBeGreaterThan(g);
  expect(g).toBeGreaterThan(b);
}

/** Waits until the viewer's status line says the body is loaded; returns it. */
async function waitForBody(page: Page): Promise<string> {
  await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
  await expect
    .poll(() => page.getByTestId('viewer-status').textContent(), { timeout: 60_000 })
    .toMatch(/loaded|failed/);
  return (await page.getByTestId('viewer-status').textContent()) ?? '';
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
      const status = await waitForBody(page);
      expect(await page.getByTestId('gpu-unavailable').count()).toBe(0);
      expect(status).toMatch(/evaluated on WebGPU/);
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

  it('customizer sliders reshape the body on the next frame; the skeleton overlay shows', async () => {
    const browser = await launchChromium(webgpuArgs);
    try {
      const page = await browser.context.newPage();
      await page.goto(url);
      await waitForBody(page);
      await page.waitForTimeout(500);
      // The skeleton is drawn over the torso: near-white bones while no attribute changed them.
      const torso = [0.4, 0.6, 0.3, 0.6] as const;
      expect((await readCanvas(page)).countWhite(...torso)).toBeLessThan(5);
      await page.getByLabel('skeleton', { exact: true }).check();
      await expect
        .poll(async () => (await readCanvas(page)).countWhite(...torso), { timeout: 20_000 })
        .toBeGreaterThan(30);
      const before = (await readCanvas(page)).topOfBody();
      await page.getByText('Skeletal attributes').click();
      await page.getByLabel('scale.body', { exact: true }).fill('0.2');
      // A taller body (2^0.2), whose bones the overlay now draws red (15 % longer), not white.
      await expect
        .poll(async () => (await readCanvas(page)).topOfBody(), { timeout: 20_000 })
        .toBeLessThan(before - 0.03);
      const after = await readCanvas(page);
      expect(after.countWhite(...torso)).toBeLessThan(5);
    } finally {
      await browser.close();
    }
  });

  it('without WebGPU, says so in words and draws the body on the CPU + WebGL fallback', async () => {
    const browser = await launchChromium(noWebgpuArgs);
    try {
      const page = await browser.context.newPage();
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await page.goto(url);
      const notice = page.getByTestId('gpu-unavailable');
      await notice.waitFor({ timeout: 60_000 });
      const text = (await notice.textContent()) ?? '';
      expect(text).toMatch(/cannot start WebGPU/);
      expect(text).toMatch(/--enable-unsafe-webgpu/);
      expect(text).toMatch(/Chrome/);
      expect(text).toMatch(/CPU .*WebGL/);
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      expect(errors).toEqual([]);
      await page.waitForTimeout(500);
      await expectPicture(page);
    } finally {
      await browser.close();
    }
  });
});
