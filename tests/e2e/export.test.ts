/**
 * The Export menu in the served app: GLB downloads a file whose vertices (distinct positions) and
 * joints match the body the viewer shows, and PNG downloads a picture of the canvas.
 */
import { readFile } from 'node:fs/promises';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { readAccessor, readGltf } from '../node/gltfFile';
import { webgpuArgs } from '../support/chromium.mjs';
import { decodePng } from './png';
import { BACKGROUND, fetchModelJson, serveApp, waitForBody } from './support';

async function downloadOf(page: Page, testId: string): Promise<Uint8Array> {
  const [download] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByTestId(testId).click(),
  ]);
  const path = await download.path();
  return new Uint8Array(await readFile(path));
}

describe('the Export menu', () => {
  const app = serveApp();

  it('downloads a GLB with the viewer body’s vertices and joints, and a PNG of the canvas', async () => {
    const model = await fetchModelJson(app.url());
    await app.withPage(webgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on WebGPU/);
      await page.getByTestId('export-menu').locator('summary').click();
      const status = (await page.getByTestId('viewer-status').textContent()) ?? '';
      const vertices = Number(/([\d,]+) vertices/.exec(status)?.[1].replaceAll(',', ''));
      const glb = readGltf(await downloadOf(page, 'export-glb'));
      const prim = glb.json.meshes[0].primitives[0];
      const positions = readAccessor(glb, prim.attributes.POSITION);
      // Render vertices repeat a mesh vertex along texture seams, at the same position.
      const distinct = new Set<string>();
      for (let i = 0; i < positions.length; i += 3)
        distinct.add(`${positions[i]},${positions[i + 1]},${positions[i + 2]}`);
      expect(distinct.size).toBe(vertices);
      expect(glb.json.skins[0].joints.length).toBe(model.joints.length);
      expect(glb.json.skins[0].joints.map((n) => glb.json.nodes[n].name)).toEqual(model.joints.map((j) => j.name));
      // The screenshot is a drawn frame, not an empty canvas (transparent black): the scene's
      // background fills part of it and the body and floor the rest.
      const png = decodePng(await downloadOf(page, 'export-png'));
      let background = 0;
      for (let i = 0; i < png.data.length; i += 4) {
        if ([0, 1, 2].every((k) => Math.abs(png.data[i + k] - BACKGROUND[k]) <= 2)) background++;
      }
      const share = background / (png.width * png.height);
      console.log(`PNG ${png.width}×${png.height}, ${(share * 100).toFixed(1)} % background`);
      expect(share).toBeGreaterThan(0.1);
      expect(share).toBeLessThan(0.98);
      expect(await page.getByTestId('export-error').count()).toBe(0);
    });
  });
});
