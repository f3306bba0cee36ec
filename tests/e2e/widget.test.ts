/**
 * `<atlas-body>` as a host page uses it (examples/widgets.html on the dev server): nothing allocated on a
 * page without a widget in view; many widgets sharing one renderer, wasm instance and model; lazy loading
 * below the fold; drawing only on change; the element's API and events; clear errors for bad input.
 */
import type { Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { noWebgpuArgs, webgpuArgs } from '../support/chromium.mjs';

type Browser = Awaited<ReturnType<typeof launchChromium>>;

let server: ViteDevServer | undefined;
let origin = '';
let browser: Browser | undefined;
let fallback: Browser | undefined;

beforeAll(async () => {
  const started = await startAppServer();
  server = started.server;
  origin = new URL(started.url).origin;
  browser = await launchChromium(webgpuArgs);
}, 120_000);

afterAll(async () => {
  await browser?.close();
  await fallback?.close();
  await server?.close();
});

/** Opens `path` in a new page, collecting uncaught errors and requests that leave the origin. */
async function open(
  path: string,
  using = browser,
): Promise<{ page: Page; errors: string[]; offOrigin: string[]; requests: string[]; warnings: string[] }> {
  if (!using) throw new Error('no browser');
  const page = await using.context.newPage();
  const warnings: string[] = [];
  page.on('console', (m) => {
    if (m.type() === 'warning' || m.type() === 'error') warnings.push(m.text());
  });
  const errors: string[] = [];
  const offOrigin: string[] = [];
  const requests: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('request', (r) => {
    const url = new URL(r.url());
    if (url.protocol.startsWith('http') && url.origin !== origin) offOrigin.push(r.url());
    requests.push(url.pathname);
  });
  // The first page of a run waits for vite to bundle the dependencies.
  await page.goto(`${origin}${path}`, { timeout: 120_000 });
  return { page, errors, offOrigin, requests, warnings };
}

const stats = (page: Page) =>
  page.evaluate(() =>
    (customElements.get('atlas-body') as unknown as { runtimeStats(): Record<string, number> }).runtimeStats(),
  );

const loadedCount = (page: Page) =>
  page.evaluate(
    () =>
      [...document.querySelectorAll('atlas-body')].filter((e) => (e as unknown as { loaded: boolean }).loaded).length,
  );

describe('<atlas-body> on a host page', () => {
  it('allocates nothing on a page without a widget, and fetches no model', async () => {
    const { page, errors, requests } = await open('/examples/widgets.html?n=0');
    await page.waitForFunction(() => customElements.get('atlas-body') !== undefined, null, { timeout: 120_000 });
    expect(await stats(page)).toEqual({ renderers: 0, models: 0, gpuModels: 0, wasmInstances: 0, webglRenderers: 0 });
    expect(requests.filter((p) => p.includes('/models/') || p.endsWith('.wasm'))).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  });

  it('shares one renderer, wasm instance and model among many, loads those below the fold when they near the view, and draws only on change', async () => {
    const { page, errors, offOrigin, requests } = await open('/examples/widgets.html?n=24');
    await page.waitForFunction(() => document.querySelectorAll('atlas-body').length === 24);
    await expect.poll(() => loadedCount(page), { timeout: 180_000 }).toBeGreaterThan(0);
    // 800×600 viewport, 260 px rows: the first rows load, the rest wait for the scroll.
    await page.waitForTimeout(1500);
    const first = await loadedCount(page);
    expect(first).toBeLessThan(24);
    // Scrolled through, each widget into view in turn until it has loaded.
    for (let i = first; i < 24; i++) {
      await page.evaluate((k) => document.querySelectorAll('atlas-body')[k].scrollIntoView(), i);
      await page.waitForFunction(
        (k) => (document.querySelectorAll('atlas-body')[k] as unknown as { loaded: boolean }).loaded,
        i,
        { timeout: 60_000 },
      );
    }
    expect(await loadedCount(page)).toBe(24);
    expect(await stats(page)).toEqual({ renderers: 1, models: 1, gpuModels: 1, wasmInstances: 1, webglRenderers: 0 });
    // The model's files were fetched once for all 24.
    expect(requests.filter((p) => p.endsWith('/model.safetensors'))).toHaveLength(1);
    const frames = () =>
      page.evaluate(() =>
        [...document.querySelectorAll('atlas-body')].map((e) => (e as unknown as { framesDrawn: number }).framesDrawn),
      );
    const before = await frames();
    await page.waitForTimeout(1500);
    expect(await frames(), 'an idle page draws nothing').toEqual(before);
    // One widget's change draws that widget only.
    await page.evaluate(() => {
      const el = document.querySelectorAll('atlas-body')[23] as unknown as { setParameters(p: unknown): void };
      el.setParameters({ expression: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1] });
    });
    await page.waitForTimeout(500);
    const after = await frames();
    expect(after.filter((n, i) => n !== before[i])).toHaveLength(1);
    expect(after[23]).toBeGreaterThan(before[23]);
    expect(offOrigin).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  }, 400_000);

  it('gives its parameters back, fires change, load and progress, refuses bad parameters with the name, and makes a PNG', async () => {
    const { page, errors } = await open('/examples/widgets.html?n=0');
    const result = await page.evaluate(async () => {
      const events: string[] = [];
      const el = document.createElement('atlas-body') as HTMLElement & {
        setParameters(p: unknown): void;
        getParameters(): { skeleton: { attributeOffsets: number[] }; expression: number[] };
        toBlob(): Promise<Blob>;
      };
      let progress = 0;
      el.addEventListener('progress', (e) => {
        progress = Math.max(progress, (e as unknown as CustomEvent<{ loaded: number; total: number }>).detail.loaded);
      });
      el.addEventListener('load', () => events.push('load'));
      el.addEventListener('change', () => events.push('change'));
      el.addEventListener('error', (e) => {
        const text = `error: ${(e as unknown as CustomEvent<{ message: string }>).detail.message}`;
        events.push(text);
        if (text.includes('clip')) (window as unknown as { clipError?: string }).clipError = text;
      });
      el.setAttribute('params', JSON.stringify({ expression: [0.25] }));
      document.body.append(el);
      await new Promise((resolve) => el.addEventListener('load', resolve, { once: true }));
      const loadedExpression = el.getParameters().expression[0];
      el.setParameters({ skeleton: { attributeOffsets: [0.1] } });
      let typo = '';
      try {
        el.setParameters({ surfce: [1] });
      } catch (error) {
        typo = String(error);
      }
      let beyond = '';
      try {
        el.setParameters({ surface: [1e30] });
      } catch (error) {
        beyond = String(error);
      }
      el.setAttribute('pose', 't-pose');
      const posed = (el.getParameters() as unknown as { pose: { rotations: number[] } }).pose.rotations.filter(
        (v) => v !== 0,
      ).length;
      el.setAttribute('pose', 'moonwalk');
      // A clip plays in a loop: the pose moves between two looks a moment apart.
      const rotations = () =>
        (el.getParameters() as unknown as { pose: { rotations: number[] } }).pose.rotations.slice();
      el.setAttribute('clip', '02_01');
      await new Promise((r) => setTimeout(r, 3000));
      const first = rotations();
      await new Promise((r) => setTimeout(r, 1500));
      const playing = rotations().some((v, i) => v !== first[i]);
      el.removeAttribute('clip');
      el.setAttribute('clip', 'no-such-clip');
      el.setAttribute('params', '{not json');
      el.setAttribute('camera-orbit', '30deg up 2m');
      const blob = await el.toBlob();
      const head = Array.from(new Uint8Array(await blob.slice(0, 4).arrayBuffer()));
      return {
        events,
        posed,
        playing,
        loadedExpression,
        offset: el.getParameters().skeleton.attributeOffsets[0],
        typo,
        beyond,
        head,
        progress,
      };
    });
    expect(result.loadedExpression).toBe(0.25);
    expect(result.offset).toBeCloseTo(0.1, 6);
    expect(result.typo).toMatch(/ParameterError: "surfce": unknown key/);
    expect(result.beyond).toMatch(/surface coefficients\[0\]: 1e\+30 is outside its hard limits/);
    expect(result.events[0]).toBe('load');
    expect(result.events).toContain('change');
    expect(result.events).toContain(
      "error: params: not JSON (Expected property name or '}' in JSON at position 1 (line 1 column 2))",
    );
    expect(result.events.some((e) => /^error: camera-orbit: φ "up" is not an angle/.test(e))).toBe(true);
    expect(result.head).toEqual([0x89, 0x50, 0x4e, 0x47]);
    // The T-pose preset turns the upper arms and bends the forearms: 10 non-zero angles.
    expect(result.posed).toBeGreaterThan(5);
    expect(result.playing).toBe(true);
    expect(result.events.some((e) => /^error: pose "moonwalk" is not one of a-pose, t-pose/.test(e))).toBe(true);
    await expect
      .poll(() => page.evaluate(() => (window as unknown as { clipError?: string }).clipError), { timeout: 20_000 })
      .toMatch(/^error: clip: clip "no-such-clip" is not one of 02_01, /);
    expect(result.progress).toBeGreaterThan(1e6);
    expect(errors).toEqual([]);
    await page.close();
  }, 300_000);

  it('says in the widget, and in an error event, when its model cannot be had', async () => {
    const { page, errors } = await open('/examples/widgets.html?n=0');
    const failures = await page.evaluate(async () => {
      const show = async (src: string) => {
        const el = document.createElement('atlas-body');
        el.setAttribute('src', src);
        el.setAttribute('loading', 'eager');
        const detail = new Promise<string>((resolve) =>
          el.addEventListener('error', (e) =>
            resolve((e as unknown as CustomEvent<{ message: string }>).detail.message),
          ),
        );
        document.body.append(el);
        const message = await detail;
        const status = el.shadowRoot?.querySelector('[part=status]');
        return { message, shown: status?.textContent, role: status?.getAttribute('role') };
      };
      // The dev server answers an unknown path with the app's page; another origin has no CORS headers.
      return [await show('/no/such/model.json'), await show('http://127.0.0.1:9/models/default/model.json')];
    });
    expect(failures[0].message).toMatch(/^The body could not be shown: model\.json: \(file\): is not valid JSON/);
    expect(failures[1].message).toMatch(
      /^The body could not be shown: model\.json: \(file\): could not be read \(http:\/\/127\.0\.0\.1:9 did not answer, or does not allow pages of http:\/\/127\.0\.0\.1:\d+ to read its files \(CORS headers missing\)/,
    );
    for (const f of failures) {
      expect(f.shown).toBe(f.message);
      expect(f.role).toBe('alert');
    }
    expect(errors).toEqual([]);
    await page.close();
  }, 120_000);

  it('without WebGPU, draws with at most 8 WebGL renderers at a time, handing them to the widgets in view', async () => {
    fallback ??= await launchChromium(noWebgpuArgs);
    const { page, errors, warnings } = await open('/examples/widgets.html?n=10', fallback);
    // One column of widgets: a few in view at a time, the rest handing their contexts on.
    await page.setViewportSize({ width: 400, height: 700 });
    await page.waitForFunction(() => document.querySelectorAll('atlas-body').length === 10, null, { timeout: 120_000 });
    let most = 0;
    for (let i = 0; i < 10; i++) {
      await page.evaluate((k) => document.querySelectorAll('atlas-body')[k].scrollIntoView(), i);
      // A WebGL widget compiles its own shaders and evaluates on the CPU: seconds each on SwiftShader.
      await page.waitForFunction(
        (k) => (document.querySelectorAll('atlas-body')[k] as unknown as { loaded: boolean }).loaded,
        i,
        { timeout: 150_000 },
      );
      most = Math.max(most, (await stats(page)).webglRenderers);
    }
    expect(most).toBeLessThanOrEqual(8);
    const last = await page.evaluate(() => {
      const el = document.querySelectorAll('atlas-body')[9] as unknown as { backend: string };
      return el.backend;
    });
    expect(last).toBe('webgl');
    expect(warnings.filter((w) => /Too many active WebGL contexts|CONTEXT_LOST/.test(w))).toEqual([]);
    expect(errors).toEqual([]);
    await page.close();
  }, 900_000);

  it('recovers every widget, with its parameters, when the shared device is lost, an update in flight and another during the loss', async () => {
    const { page, errors } = await open('/examples/widgets.html?n=3');
    await page.waitForFunction(() => document.querySelectorAll('atlas-body').length === 3, null, { timeout: 120_000 });
    await expect.poll(() => loadedCount(page), { timeout: 180_000 }).toBe(3);
    type El = { setParameters(p: unknown): void; getParameters(): { expression: number[] }; framesDrawn: number };
    await page.evaluate(() => {
      (document.querySelectorAll('atlas-body')[1] as unknown as El).setParameters({ expression: [0.5] });
    });
    const before = await page.evaluate(() =>
      [...document.querySelectorAll('atlas-body')].map((e) => (e as unknown as El).framesDrawn),
    );
    await page.evaluate(async () => {
      const els = [...document.querySelectorAll('atlas-body')] as unknown as El[];
      // An update in flight (set, its frame not drawn yet) when the device goes, and one while it is gone.
      els[0].setParameters({ expression: [0.25] });
      const lost = (
        customElements.get('atlas-body') as unknown as { loseSharedDevice(): Promise<void> }
      ).loseSharedDevice();
      els[2].setParameters({ expression: [0.75] });
      await lost;
    });
    await expect
      .poll(
        () =>
          page.evaluate(() =>
            [...document.querySelectorAll('atlas-body')].map((e) => (e as unknown as El).framesDrawn),
          ),
        { timeout: 120_000 },
      )
      .toSatisfy((frames: number[]) => frames.every((n, i) => n > before[i]));
    await expect.poll(() => loadedCount(page), { timeout: 120_000 }).toBe(3);
    const after = await page.evaluate(() =>
      [...document.querySelectorAll('atlas-body')].map((e) => (e as unknown as El).getParameters().expression[0]),
    );
    expect(after).toEqual([0.25, 0.5, 0.75]);
    // The new device holds one renderer and one upload of the model, as before.
    expect(await stats(page)).toEqual({ renderers: 1, models: 1, gpuModels: 1, wasmInstances: 1, webglRenderers: 0 });
    expect(errors).toEqual([]);
    await page.close();
  }, 400_000);
});
