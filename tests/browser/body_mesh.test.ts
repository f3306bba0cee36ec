import { Color, DirectionalLight, OrthographicCamera, RenderTarget, Scene, WebGPURenderer } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { BodyMesh } from '../../src/scene/BodyMesh';
import { createSkinMaterial, loadSkinMasks } from '../../src/scene/skinMaterial';
import { makeSyntheticModel } from '../support/syntheticModel';

const SIZE = 64;

describe('BodyMesh in a three.js scene', () => {
  it('draws what the GPU evaluated, where the pose puts it, at each level', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const renderer = new WebGPURenderer({ device: got.device });
    await renderer.init();
    const model = new BodyModelGpu(got.device, makeSyntheticModel(5));
    const { material } = createSkinMaterial({ masks: await loadSkinMasks('/assets/skin/') });
    const body = new BodyMesh(model, renderer, material);
    // All joints translate the closed mesh (radius ≈ 0.6) by +0.5 in x and scale it by 0.5.
    const J = 5;
    const g = new Float32Array(J * 16);
    for (let j = 0; j < J; j++) g.set([0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0.5, 0, 0, 1], j * 16);
    const scene = new Scene();
    scene.background = new Color(0x000000);
    scene.add(body);
    const light = new DirectionalLight(0xffffff, 3);
    light.position.set(0, 0, 5);
    scene.add(light);
    const camera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
    camera.position.z = 5;
    const target = new RenderTarget(SIZE, SIZE);
    renderer.setRenderTarget(target);

    for (const level of ['base', 'high'] as const) {
      // A level starts from zero inputs (the body's backend pushes its parameters again).
      body.setLevel(level);
      body.setSkinTransforms(g);
      renderer.render(scene, camera);
      const px = (await renderer.readRenderTargetPixelsAsync(target, 0, 0, SIZE, SIZE)) as Uint8Array;
      const lit = (x: number, y: number) => px[(y * SIZE + x) * 4] > 40;
      // Body centre at x = +0.5 → pixel 48; the rest pose (scale 1, at 0) would cover the centre.
      expect(lit(48, 32)).toBe(true);
      expect(lit(20, 32)).toBe(false);
      expect(lit(48, 4)).toBe(false);
      // Skin, not grey: red above green above blue.
      const i = (32 * SIZE + 48) * 4;
      expect(px[i]).toBeGreaterThan(px[i + 1]);
      expect(px[i + 1]).toBeGreaterThan(px[i + 2]);
    }
    body.dispose();
    model.destroy();
    renderer.dispose();
  });
});
