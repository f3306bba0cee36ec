import type { Page } from 'playwright-core';
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, expect } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { decodePng } from './png';

/** The viewer's clear colour (`Viewer`'s scene background, 0x1d2026). */
export const BACKGROUND = [0x1d, 0x20, 0x26] as const;

/** The viewer canvas's pixels, from a screenshot. */
export interface CanvasPixels {
  /** Width in pixels. */
  width: number;
  /** Height in pixels. */
  height: number;
  /** `[H,W,4]` RGBA, row-major from the top-left. */
  data: Uint8Array;
  /** RGB at fractions (x, y) of the canvas size. */
  px(x: number, y: number): number[];
  /** Highest row (fraction of the height) with anything but background in the middle fifth. */
  topOfBody(): number;
}

const isBackground = (c: number[]) => c.every((v, k) => Math.abs(v - BACKGROUND[k]) <= 2);

/** Reads the viewer canvas as the user sees it: a screenshot of its box on the page. */
export async function readCanvas(page: Page): Promise<CanvasPixels> {
  const box = await page.getByTestId('viewer-canvas').boundingBox();
  if (!box) throw new Error('the viewer canvas is not on the page');
  // A clip of the page skips the element screenshot's waits for a stable element (~0.2 s a read).
  // The status line over the canvas is hidden: its words are not the picture.
  const png = await page.screenshot({ clip: box, style: '[data-testid="viewer-status"] { visibility: hidden; }' });
  const { width, height, data } = decodePng(png);
  const at = (x: number, y: number) => {
    const i = (y * width + x) * 4;
    return [data[i], data[i + 1], data[i + 2]];
  };
  return {
    width,
    height,
    data,
    px: (x, y) => at(Math.floor(x * (width - 1)), Math.floor(y * (height - 1))),
    topOfBody: () => {
      for (let y = 0; y < height; y++) {
        for (let x = Math.floor(width * 0.4); x < width * 0.6; x++) if (!isBackground(at(x, y))) return y / height;
      }
      return 1;
    },
  };
}

/** Pixels whose RGB differs between `a` and `b` by more than `level` in some channel. */
export function changedPixels(a: CanvasPixels, b: CanvasPixels, level = 8): number {
  if (a.width !== b.width || a.height !== b.height) return a.width * a.height;
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(
      Math.abs(a.data[i] - b.data[i]),
      Math.abs(a.data[i + 1] - b.data[i + 1]),
      Math.abs(a.data[i + 2] - b.data[i + 2]),
    );
    if (d > level) n++;
  }
  return n;
}

/** The RGB of `b`'s pixels where it differs from `a` by more than 8 in some channel: what `b` draws over `a`. */
export function drawnOver(a: CanvasPixels, b: CanvasPixels): number[][] {
  const colours: number[][] = [];
  for (let i = 0; i < a.data.length; i += 4) {
    const rgb = [b.data[i], b.data[i + 1], b.data[i + 2]];
    if (rgb.some((v, k) => Math.abs(v - a.data[i + k]) > 8)) colours.push(rgb);
  }
  return colours;
}

/**
 * The canvas once two reads in a row agree (every frame since the last change drawn): what the
 * viewer settles on after a parameter change.
 */
export async function settledCanvas(page: Page): Promise<CanvasPixels> {
  let last = await readCanvas(page);
  await expect
    .poll(
      async () => {
        const next = await readCanvas(page);
        const moved = changedPixels(last, next, 0);
        last = next;
        return moved;
      },
      { timeout: 30_000 },
    )
    .toBe(0);
  return last;
}

/**
 * What keeps `canvas` from showing the scene (background above the body, the floor below it, lit skin
 * at the torso), or `''` where it shows it. A blank, black or background-only canvas fails.
 */
export function pictureProblem(canvas: CanvasPixels): string {
  const problems: string[] = [];
  const sky = canvas.px(0.5, 0.02);
  if (!isBackground(sky)) problems.push(`above the head is ${sky}, not the background`);
  const floor = canvas.px(0.5, 0.97);
  if (isBackground(floor)) problems.push('no floor below the feet');
  // The torso: skin-coloured (red above green above blue), lit.
  const [r, g, b] = canvas.px(0.5, 0.45);
  if (!(r > 90 && r > g && g > b)) problems.push(`the torso is ${[r, g, b]}, not lit skin`);
  return problems.join('; ');
}

/** Waits until the canvas shows the body (see {@link pictureProblem}); returns what it showed. */
export async function expectBodyDrawn(page: Page): Promise<CanvasPixels> {
  let canvas = await readCanvas(page);
  await expect
    .poll(
      async () => {
        canvas = await readCanvas(page);
        return pictureProblem(canvas);
      },
      { timeout: 30_000 },
    )
    .toBe('');
  return canvas;
}

/** The viewer's status line. */
export async function statusText(page: Page): Promise<string> {
  return (await page.getByTestId('viewer-status').textContent()) ?? '';
}

/** Waits until the status line reports a loaded body (or a failure); returns it. */
export async function waitForBody(page: Page): Promise<string> {
  await page.getByTestId('viewer-canvas').waitFor({ timeout: 60_000 });
  await expect.poll(() => statusText(page), { timeout: 60_000 }).toMatch(/evaluated on|failed|could not/);
  return statusText(page);
}

/** An open app page in its own Chromium, with the page's uncaught errors collected. */
interface AppPage {
  /** The page, at the app's URL. */
  page: Page;
  /** Messages of uncaught exceptions in the page. */
  errors: string[];
  /** Closes the browser and removes its profile. */
  close(): Promise<void>;
}

