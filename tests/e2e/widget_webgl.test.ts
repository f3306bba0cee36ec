/**
 * `<atlas-body>` past the WebGL context limit (issue 15: "the WebGL fallback degrades gracefully"): ten
 * widgets in view without WebGPU, where at most 8 may hold a WebGL renderer. Each loads and is drawn once;
 * the least recently used ones keep a still of their last frame with a short note; clicking a still or
 * changing its parameters gives it a context back, taken from the then least recently used widget.
 */
import type { Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { noWebgpuArgs } from '../support/chromium.mjs';

let server: ViteDevServer | undefined;
let origin = '';
let browser: Awaited<ReturnType<typeof launchChromium>> | undefined;

beforeAll(async () => {
  const started = await startAppServer();
  server = started.server;
  origin = new URL(started.url).origin;
  browser = await launchChromium(noWebgpuArgs);
}, 120_000);

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

/** Per widget: live (a WebGL view), showing a still, its status line, and the still's non-blank pixels. */
const states = (page: Page) =>
  page.evaluate(() =>
    [...document.querySelectorAll('atlas-body')].map((el) => {
      const still = el.shadowRoot?.querySelector<HTMLCanvasElement>('canvas[part=still]');
      let inked = 0;
      if (still && !still.hidden) {
        const { data } = still.getContext('2d')?.getImageData(0, 0, still.width, still.height) ?? { data: [] };
        for (let i = 3; i < data.length; i += 4) if (data[i] > 0) inked++;
      }
      return {
        live: (el as unknown as { loaded: boolean }).loaded,
        still: still ? !still.hidden : false,
        status: el.shadowRoot?.querySelector('[part=status]')?.textContent ?? '',
        inked,
      };
    }),
  );

const contexts = (page: Page) =>
  page.evaluate(
    () =>
      (customElements.get('atlas-body') as unknown as { runtimeStats(): { webglRenderers: number } }).runtimeStats()
        .webglRenderers,
  );

describe('<atlas-body> on WebGL with more widgets in view than contexts', () => {
  it('shows the least recently used as stills, and gives a still its context back when clicked or changed', async () => {
    if (!browser) throw new Error('no browser');
    const page = await browser.context.newPage();
    const errors: string[] = [];
    const warnings: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => {
      if (m.type() === 'warning' || m.type() === 'error') warnings.push(m.text());
    });
    // Six columns, two rows: all ten within the 1280×800 viewport.
    await page.setViewportSize({ width: 1280, height: 800 });
    await page.addInitScript(() => {
      const w = window as unknown as { loads: number; loadTimes: number[] };
      w.loads = 0;
      w.loadTimes = [];
      document.addEventListener(
        'load',
        (e) => {
          if ((e.target as Element).tagName !== 'ATLAS-BODY') return;
          w.loadTimes.push(Math.round(performance.now()));
          w.loads++;
        },
        true,
      );
    });
    await page.goto(`${origin}/examples/widgets.html?n=10`, { timeout: 120_000 });
    let most = 0;
    // Each WebGL widget compiles its shaders and evaluates on the CPU: seconds each on SwiftShader.
    await expect
      .poll(
        async () => {
          most = Math.max(most, await contexts(page));
          return page.evaluate(() => (window as unknown as { loads: number }).loads);
        },
        { timeout: 300_000, interval: 500 },
      )
      .toBe(10);
    console.info('loads at (ms):', await page.evaluate(() => (window as unknown as { loadTimes: number[] }).loadTimes));
    await expect.poll(() => states(page).then((s) => s.filter((w) => w.live).length), { timeout: 60_000 }).toBe(8);
    const settled = await states(page);
    most = Math.max(most, await contexts(page));
    expect(most).toBeLessThanOrEqual(8);
    const stills = settled.flatMap((w, i) => (w.still ? [i] : []));
    expect(stills).toHaveLength(2);
    for (const i of stills) {
      expect(settled[i].live).toBe(false);
      expect(settled[i].status).toBe('A still (more bodies in view than 3D views): click to turn it');
      // The body's last frame, not a blank: measured 7,243 and 7,549 drawn pixels of a still about 195×260 px.
      expect(settled[i].inked).toBeGreaterThan(700);
    }
    // A click on a still brings it back; the least recently used live widget becomes the still.
    const [clicked, other] = stills;
    let t = Date.now();
    await page.locator('atlas-body').nth(clicked).click();
    await expect.poll(() => states(page).then((s) => s[clicked].live), { timeout: 120_000 }).toBe(true);
    console.info('a click to a live view:', Date.now() - t, 'ms');
    let now = await states(page);
    expect(now[clicked].still).toBe(false);
    expect(now.filter((w) => w.live)).toHaveLength(8);
    expect(now.filter((w) => w.still)).toHaveLength(2);
    expect(await contexts(page)).toBeLessThanOrEqual(8);
    // Changing the other still's parameters brings it back too, with them.
    await page.evaluate((k) => {
      const el = document.querySelectorAll('atlas-body')[k] as unknown as { setParameters(p: unknown): void };
      el.setParameters({ expression: [0.5] });
    }, other);
    t = Date.now();
    await expect.poll(() => states(page).then((s) => s[other].live), { timeout: 120_000 }).toBe(true);
    console.info('a change to a live view:', Date.now() - t, 'ms');
    const expression = await page.evaluate((k) => {
      const el = document.querySelectorAll('atlas-body')[k] as unknown as {
        getParameters(): { expression: number[] };
      };
      return el.getParameters().expression[0];
    }, other);
    expect(expression).toBe(0.5);
    now = await states(page);
    expect(now.filter((w) => w.live)).toHaveLength(8);
    expect(now.filter((w) => w.still)).toHaveLength(2);
    expect(await contexts(page)).toBeLessThanOrEqual(8);
    expect(warnings.filter((w) => /Too many active WebGL contexts|CONTEXT_LOST/.test(w))).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  }, 600_000);
});
