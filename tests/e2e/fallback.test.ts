import { describe, expect, it } from 'vitest';
import { noWebgpuArgs } from '../support/chromium.mjs';
import {
  expectBodyDrawn,
  expectLevelSwitching,
  expectTallerFromSlider,
  fetchModelJson,
  serveApp,
  waitForBody,
} from './support';

describe('the customizer on the CPU + WebGL fallback (WebGPU off)', () => {
  const app = serveApp();

  it('says in words that WebGPU is missing, draws the body, and a skeletal attribute slider reshapes it', async () => {
    await app.withPage(noWebgpuArgs, async (page) => {
      const notice = page.getByTestId('gpu-unavailable');
      await notice.waitFor({ timeout: 60_000 });
      const text = (await notice.textContent()) ?? '';
      expect(text).toMatch(/cannot start WebGPU/);
      expect(text).toMatch(/--enable-unsafe-webgpu/);
      expect(text).toMatch(/Chrome/);
      expect(text).toMatch(/CPU .*WebGL/);
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      const rest = await expectBodyDrawn(page);
      await expectTallerFromSlider(page, rest);
    });
  });

  it("the level picker switches base, high, ultra and back; the status line gives each level's vertex count", async () => {
    const model = await fetchModelJson(app.url());
    await app.withPage(noWebgpuArgs, async (page) => {
      expect(await waitForBody(page)).toMatch(/evaluated on CPU \(wasm\) \+ WebGL/);
      // Measured 347 (high) and 390 (ultra) pixels changed from base by the smoother surface (SwiftShader,
      // default model); 10x margin.
      await expectLevelSwitching(page, model, 34);
    });
  });
});