/**
 * Serves the app for the file's tests (`beforeAll`/`afterAll`) as `npm start` does, and opens pages
 * of it in a fresh Chromium with `args`: `withPage` runs a test on one, checks that the page threw
 * no uncaught exception and closes it.
 */
export function serveApp(): {
  url(): string;
  withPage(args: string[], test: (page: Page) => Promise<void>, prepare?: (page: Page) => Promise<void>): Promise<void>;
} {
  let server: ViteDevServer | undefined;
  let url = '';
  beforeAll(async () => {
    ({ server, url } = await startAppServer());
  });
  afterAll(async () => {
    await server?.close();
  });
  const open = async (args: string[], prepare?: (page: Page) => Promise<void>): Promise<AppPage> => {
    const browser = await launchChromium(args);
    try {
      const page = await browser.context.newPage();
      const errors: string[] = [];
      page.on('pageerror', (e) => errors.push(e.message));
      await prepare?.(page);
      await page.goto(url);
      return { page, errors, close: browser.close };
    } catch (error) {
      await browser.close();
      throw error;
    }
  };
  return {
    url: () => url,
    // Every test's page must also end without an uncaught exception, whatever else it checks.
    withPage: async (args, test, prepare) => {
      const { page, errors, close } = await open(args, prepare);
      try {
        await test(page);
        expect(errors, 'uncaught exceptions in the page').toEqual([]);
      } finally {
        await close();
      }
    },
  };
}

/**
 * Sets `scale.body` to 0.2 (log2; the slider shows 2^0.2 = 114.9 % of the template's size) from the
 * customizer's "Whole body" group, open from the start, and waits until the body is 2^0.2 taller than
 * in `rest`: its head more than 3 % of the canvas higher. Returns the picture then.
 */
export async function expectTallerFromSlider(page: Page, rest: CanvasPixels): Promise<CanvasPixels> {
  await page.locator('[data-parameter="scale.body"]').fill(String(100 * 2 ** 0.2));
  await expect
    .poll(async () => (await readCanvas(page)).topOfBody(), { timeout: 30_000 })
    .toBeLessThan(rest.topOfBody() - 0.03);
  return expectBodyDrawn(page);
}

/** The served `model.json`, as the app fetches it. */
export async function fetchModelJson(url: string): Promise<ModelJson> {
  const response = await fetch(new URL('models/default/model.json', url));
  if (!response.ok) throw new Error(`model.json: HTTP ${response.status}`);
  return (await response.json()) as ModelJson;
}

/** The parts of `model.json` the e2e tests compare the page with. */
export interface ModelJson {
  joints: { name: string }[];
  lods: { name: string; vertices: number }[];
  learned: { jointLimits?: { lower: string; upper: string } };
  tensors: Record<string, { file: string; dtype: string; shape: number[] }>;
}

/**
 * Switches the level of detail from the customizer's picker; waits until the status line gives the
 * level's vertex count from `model.json` and the canvas shows the body.
 */
export async function switchLevel(page: Page, model: ModelJson, level: string): Promise<void> {
  const lod = model.lods.find((l) => l.name === level);
  if (!lod) throw new Error(`model.json has no level ${level}`);
  await page.getByLabel('level of detail', { exact: true }).selectOption(level);
  const says = `${lod.vertices.toLocaleString('en')} vertices (${level} detail)`;
  await expect.poll(() => statusText(page), { timeout: 60_000 }).toContain(says);
  await expectBodyDrawn(page);
}

/**
 * Switches through `high`, `ultra` and back to `base` (see {@link switchLevel}): each finer level
 * changes more than `changed` pixels of the base picture, and back at base not one pixel differs.
 */
export async function expectLevelSwitching(page: Page, model: ModelJson, changed: number): Promise<void> {
  expect(await statusText(page)).toContain(`${model.lods[0].vertices.toLocaleString('en')} vertices (base detail)`);
  await expectBodyDrawn(page);
  const base = await settledCanvas(page);
  for (const level of ['high', 'ultra']) {
    await switchLevel(page, model, level);
    await expect
      .poll(async () => changedPixels(base, await readCanvas(page)), { timeout: 30_000 })
      .toBeGreaterThan(changed);
  }
  await switchLevel(page, model, 'base');
  await expect.poll(async () => changedPixels(base, await readCanvas(page)), { timeout: 30_000 }).toBe(0);
}

/**
 * The `[J,3]` joint limits from the served model files, in degrees as the pose sliders give them,
 * read with a safetensors reader of its own (8-byte header length, JSON header, little-endian data).
 */
export async function fetchJointLimitsDegrees(
  url: string,
  model: ModelJson,
): Promise<{ lower: number[]; upper: number[] }> {
  const names = model.learned.jointLimits;
  if (!names) throw new Error('model.json has no learned.jointLimits');
  const read = async (tensor: string): Promise<number[]> => {
    const where = model.tensors[tensor];
    if (where?.dtype !== 'F32') throw new Error(`${tensor} is not listed as F32 in model.json`);
    const response = await fetch(new URL(`models/default/${where.file}`, url));
    if (!response.ok) throw new Error(`${where.file}: HTTP ${response.status}`);
    const file = new DataView(await response.arrayBuffer());
    const headerLength = Number(file.getBigUint64(0, true));
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(file.buffer, 8, headerLength)));
    const [start, end] = header[tensor].data_offsets as [number, number];
    const values: number[] = [];
    for (let at = 8 + headerLength + start; at < 8 + headerLength + end; at += 4) {
      values.push((file.getFloat32(at, true) * 180) / Math.PI);
    }
    return values;
  };
  return { lower: await read(names.lower), upper: await read(names.upper) };
}
