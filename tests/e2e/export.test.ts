/**
 * The Export menu in the served app: GLB downloads a file whose vertices (distinct positions) and
 * joints match the body the viewer shows, and PNG downloads a picture of the canvas.
 */
import { readFile } from 'node:fs/promises';
import type { Page } from 'playwright-core';
import { describe, expect, it } from 'vitest';
import { readAccessor, readGltf } from '../node/gltfFile';
import { webgpuArgs } from '../support/chromium.mjs';
import { fetchModelJson, serveApp, waitForBody } from './support';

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
      const png = await downloadOf(page, 'export-png');
      expect(Array.from(png.subarray(1, 4))).toEqual([0x50, 0x4e, 0x47]);
      expect(await page.getByTestId('export-error').count()).toBe(0);
    });
  });
});
