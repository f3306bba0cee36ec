import {
  BufferAttribute,
  BufferGeometry,
  Color,
  Mesh,
  MeshBasicNodeMaterial,
  OrthographicCamera,
  RenderTarget,
  Scene,
  WebGPURenderer,
} from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { bindVertexBuffer } from '../../src/gpu/bindVertexBuffer';
import { uploadBuffer } from '../../src/gpu/ComputeKernel';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { SkinningPass } from '../../src/gpu/SkinningPass';

const SIZE = 64;

describe('drawing compute output with three.js', () => {
  it('draws a quad whose vertices only a WGSL pass has written', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const device = got.device;
    const renderer = new WebGPURenderer({ device });
    await renderer.init();

    // A unit quad around the origin, one joint, skinned by a translation of +0.5 in x.
    const rest = new Float32Array([-0.25, -0.25, 0, 0.25, -0.25, 0, 0.25, 0.25, 0, -0.25, 0.25, 0]);
    const joints = new Uint8Array(4 * 8);
    const weights = new Float32Array(4 * 8);
    for (let v = 0; v < 4; v++) weights[v * 8] = 1;
    const pass = new SkinningPass(device);
    const influences = pass.uploadInfluences({ joints, weights, jointCount: 1 });
    const translate = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, 1]);
    const output = device.createBuffer({ size: 48, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.VERTEX });
    const io = pass.bindBuffers(
      uploadBuffer(device, 'rest', rest, GPUBufferUsage.STORAGE),
      uploadBuffer(device, 'transforms', translate, GPUBufferUsage.STORAGE),
      output,
    );
    const encoder = device.createCommandEncoder();
    const compute = encoder.beginComputePass();
    pass.encode(compute, influences, io);
    compute.end();
    device.queue.submit([encoder.finish()]);

    const geometry = new BufferGeometry();
    // The CPU copy keeps the rest pose: if three.js uploaded it, the quad would sit at the centre.
    const position = new BufferAttribute(rest.slice(), 3);
    geometry.setAttribute('position', position);
    geometry.setIndex([0, 1, 2, 0, 2, 3]);
    bindVertexBuffer(renderer, position, output);
    const mesh = new Mesh(geometry, new MeshBasicNodeMaterial({ color: 0x00ff00 }));
    mesh.frustumCulled = false;
    const scene = new Scene();
    scene.background = new Color(0x000000);
    scene.add(mesh);
    const camera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 10);
    camera.position.z = 5;

    const rt = new RenderTarget(SIZE, SIZE);
    renderer.setRenderTarget(rt);
    renderer.render(scene, camera);
    const px = (await renderer.readRenderTargetPixelsAsync(rt, 0, 0, SIZE, SIZE)) as Uint8Array;
    const green = (x: number, y: number) => px[(y * SIZE + x) * 4 + 1] > 200;
    // Skinned quad spans x in [0.25, 0.75] → pixels [40, 56); the rest pose would cover [24, 40).
    expect(green(48, 32)).toBe(true);
    expect(green(32, 32)).toBe(false);
    expect(() =>
      bindVertexBuffer(renderer, position, device.createBuffer({ size: 48, usage: GPUBufferUsage.VERTEX })),
    ).toThrow(/already uploaded/);
    renderer.dispose();
  });
});
