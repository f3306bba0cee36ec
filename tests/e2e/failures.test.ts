import type { Page, Route } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { serveApp, waitForBody } from './support';

/** A broken model file served in place of the real one, and what the page must then say. */
interface BrokenFile {
  what: string;
  file: string;
  serve(route: Route): Promise<void>;
  says: RegExp;
}

// A failing bases.safetensors comes after the mean body is drawn: tests/e2e/progressive.test.ts.
const BROKEN: BrokenFile[] = [
  {
    what: 'a model.json that is not JSON',
    file: 'model.json',
    serve: (route) => route.fulfill({ status: 200, contentType: 'application/json', body: '{"format": "atlas-web' }),
    says: /model\.json: \(file\): is not valid JSON/,
  },
  {
    what: 'a truncated model.safetensors',
    file: 'model.safetensors',
    serve: async (route) => {
      const whole = await (await route.fetch()).body();
      await route.fulfill({
        status: 200,
        contentType: 'application/octet-stream',
        body: whole.subarray(0, whole.length >> 1),
      });
    },
    says: /model\.safetensors: \(file\): is \d+ bytes, model\.json says \d+ \(truncated or replaced\?\)/,
  },
];

/** The page is not blank: its header and `text` are visible. */
async function expectShown(page: Page, text: RegExp): Promise<void> {
  expect(await page.getByRole('heading', { name: 'ATLAS Web' }).isVisible(), 'the header is visible').toBe(true);
  expect(await page.getByText(text).isVisible(), `${text} is visible`).toBe(true);
}

describe('failures the page explains instead of going blank', () => {
  const app = serveApp();

  it.each(BROKEN)('$what: the status line says the model could not be loaded and names the file', async (broken) => {
    await app.withPage(
      webgpuArgs,
      async (page) => {
        const status = await waitForBody(page);
        expect(status).toMatch(/^The body model could not be loaded: /);
        expect(status).toMatch(broken.says);
        expect(await page.getByTestId('viewer-status').getAttribute('role')).toBe('alert');
        await expectShown(page, broken.says);
        expect(await page.getByTestId('customizer').count()).toBe(0);
      },
      async (page) => {
        await page.route(`**/models/default/${broken.file}`, broken.serve);
      },
    );
  });

  it('a component that throws while rendering: the error boundary shows its message instead of a blank page', async () => {
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      // A slider's value label is rendered with toFixed; a throwing one stands for any render-time bug.
      await page.evaluate(() => {
        Number.prototype.toFixed = () => {
          throw new Error('toFixed broken by the test');
        };
      });
      // Any component that formats a number next throws: the slider's label, or one that re-renders on its
      // own first (the measurements, a progress line); either way the boundary must show the message.
      await page
        .locator('[data-parameter="scale.body"]')
        .fill('110', { timeout: 10_000 })
        .catch(() => {});
      const alert = page.getByRole('alert');
      await expect
        .poll(() => alert.textContent(), { timeout: 30_000 })
        .toMatch(/ATLAS Web stopped because of an error/);
      expect(await alert.textContent()).toMatch(/toFixed broken by the test.*Reload the page/);
      expect(await alert.isVisible(), 'the message is visible').toBe(true);
    });
  });
});
