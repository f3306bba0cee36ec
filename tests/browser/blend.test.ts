import { describe, expect, it } from 'vitest';
import { BlendPass } from '../../src/gpu/BlendPass';
import { uploadBuffer } from '../../src/gpu/ComputeKernel';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { readFloats } from '../support/gpuReadback';
import { makeRandom, maxAbsDiff } from '../support/syntheticSkin';

describe('blend shapes kernel in Chromium', () => {
  it('adds a dense and a sparse basis as the literal sums do, within 4e-7', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const device = got.device;
    const rnd = makeRandom(21);
    const V = 2000;
    const template = Float32Array.from({ length: V * 3 }, () => rnd() - 0.5);
    const dense = {
      componentCount: 40,
      rows: Uint32Array.from({ length: V }, (_, i) => i),
      basis: new Float32Array(40 * V * 3),
    };
    for (let i = 0; i < dense.basis.length; i++) dense.basis[i] = (rnd() - 0.5) * 0.01;
    // A sparse basis on every third vertex, listed out of order.
    const sparseRows = Uint32Array.from({ length: Math.floor(V / 3) }, (_, k) => (V - 1 - 3 * k) % V);
    const sparse = { componentCount: 7, rows: sparseRows, basis: new Float32Array(7 * sparseRows.length * 3) };
    for (let i = 0; i < sparse.basis.length; i++) sparse.basis[i] = (rnd() - 0.5) * 0.01;
    const cDense = Float32Array.from({ length: 40 }, (_, n) => (n % 5 === 0 ? 0 : rnd() * 4 - 2));
    const cSparse = Float32Array.from({ length: 7 }, () => rnd());

    const want = Float64Array.from(template);
    for (let n = 0; n < 40; n++) for (let i = 0; i < V * 3; i++) want[i] += cDense[n] * dense.basis[n * V * 3 + i];
    const K = sparseRows.length;
    for (let n = 0; n < 7; n++) {
      for (let k = 0; k < K; k++)
        for (let a = 0; a < 3; a++) want[sparseRows[k] * 3 + a] += cSparse[n] * sparse.basis[(n * K + k) * 3 + a];
    }

    const pass = new BlendPass(device);
    const vertices = uploadBuffer(device, 'vertices', template, GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC);
    const denseGpu = pass.uploadBasis(dense);
    const sparseGpu = pass.uploadBasis(sparse);
    const storage = GPUBufferUsage.STORAGE;
    const encoder = device.createCommandEncoder();
    const compute = encoder.beginComputePass();
    // Coefficient buffers hold N rounded up to 4 floats, zeros past N (7 → 8 for the sparse basis).
    const slots = (c: Float32Array, n: number) => {
      const padded = new Float32Array(n);
      padded.set(c);
      return uploadBuffer(device, 'c', padded, storage);
    };
    expect(sparseGpu.coefficientSlots).toBe(8);
    pass.encode(compute, denseGpu, pass.bindBuffers(slots(cDense, denseGpu.coefficientSlots), vertices));
    pass.encode(compute, sparseGpu, pass.bindBuffers(slots(cSparse, sparseGpu.coefficientSlots), vertices));
    compute.end();
    device.queue.submit([encoder.finish()]);
    // Measured 4.5e-8 (SwiftShader); 10x margin. A basis rounded to f16 on upload gives 1.8e-5.
    expect(maxAbsDiff(await readFloats(device, vertices, V * 3), want)).toBeLessThan(4e-7);
  });
});
