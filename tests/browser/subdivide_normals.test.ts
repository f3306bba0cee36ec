import { beforeAll, describe, expect, it } from 'vitest';
import { uploadBuffer } from '../../src/gpu/ComputeKernel';
import { NormalsPass } from '../../src/gpu/NormalsPass';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { SubdivisionPass } from '../../src/gpu/SubdivisionPass';
import { readFloats } from '../support/gpuReadback';
import { makeBumpyGrid, makeRandomStencil, referenceQuadNormals, referenceSubdivide } from '../support/meshFixtures';
import { makeRandom, maxAbsDiff } from '../support/syntheticSkin';

describe('subdivision and normals kernels in Chromium', () => {
  let device: GPUDevice;
  beforeAll(async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    device = got.device;
  });

  function run(encode: (pass: GPUComputePassEncoder) => void): void {
    const encoder = device.createCommandEncoder();
    const pass = encoder.beginComputePass();
    encode(pass);
    pass.end();
    device.queue.submit([encoder.finish()]);
  }

  it('applies a sparse stencil as the literal product does, within 2e-6', async () => {
    const stencil = makeRandomStencil(1500, 700, 4);
    const rnd = makeRandom(8);
    const coarse = Float32Array.from({ length: 700 * 3 }, () => rnd() - 0.5);
    const pass = new SubdivisionPass(device);
    const gpuStencil = pass.uploadStencil(stencil);
    const input = uploadBuffer(device, 'coarse', coarse, GPUBufferUsage.STORAGE);
    const output = device.createBuffer({ size: 1500 * 12, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
    run((p) => pass.encode(p, gpuStencil, pass.bindBuffers(input, output)));
    const got = await readFloats(device, output, 1500 * 3);
    // Measured 2.3e-7 (SwiftShader); 10x margin.
    expect(maxAbsDiff(got, referenceSubdivide(stencil, coarse))).toBeLessThan(2e-6);
  });

  it('rejects a stencil whose offsets do not match its entries', () => {
    const stencil = makeRandomStencil(10, 10, 1);
    stencil.rowOffsets[10] += 1;
    expect(() => new SubdivisionPass(device).uploadStencil(stencil)).toThrow(/last row offset/);
  });

  it('computes area-weighted quad normals as the literal formula does, within 1e-6', async () => {
    const { positions, quads } = makeBumpyGrid(40, 3);
    const vertexCount = positions.length / 3;
    const pass = new NormalsPass(device);
    // Render vertices: every mesh vertex once, then vertices 5 and 77 again (as at a texture seam).
    const render = Uint32Array.from([...Array.from({ length: vertexCount }, (_, i) => i), 5, 77]);
    const topology = pass.uploadTopology(quads, vertexCount, render);
    const input = uploadBuffer(device, 'positions', positions, GPUBufferUsage.STORAGE);
    const usage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC;
    const outPositions = device.createBuffer({ size: render.length * 12, usage });
    const outNormals = device.createBuffer({ size: render.length * 12, usage });
    run((p) => pass.encode(p, topology, pass.bindBuffers(topology, input, outPositions, outNormals)));
    const normals = await readFloats(device, outNormals, render.length * 3);
    const points = await readFloats(device, outPositions, render.length * 3);
    const want = referenceQuadNormals(positions, quads);
    const expand = (a: ArrayLike<number>) =>
      Float64Array.from(Array.from(render).flatMap((v) => [a[v * 3], a[v * 3 + 1], a[v * 3 + 2]]));
    // Measured 1.1e-7 (SwiftShader); 10x margin.
    expect(maxAbsDiff(normals, expand(want))).toBeLessThan(1e-6);
    expect(maxAbsDiff(points, expand(positions))).toBe(0);
    // Facing +Y: every normal points up, within the bumps' tilt (measured y ≥ 0.993).
    for (let r = 0; r < render.length; r++) expect(normals[r * 3 + 1]).toBeGreaterThan(0.93);
  });

  it('refuses a render vertex beyond the mesh', () => {
    const { positions, quads } = makeBumpyGrid(2, 1);
    expect(() => new NormalsPass(device).uploadTopology(quads, positions.length / 3, Uint32Array.from([0, 9]))).toThrow(
      /beyond 9/,
    );
  });
});
