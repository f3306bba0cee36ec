/**
 * The camera in the share link, in the served app: a link with a camera opened in a new page shows
 * the picture of the same view set by hand in another page (the auto-reframe leaves it alone), and a
 * drag on the canvas puts the camera into the page's own link.
 */
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { BodyParameters } from '../../src/model/BodyParameters';
import type { ModelMeta } from '../../src/model/modelMeta';
import { snapshotSizes } from '../../src/model/parameterSnapshot';
import { type CameraView, decodeStateToken, encodeStateToken } from '../../src/model/stateCodec';
import { webgpuArgs } from '../support/chromium.mjs';
import {
  type CanvasPixels,
  changedPixels,
  expectBodyDrawn,
  readCanvas,
  serveApp,
  settledCanvas,
  statusText,
} from './support';

const meta = JSON.parse(
  readFileSync(new URL('../../public/models/default/model.json', import.meta.url), 'utf8'),
) as ModelMeta;
const sizes = snapshotSizes(new BodyParameters(meta));

/** A view from the body's front left, above its head, closer than the framing's (float32 values). */
const VIEW: CameraView = { position: [-1.25, 1.75, 1.5], target: [0, 1.125, 0] };

/** Waits for the whole body with the correctives' MLP on, so that both pages draw the same mesh. */
async function waitForWholeBody(page: Page): Promise<void> {
  await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
  await expect.poll(() => statusText(page), { timeout: 90_000 }).toMatch(/correctives' MLP on/);
}

const hashOf = (page: Page) => page.evaluate(() => location.hash);

describe('the camera in the share link', () => {
  const app = serveApp();

  it('a link with a camera shows the view set by hand; a drag writes the camera into the link', async () => {
    let made: { hash: string; picture: CanvasPixels } | undefined;
    await app.withPage(webgpuArgs, async (page) => {
      await waitForWholeBody(page);
      await expectBodyDrawn(page);
      const group = page.locator('details', { has: page.locator('summary', { hasText: 'Whole body' }) }).first();
      if (!(await group.evaluate((d) => (d as HTMLDetailsElement).open)))
        await group.locator('summary').first().click();
      await page.locator('[data-parameter="scale.body"]').fill(String(100 * 2 ** 0.2));
      await expect.poll(() => hashOf(page), { timeout: 10_000 }).toMatch(/^#s=1\./);
      // The view set by hand (the viewer's own call, as the photo fitter's view uses it).
      await page.evaluate((v) => {
        const three = window.atlasViewer?.camera.position.constructor as new (
          x: number,
          y: number,
          z: number,
        ) => {
          x: number;
        };
        window.atlasViewer?.viewFrom(
          new three(...v.position) as never,
          new three(...v.target) as never,
          window.atlasViewer.camera.fov,
        );
      }, VIEW);
      const picture = await settledCanvas(page);
      made = { hash: await hashOf(page), picture };

      // A drag: once the pointer lets go, the link holds the camera (version 2).
      const box = await page.getByTestId('viewer-canvas').boundingBox();
      if (!box) throw new Error('no canvas');
      const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
      await page.mouse.move(x, y);
      await page.mouse.down();
      await page.mouse.move(x + 160, y + 40, { steps: 10 });
      await page.mouse.up();
      await expect.poll(() => hashOf(page), { timeout: 10_000 }).toMatch(/^#s=2\./);
      const linked = decodeStateToken((await hashOf(page)).slice(3), sizes);
      expect(linked.camera?.target).toEqual(VIEW.target); // a drag orbits about the target
      expect(linked.camera?.position).not.toEqual(VIEW.position);
    });
    if (!made) throw new Error('the first page made no picture');
    const { hash, picture } = made;
    // The first page's link with the view added.
    const link = encodeStateToken({ ...decodeStateToken(hash.slice(3), sizes), camera: VIEW });
    expect(link.startsWith('2.')).toBe(true);
    await app.withPage(webgpuArgs, async (page) => {
      await page.goto('about:blank');
      await page.goto(`${app.url()}#s=${link}`);
      await waitForWholeBody(page);
      await expect
        .poll(async () => changedPixels(picture, await readCanvas(page)), { timeout: 30_000 })
        // Measured 0 of 252,672 pixels (SwiftShader): a few allowed for another GPU's rasterisation.
        .toBeLessThan(25);
      const opened = await settledCanvas(page);
      console.log(
        `link with a camera vs the view set by hand: ${changedPixels(picture, opened)} pixels differ by more than 8 levels, ${changedPixels(picture, opened, 0)} at all (of ${picture.width * picture.height})`,
      );
      // The framing did not move it: the viewer's camera is the link's.
      const view = await page.evaluate(() => window.atlasViewer?.cameraView());
      const coordinates = [...(view?.position ?? []), ...(view?.target ?? [])];
      const wanted = [...VIEW.position, ...VIEW.target];
      expect(coordinates.length).toBe(6);
      // The orbit controls recompute the position from spherical coordinates: measured 7e-16 m off.
      coordinates.forEach((v, i) => {
        expect(Math.abs(v - wanted[i])).toBeLessThan(1e-9);
      });
      expect(await hashOf(page)).toBe(`#s=${link}`);
    });
  });
});
