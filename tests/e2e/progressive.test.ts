import type { Page, Route } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import {
  changedPixels,
  expectBodyDrawn,
  readCanvas,
  serveApp,
  settledCanvas,
  statusText,
  waitForBody,
} from './support';

/** The files that come after the core: held back until the test lets them through. */
const LATER = ['bases.safetensors', 'learned.safetensors'];

/** Holds every {@link LATER} request until `release()`; `requested` lists the model files asked for. */
async function holdLaterFiles(page: Page) {
  let release = () => {};
  const gate = new Promise<void>((resolve) => {
    release = resolve;
  });
  const requested: string[] = [];
  await page.route('**/models/default/*', async (route: Route) => {
    const name = new URL(route.request().url()).pathname.split('/').pop() ?? '';
    requested.push(name);
    if (LATER.includes(name)) await gate;
    await route.continue();
  });
  return { release: () => release(), requested };
}

/** Waits until the status line shows the mean body (the bases held back); returns it. */
async function waitForMeanBody(page: Page): Promise<string> {
  await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
  await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/mean body|could not|failed/);
  return statusText(page);
}

describe('progressive loading: the mean body first, the bases after', () => {
  const app = serveApp();

  it('draws the mean body while the bases are held back, then brings the sliders to life', async () => {
    let held: Awaited<ReturnType<typeof holdLaterFiles>> | undefined;
    await app.withPage(
      webgpuArgs,
      async (page) => {
        if (!held) throw new Error('no route');
        expect(await waitForMeanBody(page)).toMatch(
          /the mean body, 13,524 vertices, drawn on WebGPU.*loading the surface and expression bases…/,
        );
        await expectBodyDrawn(page);
        expect(await page.getByTestId('customizer-loading').textContent()).toMatch(
          /Loading the surface and expression bases…/,
        );
        expect(await page.getByTestId('customizer').count()).toBe(0);
        // The bases were asked for (and are still held): the body came from model.json + model.safetensors.
        expect(held.requested).toEqual(expect.arrayContaining(['model.json', 'model.safetensors', ...LATER]));
        const mean = await settledCanvas(page);
        held.release();
        expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
        await page.getByTestId('customizer').waitFor({ timeout: 30_000 });
        expect(await page.getByTestId('customizer-loading').count()).toBe(0);
        const whole = await settledCanvas(page);
        // The whole body at rest is the mean body: the swap changes no pixel (measured 0; SwiftShader).
        expect(changedPixels(mean, whole)).toBe(0);
        // A surface component now moves the skin: the bases arrived and are used.
        await page.locator('[data-parameter="surface.0"]').fill('3');
        await expect
          .poll(async () => changedPixels(whole, await readCanvas(page)), { timeout: 30_000 })
          .toBeGreaterThan(200);
        await expectBodyDrawn(page);
      },
      async (page) => {
        held = await holdLaterFiles(page);
      },
    );
  });

  it('a bases file that fails after the mean body is drawn: the body stays, the status line names the file', async () => {
    await app.withPage(
      webgpuArgs,
      async (page) => {
        await expect
          .poll(() => statusText(page), { timeout: 60_000 })
          .toMatch(/^The surface and expression bases could not be loaded: /);
        const status = await statusText(page);
        expect(status).toMatch(/bases\.safetensors: \(file\): could not be read \(HTTP 404\)/);
        expect(status).toMatch(/The mean body stays/);
        expect(await page.getByTestId('viewer-status').getAttribute('role')).toBe('alert');
        expect(await page.getByTestId('customizer-loading').textContent()).toMatch(/bases\.safetensors/);
        expect(await page.getByTestId('customizer').count()).toBe(0);
        await expectBodyDrawn(page);
      },
      async (page) => {
        await page.route('**/models/default/bases.safetensors', (route) =>
          route.fulfill({ status: 404, body: 'not found' }),
        );
      },
    );
  });
});
