/**
 * Undo/redo, the share link and JSON save/load in the served app: every step's link (which holds every
 * parameter's float32 bits) and picture come back exactly; a link opens the same body in a new page; a
 * saved file loads back after a reset; a bad file is refused by name and changes nothing.
 */
import { readFile } from 'node:fs/promises';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import {
  type CanvasPixels,
  changedPixels,
  expectBodyDrawn,
  readCanvas,
  serveApp,
  settledCanvas,
  waitForBody,
} from './support';

/** The page's hash once the debounced link update has settled on `expected`. */
async function expectHash(page: Page, expected: string): Promise<void> {
  await expect.poll(() => page.evaluate(() => location.hash), { timeout: 10_000 }).toBe(expected);
}

/** Waits until the canvas shows exactly `picture` again (not one pixel off). */
async function expectPicture(page: Page, picture: CanvasPixels): Promise<void> {
  await expect.poll(async () => changedPixels(picture, await readCanvas(page), 0), { timeout: 30_000 }).toBe(0);
}

/** The slider values of `scale.body` and `jawOpen` as the customizer shows them. */
async function sliders(page: Page): Promise<string[]> {
  return Promise.all(['scale.body', 'jawOpen'].map((label) => page.getByLabel(label, { exact: true }).inputValue()));
}

describe('history and sharing', () => {
  const app = serveApp();

  // What the first test made, for the second to open: its link and the picture it showed.
  let made: { hash: string; picture: CanvasPixels } | null = null;

  it('undo/redo restore links and pictures exactly; JSON saves, loads after a reset, and refuses a bad file', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      const rest = await settledCanvas(page);
      expect(await page.evaluate(() => location.hash)).toBe('');

      await page.getByText('Skeletal attributes').click();
      await page.getByLabel('scale.body', { exact: true }).fill('0.2');
      await expect.poll(() => page.evaluate(() => location.hash)).toMatch(/^#s=1\.[\w-]+$/);
      const taller = await settledCanvas(page);
      const tallerHash = await page.evaluate(() => location.hash);
      await page.getByText('Expressions (').click();
      await page.getByLabel('jawOpen', { exact: true }).fill('1');
      await expect.poll(() => page.evaluate(() => location.hash)).not.toBe(tallerHash);
      const open = await settledCanvas(page);
      const openHash = await page.evaluate(() => location.hash);
      // Measured 29,491 pixels changed by the 2^0.2 scale and 745 by the open jaw (SwiftShader); 10x margin.
      expect(changedPixels(rest, taller)).toBeGreaterThan(2949);
      expect(changedPixels(taller, open)).toBeGreaterThan(74);

      // The focus is on the jawOpen slider: a range input, where Ctrl+Z is the body's.
      await page.keyboard.press('Control+z');
      await expectHash(page, tallerHash);
      await expectPicture(page, taller);
      expect(await sliders(page)).toEqual(['0.2', '0']);
      await page.getByRole('button', { name: 'Undo' }).click();
      await expectHash(page, '');
      await expectPicture(page, rest);
      expect(await sliders(page)).toEqual(['0', '0']);
      expect(await page.getByRole('button', { name: 'Undo' }).isDisabled()).toBe(true);
      // The link holds every parameter's bits: the same link is the same parameters.
      await page.keyboard.press('Control+Shift+z');
      await expectHash(page, tallerHash);
      await page.keyboard.press('Control+y');
      await expectHash(page, openHash);
      await expectPicture(page, open);
      expect(await sliders(page)).toEqual(['0.2', '1']);

      // In a text field Ctrl+Z is the field's own.
      await page.evaluate(() => {
        const field = document.createElement('input');
        field.type = 'text';
        field.setAttribute('aria-label', 'scratch text');
        document.body.append(field);
      });
      await page.getByLabel('scratch text').press('Control+z');
      await page.waitForTimeout(500);
      expect(await page.evaluate(() => location.hash)).toBe(openHash);

      const [download] = await Promise.all([
        page.waitForEvent('download'),
        page.getByRole('button', { name: 'Save JSON' }).click(),
      ]);
      const path = await download.path();
      const saved = JSON.parse(await readFile(path, 'utf8'));
      expect(saved).toMatchObject({ format: 'atlas-web-body', version: 1, model: 'default', level: 'base' });
      expect(saved.attributes['scale.body']).toBe(Math.fround(0.2));
      expect(saved.expressions.jawOpen).toBe(1);

      await page.getByRole('button', { name: 'Reset' }).click();
      await expectHash(page, '');
      await expectPicture(page, rest);
      await page.getByLabel('body file to load').setInputFiles(path);
      await expectHash(page, openHash);
      await expectPicture(page, open);
      expect(await sliders(page)).toEqual(['0.2', '1']);

      const bad = structuredClone(saved);
      bad.joints.head = [0, 1];
      await page.getByLabel('body file to load').setInputFiles({
        name: 'bad.json',
        mimeType: 'application/json',
        buffer: Buffer.from(JSON.stringify(bad)),
      });
      await expect(page.getByTestId('state-error').textContent()).resolves.toMatch(
        /joints\["head"\]: 2 values, the model has 3/,
      );
      await page.waitForTimeout(500);
      expect(await page.evaluate(() => location.hash)).toBe(openHash);
      expect(changedPixels(open, await readCanvas(page), 0)).toBe(0);

      made = { hash: openHash, picture: open };
    });
  });

  it('the link opens the same body in a new page, pixel for pixel; a damaged link is refused and changes nothing', async () => {
    if (!made) throw new Error('the first test did not get as far as making a link');
    const { hash, picture } = made;
    await app.withPage(webgpuArgs, async (page) => {
      // A fresh document at the link (a hash change alone would not reload the page).
      await page.goto('about:blank');
      await page.goto(`${app.url()}${hash}`);
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectPicture(page, picture);
      expect(await sliders(page)).toEqual(['0.2', '1']);
      await page.waitForTimeout(500);
      expect(await page.evaluate(() => location.hash)).toBe(hash);
      // One character changed: the checksum catches it.
      const damaged = `${hash.slice(0, -3)}${hash.at(-3) === 'A' ? 'B' : 'A'}${hash.slice(-2)}`;
      await page.evaluate((h) => {
        location.hash = h;
      }, damaged);
      await expect(page.getByTestId('state-error').textContent()).resolves.toMatch(/damaged/);
      expect(changedPixels(picture, await settledCanvas(page), 0)).toBe(0);
    });
  });
});
