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

// The sliders show what people read: scale.body 0.2 (log2) as 114.8698 % of the template, rest 100 %;
// jawOpen 1 as 100 %.
const TALLER = '114.8698';
const REST_SIZE = '100';
const JAW_OPEN = '100';

/** The customizer's slider of the model's parameter `name`. */
const slider = (page: Page, name: string) => page.locator(`[data-parameter="${name}"]`);

/** The slider values of `scale.body` and `jawOpen` as the customizer shows them. */
async function sliders(page: Page): Promise<string[]> {
  return Promise.all(['scale.body', 'jawOpen'].map((name) => slider(page, name).inputValue()));
}

/** Opens the customizer's group `title` unless it is open. */
async function openGroup(page: Page, title: string): Promise<void> {
  const group = page.locator('details', { has: page.locator('summary', { hasText: title }) }).first();
  if (!(await group.evaluate((d) => (d as HTMLDetailsElement).open))) await group.locator('summary').first().click();
}

/**
 * Drags the slider of parameter `name` with the mouse from its left end past its right end in 8 moves: many input
 * events, one gesture (so its maximum, 1 for an expression).
 */
async function dragToMax(page: Page, name: string): Promise<void> {
  const input = slider(page, name);
  await input.scrollIntoViewIfNeeded();
  const box = await input.boundingBox();
  if (!box) throw new Error(`the ${name} slider is not on the page`);
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + 2, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width + 20, y, { steps: 8 });
  await page.mouse.up();
}

describe('history and sharing', () => {
  const app = serveApp();

  // What the first test made, for the second to open: its link and the picture it showed.
  let made: { hash: string; picture: CanvasPixels } | null = null;

  it('undo/redo restore links and pictures exactly; one drag is one step; a text field keeps its Ctrl+Z', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectBodyDrawn(page);
      const rest = await settledCanvas(page);
      expect(await page.evaluate(() => location.hash)).toBe('');

      await openGroup(page, 'Whole body');
      // 2^0.2 of the template's size, as the slider shows it (per cent).
      await slider(page, 'scale.body').fill(String(100 * 2 ** 0.2));
      await expect.poll(() => page.evaluate(() => location.hash), { timeout: 10_000 }).toMatch(/^#s=1\.[\w-]+$/);
      const taller = await settledCanvas(page);
      const tallerHash = await page.evaluate(() => location.hash);
      await openGroup(page, 'Head and face');
      await dragToMax(page, 'jawOpen');
      await expect.poll(() => page.evaluate(() => location.hash), { timeout: 10_000 }).not.toBe(tallerHash);
      const open = await settledCanvas(page);
      const openHash = await page.evaluate(() => location.hash);
      // Measured 29,491 pixels changed by the 2^0.2 scale and 745 by the open jaw (SwiftShader); 10x margin.
      expect(changedPixels(rest, taller)).toBeGreaterThan(2949);
      expect(changedPixels(taller, open)).toBeGreaterThan(74);

      expect(await sliders(page)).toEqual([TALLER, JAW_OPEN]);
      // The whole drag is one step. The focus is on the jawOpen slider: a range input, where Ctrl+Z is the body's.
      await page.keyboard.press('Control+z');
      await expectHash(page, tallerHash);
      await expectPicture(page, taller);
      expect(await sliders(page)).toEqual([TALLER, '0']);
      await page.getByRole('button', { name: 'Undo' }).click();
      await expectHash(page, '');
      await expectPicture(page, rest);
      expect(await sliders(page)).toEqual([REST_SIZE, '0']);
      expect(await page.getByRole('button', { name: 'Undo' }).isDisabled()).toBe(true);
      // The link holds every parameter's bits: the same link is the same parameters.
      await page.keyboard.press('Control+Shift+z');
      await expectHash(page, tallerHash);
      await page.keyboard.press('Control+y');
      await expectHash(page, openHash);
      await expectPicture(page, open);
      expect(await sliders(page)).toEqual([TALLER, JAW_OPEN]);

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

      made = { hash: openHash, picture: open };
    });
  });

  it('the link opens the same body in a new page; JSON saves and loads after a reset; bad files and links change nothing', async () => {
    if (!made) throw new Error('the first test did not get as far as making a link');
    const { hash, picture } = made;
    await app.withPage(webgpuArgs, async (page) => {
      // A fresh document at the link (a hash change alone would not reload the page).
      await page.goto('about:blank');
      await page.goto(`${app.url()}${hash}`);
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await expectPicture(page, picture);
      expect(await sliders(page)).toEqual([TALLER, JAW_OPEN]);
      await page.waitForTimeout(500);
      expect(await page.evaluate(() => location.hash)).toBe(hash);
      const [download] = await Promise.all([
        page.waitForEvent('download'),
        page.getByRole('button', { name: 'Save JSON' }).click(),
      ]);
      const path = await download.path();
      const saved = JSON.parse(await readFile(path, 'utf8'));
      expect(saved).toMatchObject({ format: 'atlas-web-body', version: 1, model: 'default', level: 'base' });
      expect(saved.attributes['scale.body']).toBe(Math.fround(0.2));
      expect(saved.expressions.jawOpen).toBe(1);

      await page.getByRole('button', { name: 'Reset', exact: true }).click();
      await expectHash(page, '');
      await page.getByLabel('body file to load').setInputFiles(path);
      await expectHash(page, hash);
      await expectPicture(page, picture);
      expect(await sliders(page)).toEqual([TALLER, JAW_OPEN]);

      const bad = structuredClone(saved);
      bad.joints.head = [0, 1];
      await page.getByLabel('body file to load').setInputFiles({
        name: 'bad.json',
        mimeType: 'application/json',
        buffer: Buffer.from(JSON.stringify(bad)),
      });
      await expect
        .poll(() => page.getByTestId('state-error').textContent(), { timeout: 10_000 })
        .toMatch(/joints\["head"\]: 2 values, the model has 3/);
      await page.waitForTimeout(500);
      expect(await page.evaluate(() => location.hash)).toBe(hash);
      expect(changedPixels(picture, await readCanvas(page), 0)).toBe(0);

      // One character changed: the checksum catches it.
      const damaged = `${hash.slice(0, -3)}${hash.at(-3) === 'A' ? 'B' : 'A'}${hash.slice(-2)}`;
      await page.evaluate((h) => {
        location.hash = h;
      }, damaged);
      await expect.poll(() => page.getByTestId('state-error').textContent(), { timeout: 10_000 }).toMatch(/damaged/);
      expect(changedPixels(picture, await settledCanvas(page), 0)).toBe(0);
    });
  });
});
