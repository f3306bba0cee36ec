import { describe, expect, it } from 'vitest';
import { noWebgpuArgs } from '../support/chromium.mjs';
import { expectBodyDrawn, expectLevelSwitching, fetchModelJson, readCanvas, serveApp, waitForBody } from './support';

describe('the customizer on the CPU + WebGL fallback (WebGPU off)', () => {
  const app = serveApp();

  it('says in words that WebGPU is missing, draws the body, and a skeletal attribute slider reshapes it', async () => {
    const { page, errors, close } = await app.open(noWebgpuArgs);
    try {
      const notice = page.getByTestId('gpu-unavailable');
      await notice.waitFor({ timeout: 60_000 });
      const text = (await notice.textContent()) ?? '';
      expect(text).toMatch(/cannot start WebGPU/);
      expect(text).toMatch(/--enable-unsafe-webgpu/);
      expect(text).toMatch(/Chrome/);
      expect(text).toMatch(/CPU .*WebGL/);
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      const rest = await expectBodyDrawn(page);
      await page.getByText('Skeletal attributes').click();
      await page.getByLabel('scale.body', { exact: true }).fill('0.2');
      // 2^0.2 taller: the head rises by more than 3 % of the canvas.
      await expect
        .poll(async () => (await readCanvas(page)).topOfBody(), { timeout: 20_000 })
        .toBeLessThan(rest.topOfBody() - 0.03);
      await expectBodyDrawn(page);
      expect(errors).toEqual([]);
    } finally {
      await close();
    }
  });

  it("the level picker switches base, high, ultra and back; the status line gives each level's vertex count", async () => {
    const model = await fetchModelJson(app.url());
    const { page, errors, close } = await app.open(noWebgpuArgs);
    try {
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      // Measured 347 (high) and 390 (ultra) pixels changed from base by the smoother surface (SwiftShader,
      // default model); 10x margin.
      await expectLevelSwitching(page, model, 34);
      expect(errors).toEqual([]);
    } finally {
      await close();
    }
  });
});
