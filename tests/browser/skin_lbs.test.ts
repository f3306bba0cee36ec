import { beforeAll, describe, expect, it } from 'vitest';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { skinOnGpu } from '../support/skinOnGpu';
import { makeSkinProblem, maxAbsDiff, referenceSkin } from '../support/syntheticSkin';

describe('WGSL skinning in Chromium', () => {
  let device: GPUDevice;
  beforeAll(async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    device = got.device;
  });

  it('runs on a WebGPU adapter', () => {
    expect(device.limits.maxStorageBuffersPerShaderStage).toBeGreaterThanOrEqual(4);
  });

  it('matches the wasm CPU skinning and the literal formula within 1.5e-6 m', async () => {
    const p = makeSkinProblem(4099, 77, 9);
    const gpuOut = await skinOnGpu(device, p);
    const kinematics = await Kinematics.load();
    const b = kinematics.createSkinningBuffers(4099, 77);
    b.rest.view.set(p.rest);
    b.joints.view.set(p.joints);
    b.weights.view.set(p.weights);
    b.transforms.view.set(p.transforms);
    kinematics.skinPositions(b);
    // Measured 1.8e-7 m against either (SwiftShader, f32 rounding); 10x margin.
    expect(maxAbsDiff(gpuOut, b.out.view)).toBeLessThan(1.5e-6);
    expect(maxAbsDiff(gpuOut, referenceSkin(p))).toBeLessThan(1.5e-6);
  });
});
