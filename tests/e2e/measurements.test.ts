import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { serveApp, waitForBody } from './support';

const fixture = JSON.parse(readFileSync(new URL('../fixtures/model/measurements.json', import.meta.url), 'utf8')) as {
  bodies: { name: string; measurements: Record<string, number> }[];
};
const template = fixture.bodies[0].measurements;

/** A shown measurement, in its unit, as a number. */
async function shown(page: Page, key: string): Promise<number> {
  return Number.parseFloat((await page.getByTestId(`measure-${key}`).textContent()) ?? '');
}

describe('the Measurements panel', () => {
  const app = serveApp();

  it('shows the body’s measurements, follows a leg-length slider and sets the stature', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on/);
      const panel = page.getByTestId('measurements');
      await panel.getByTestId('measure-stature').waitFor({ timeout: 60_000 });
      // The template's, as the numpy reference measures it (tests/fixtures/model/measurements.json), to the 0.1 cm shown.
      expect(await shown(page, 'stature')).toBeCloseTo(template.stature * 100, 1);
      expect(await shown(page, 'chestGirth')).toBeCloseTo(template.chestGirth * 100, 1);
      const before = { inseam: await shown(page, 'inseam'), chest: await shown(page, 'chestGirth') };

      await page.locator('summary', { hasText: 'Legs and feet' }).click();
      // 9 cm (the slider reads centimetres; left and right linked, as by default).
      await page.locator('[data-parameter="length.lowerleg.L"]').fill('9');
      // The left shin 9 cm longer: the sole drops, the crotch stays, the torso is untouched.
      await expect.poll(() => shown(page, 'stature'), { timeout: 20_000 }).toBeGreaterThan(template.stature * 100 + 5);
      expect(await shown(page, 'inseam')).toBeGreaterThan(before.inseam + 5);
      expect(await shown(page, 'chestGirth')).toBe(before.chest);

      await page.getByLabel('Set stature to (cm)').fill('160');
      await page.getByLabel('Set stature to (cm)').press('Enter');
      await expect.poll(() => shown(page, 'stature'), { timeout: 20_000 }).toBe(160);
      await expect(panel.getByTestId('measure-outcome').textContent()).resolves.toMatch(/set to 160\.0 cm/);

      await page.getByLabel('inches').check();
      await expect.poll(() => shown(page, 'stature')).toBeCloseTo(160 / 2.54, 1);
      await page.getByLabel('Set stature to (in)').fill('200');
      await page.getByLabel('Set stature to (in)').press('Enter');
      await expect(panel.getByTestId('measure-outcome').textContent()).resolves.toMatch(/out of reach/);
    });
  });
});
