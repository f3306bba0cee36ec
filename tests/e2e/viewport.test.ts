/**
 * The viewport in the served app: a progress bar with byte counts while the model downloads, render
 * on demand (an idle page draws nothing, a slider draws), the camera kept above the floor, the
 * wireframe toggle.
 */
import type { Page, Route } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { changedPixels, expectBodyDrawn, readCanvas, serveApp, settledCanvas, statusText } from './support';

/** Frames the page's viewer has drawn (its development hook). */
const framesDrawn = (page: Page) => page.evaluate(() => window.atlasViewer?.stats.frames ?? -1);

/** Holds `model.safetensors` for 1 s and the bases until `release()`, so the progress bar can be read. */
async function slowModel(page: Page) {
  let release = () => {};
  const gate = new Promise<void>((resolve) => {
    release = resolve;
  });
  await page.route('**/models/default/*', async (route: Route) => {
    const name = new URL(route.request().url()).pathname.split('/').pop() ?? '';
    if (name === 'model.safetensors') await new Promise((r) => setTimeout(r, 1000));
    if (name === 'bases.safetensors') await gate;
    await route.continue();
  });
  return { release: () => release() };
}

describe('the viewport', () => {
  const app = serveApp();

  it('shows the download in bytes, draws only on demand, stays above the floor, toggles the wireframe', async () => {
    let held: Awaited<ReturnType<typeof slowModel>> | undefined;
    await app.withPage(
      webgpuArgs,
      async (page) => {
        if (!held) throw new Error('no route');
        // model.json says model.safetensors is 1,486,684 bytes: 1.5 MB.
        await expect
          .poll(() => page.getByTestId('loading-progress').textContent(), { timeout: 60_000 })
          .toMatch(/Downloading the body model: \d+\.\d MB of 1\.5 MB/);
        // The mean body is drawn; the bases' bar (bases and learned parts, 16.9 MB) waits in the corner.
        await expect
          .poll(() => page.getByTestId('loading-progress').textContent(), { timeout: 60_000 })
          .toMatch(/Loading the surface and expression bases: \d+\.\d MB of 16\.9 MB/);
        held.release();
        await expect.poll(() => statusText(page), { timeout: 90_000 }).toMatch(/correctives' MLP on/);
        expect(await page.getByTestId('loading-progress').count()).toBe(0);
        await expectBodyDrawn(page);

        // Idle: once the last changes have been drawn (onnxruntime-web's first correctives arrive after
        // the status line names it, and draw one frame), two seconds draw no frame.
        await settledCanvas(page);
        let idle = await framesDrawn(page);
        // Settled means 2 s in a row without a frame: a late asynchronous change (the first correctives
        // from onnxruntime-web, a camera glide's end) may still draw once after a quiet second.
        for (let waited = 0, quiet = 0; waited < 30 && quiet < 2; waited++) {
          await page.waitForTimeout(1000);
          const now = await framesDrawn(page);
          quiet = now === idle ? quiet + 1 : 0;
          idle = now;
        }
        expect(idle).toBeGreaterThan(0);
        await page.waitForTimeout(2000);
        expect(await framesDrawn(page)).toBe(idle);

        // A slider draws.
        const rest = await readCanvas(page);
        await page.locator('summary', { hasText: 'Legs and feet' }).click();
        // 9 cm (the slider reads centimetres; left and right linked, as by default).
        await page.locator('[data-parameter="length.lowerleg.L"]').fill('9');
        await expect.poll(() => framesDrawn(page), { timeout: 30_000 }).toBeGreaterThan(idle);
        await expect
          .poll(async () => changedPixels(rest, await readCanvas(page)), { timeout: 30_000 })
          .toBeGreaterThan(100);

        // Dragging down and up as far as the page goes, and zooming out: never under the floor
        // (CAMERA_MIN_HEIGHT, 0.05 m).
        const box = await page.getByTestId('viewer-canvas').boundingBox();
        if (!box) throw new Error('no canvas');
        const lowest: number[] = [];
        for (const dy of [-box.height * 0.9, box.height * 0.9]) {
          await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
          await page.mouse.down();
          await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2 + dy, { steps: 8 });
          await page.mouse.up();
          await page.mouse.wheel(0, 2000);
          await page.waitForTimeout(800);
          lowest.push(await page.evaluate(() => window.atlasViewer?.camera.position.y ?? Number.NaN));
        }
        for (const y of lowest) expect(y).toBeGreaterThanOrEqual(0.05 - 1e-6);
        // One of the two drags went down as far as the clamp allows.
        expect(Math.min(...lowest)).toBeLessThan(0.2);

        // The wireframe changes the picture, and switching it off brings the same picture back.
        await page.getByRole('button', { name: 'Frame', exact: true }).click();
        const solid = await settledCanvas(page);
        await page.getByRole('button', { name: 'Wireframe' }).click();
        expect(await page.getByRole('button', { name: 'Wireframe' }).getAttribute('aria-pressed')).toBe('true');
        await expect
          .poll(async () => changedPixels(solid, await readCanvas(page)), { timeout: 30_000 })
          .toBeGreaterThan(2000);
        await page.getByRole('button', { name: 'Wireframe' }).click();
        await expect.poll(async () => changedPixels(solid, await readCanvas(page)), { timeout: 30_000 }).toBe(0);
      },
      async (page) => {
        held = await slowModel(page);
      },
    );
  }, 240_000);
});
