import { describe, expect, it } from 'vitest';
import { webgpuArgs } from '../support/chromium.mjs';
import { expectBodyDrawn, serveApp, statusText, waitForBody } from './support';

describe('the app as `npm start` serves it', () => {
  const app = serveApp();

  it('starts the WebGPU viewer, draws the body, hands its correctives to onnxruntime-web and asks nothing of other origins', async () => {
    const foreign: string[] = [];
    await app.withPage(
      webgpuArgs,
      async (page) => {
        const status = await waitForBody(page);
        expect(await page.getByTestId('gpu-unavailable').count()).toBe(0);
        expect(status).toMatch(/evaluated on WebGPU/);
        expect(status).not.toMatch(/failed|lost|could not/i);
        await expectBodyDrawn(page);
        // onnxruntime-web and its wasm come from the app's own origin after the whole model is in.
        await expect
          .poll(() => statusText(page), { timeout: 60_000 })
          .toMatch(/correctives' MLP on onnxruntime-web \((wasm|webgpu)\)/);
        await expectBodyDrawn(page);
        expect(foreign).toEqual([]);
      },
      async (page) => {
        const origin = new URL(app.url()).origin;
        page.on('request', (r) => {
          const u = r.url();
          if (!u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
        });
      },
    );
  });
});
