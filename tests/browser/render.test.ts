import {
  BoxGeometry,
  Color,
  Mesh,
  MeshBasicNodeMaterial,
  OrthographicCamera,
  RenderTarget,
  Scene,
  WebGPURenderer,
} from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';

const SIZE = 64;

describe('three.js WebGPURenderer in Chromium', () => {
  it('draws a box where the camera says it is', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const canvas = document.createElement('canvas');
    canvas.width = SIZE;
    canvas.height = SIZE;
    document.body.append(canvas);
    const renderer = new WebGPURenderer({ canvas, device: got.device });
    await renderer.init();
    expect((renderer.backend as { isWebGPUBackend?: boolean }).isWebGPUBackend).toBe(true);

    const scene = new Scene();
    scene.background = new Color(0x000000);
    // The camera sees x, y in [-1, 1]; the box covers x in [-1, 0] (left half), y in [-0.5, 0.5].
    const camera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
    camera.position.z = 5;
    const box = new Mesh(new BoxGeometry(1, 1, 1), new MeshBasicNodeMaterial({ color: 0xff0000 }));
    box.position.x = -0.5;
    scene.add(box);

    const target = new RenderTarget(SIZE, SIZE);
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const pixels = (await renderer.readRenderTargetPixelsAsync(target, 0, 0, SIZE, SIZE)) as Uint8Array;
    const at = (x: number, y: number) => Array.from(pixels.slice((y * SIZE + x) * 4, (y * SIZE + x) * 4 + 3));
    let red = 0;
    for (let i = 0; i < SIZE * SIZE; i++) if (pixels[i * 4] > 200 && pixels[i * 4 + 1] < 50) red++;
    // The box fills a quarter of the frame, x in [0, 32), y in [16, 48): its edges lie on pixel
    // boundaries, so rasterisation covers exactly those pixels.
    expect(red).toBe((SIZE * SIZE) / 4);
    expect(at(16, 32)).toEqual([255, 0, 0]);
    expect(at(48, 32)).toEqual([0, 0, 0]);
    expect(at(16, 4)).toEqual([0, 0, 0]);

    // And to the canvas itself: the drawing must reach the page, not only an offscreen target.
    renderer.setRenderTarget(null);
    const copy = document.createElement('canvas');
    copy.width = SIZE;
    copy.height = SIZE;
    const ctx = copy.getContext('2d');
    if (!ctx) throw new Error('no 2d context');
    // A WebGPU canvas keeps its picture only until it is presented, so copy it in the same task.
    renderer.render(scene, camera);
    ctx.drawImage(canvas, 0, 0);
    expect(Array.from(ctx.getImageData(16, 32, 1, 1).data)).toEqual([255, 0, 0, 255]);
    expect(Array.from(ctx.getImageData(48, 32, 1, 1).data)).toEqual([0, 0, 0, 255]);
    renderer.dispose();
  });
});
