import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { create, globals } from 'webgpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { skinOnGpu } from '../support/skinOnGpu';
import { makeSkinProblem, maxAbsDiff } from '../support/syntheticSkin';

Object.assign(globalThis, globals);
// Dawn must be created once per process, at module level.
const gpu = create([]);

describe('WGSL skinning on Dawn for Node (SwiftShader)', () => {
  let device: GPUDevice;
  let kinematics: Kinematics;
  beforeAll(async () => {
    const got = await requestGpuDevice(gpu);
    if (!got.ok) throw new Error(got.message);
    device = got.device;
    kinematics = await Kinematics.load();
  });
  afterAll(() => device?.destroy());

  it('matches the wasm CPU skinning within 2e-6 m', async () => {
    const p = makeSkinProblem(3001, 77, 5);
    const gpuOut = await skinOnGpu(device, p);
    const b = kinematics.createSkinningBuffers(3001, 77);
    b.rest.view.set(p.rest);
    b.joints.view.set(p.joints);
    b.weights.view.set(p.weights);
    b.transforms.view.set(p.transforms);
    kinematics.skinPositions(b);
    // Measured 2.4e-7 m (f32); 10x margin.
    expect(maxAbsDiff(gpuOut, b.out.view)).toBeLessThan(2e-6);
  });
});
