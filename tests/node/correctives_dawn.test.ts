import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { create, globals } from 'webgpu';
import { uploadBuffer } from '../../src/gpu/ComputeKernel';
import { CorrectivePass } from '../../src/gpu/CorrectivePass';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import type { CorrectiveSet } from '../../src/model/ModelSource';
import { readFloats } from '../support/gpuReadback';
import { makeRandom } from '../support/syntheticSkin';

Object.assign(globalThis, globals);
// Dawn must be created once per process, at module level.
const gpu = create([]);

/** Groups that move overlapping vertex sets, with an output width that is not a multiple of 4. */
function makeSet(vertexCount: number, groups: number, width: number): CorrectiveSet {
  const rnd = makeRandom(17);
  const start = [0];
  const vertices: number[] = [];
  for (let g = 0; g < groups; g++) {
    for (let v = 0; v < vertexCount; v++) if (rnd() < 0.4) vertices.push(v);
    start.push(vertices.length);
  }
  const p = Float32Array.from({ length: vertices.length * 3 * width }, () => rnd() - 0.5);
  return {
    sizes: {
      groupCount: groups,
      neighbourCount: 0,
      hiddenWidth: 0,
      outputWidth: width,
      vertexEntryCount: vertices.length,
    },
    activation: 'relu',
    groupJointStart: new Uint32Array(groups + 1),
    groupJoints: new Uint32Array(0),
    w1: new Float32Array(0),
    b1: new Float32Array(0),
    w2: new Float32Array(0),
    b2: new Float32Array(0),
    groupVertexStart: Uint32Array.from(start),
    groupVertices: Uint32Array.from(vertices),
    p,
  };
}

describe('WGSL pose correctives (sparse stage) on Dawn for Node (SwiftShader)', () => {
  let device: GPUDevice;
  beforeAll(async () => {
    const got = await requestGpuDevice(gpu);
    if (!got.ok) throw new Error(got.message);
    device = got.device;
  });
  afterAll(() => device?.destroy());

  it.each([6, 8])('adds Σ_k P_k h_g(k) to every vertex a group moves (C = %i)', async (C) => {
    const V = 300;
    const G = 3;
    const set = makeSet(V, G, C);
    const rnd = makeRandom(C);
    const h = Float32Array.from({ length: G * C }, () => rnd() * 2 - 1);
    const expressed = Float32Array.from({ length: V * 3 }, () => rnd());
    // The formula as the paper writes it, group by group, in float64.
    const want = Float64Array.from(expressed);
    for (let g = 0; g < G; g++) {
      for (let e = set.groupVertexStart[g]; e < set.groupVertexStart[g + 1]; e++) {
        const v = set.groupVertices[e];
        for (let a = 0; a < 3; a++)
          for (let k = 0; k < C; k++) want[v * 3 + a] += set.p[(e * 3 + a) * C + k] * h[g * C + k];
      }
    }
    const pass = new CorrectivePass(device, set, V);
    expect(pass.paddedWidth).toBe(8);
    const storage = GPUBufferUsage.STORAGE;
    const hBuffer = uploadBuffer(device, 'h', pass.padOutputs(h), storage);
    const inBuffer = uploadBuffer(device, 'expressed', expressed, storage | GPUBufferUsage.COPY_SRC);
    const out = device.createBuffer({
      size: V * 12,
      usage: storage | GPUBufferUsage.COPY_DST | GPUBufferUsage.COPY_SRC,
    });
    const encoder = device.createCommandEncoder();
    encoder.copyBufferToBuffer(inBuffer, 0, out, 0, V * 12);
    const compute = encoder.beginComputePass();
    pass.encode(compute, pass.bindBuffers(hBuffer, inBuffer, out));
    compute.end();
    device.queue.submit([encoder.finish()]);
    const got = await readFloats(device, out, V * 3);
    let worst = 0;
    for (let i = 0; i < V * 3; i++) worst = Math.max(worst, Math.abs(got[i] - want[i]));
    // Measured 2.6e-7 (C = 6) and 2.0e-7 (C = 8); about 10x margin.
    expect(worst).toBeLessThan(2e-6);
    expect(() => pass.padOutputs(h.subarray(1))).toThrow(/expected/);
    for (const b of [hBuffer, inBuffer, out]) b.destroy();
    pass.destroy();
  });
});
