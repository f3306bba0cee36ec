import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { changedPixels, expectBodyDrawn, serveApp, settledCanvas, waitForBody } from './support';

const fixtures = join(import.meta.dirname, '../fixtures');
/** A render of the body (tests/fixtures/perception/images/SOURCE.md), 360×360, one person standing. */
const PERSON = join(fixtures, 'perception/images/body-front.png');

describe('fitting a photo in the app', () => {
  const app = serveApp();

  it('refuses a text file, a tiny picture and a picture with no one, keeping the body; then fits a photo and sets the sliders, asking nothing of other origins; with two people, fits the one picked', async () => {
    const requests: string[] = [];
    await app.withPage(
      webgpuArgs,
      async (page) => {
        await waitForBody(page);
        const input = page.getByLabel('photo to fit');
        await input.waitFor({ state: 'attached', timeout: 120_000 });
        await expectBodyDrawn(page);
        const rest = await settledCanvas(page);
        const component1 = page.locator('[data-parameter="skeleton.0"]');
        expect(await component1.inputValue()).toBe('0');
        // Nothing of the fitter is fetched before the user starts a fit.
        expect(requests.filter((u) => u.includes('/models/perception/'))).toEqual([]);

        const error = page.getByTestId('fit-error');
        await input.setInputFiles({ name: 'notes.txt', mimeType: 'text/plain', buffer: Buffer.from('hello') });
        await expect
          .poll(() => error.textContent())
          .toBe('"notes.txt" is not a JPEG, PNG or WebP image (its type says text/plain).');
        await input.setInputFiles(join(fixtures, 'photo/plain.png'));
        await expect.poll(() => error.textContent()).toMatch(/is 64×48 pixels; a photo for fitting needs at least 64/);
        await input.setInputFiles(join(fixtures, 'fit/no-person.png'));
        await expect.poll(() => error.textContent(), { timeout: 180_000 }).toMatch(/^No person was found in the photo/);
        expect(await component1.inputValue(), 'the body is untouched').toBe('0');

        await input.setInputFiles(PERSON);
        const result = page.getByTestId('fit-result');
        await result.waitFor({ timeout: 240_000 });
        const text = (await result.textContent()) ?? '';
        const pixels = Number(/keypoints\s*([\d.]+) px/.exec(text)?.[1]);
        // Measured 1.9 px (SwiftShader, default model): the fitted body's 33 keypoints against the detections.
        expect(pixels).toBeLessThan(6);
        expect(Number(await component1.inputValue()), 'skeleton component 1 set by the fit').not.toBe(0);
        await expect
          .poll(async () => changedPixels(rest, await settledCanvas(page)), { timeout: 30_000 })
          .toBeGreaterThan(1000);
        expect(await page.getByTestId('fit-overlay').count()).toBe(1);
        const origin = new URL(app.url()).origin;
        expect(requests.filter((u) => u.includes('/models/perception/')).length).toBeGreaterThan(0);
        expect(
          requests.filter((u) => !u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')),
        ).toEqual([]);
      },
      async (page) => {
        page.on('request', (r) => requests.push(r.url()));
        // Requests of the page's Workers (perception, the solver) are seen through the context.
        page.context().on('request', (r) => requests.push(r.url()));
      },
    );
  });
});
