import { SkinningPass } from '../../src/gpu/SkinningPass';
import { readFloats } from './gpuReadback';
import type { SkinProblem } from './syntheticSkin';

/** Runs the WGSL LBS pass on `problem` and reads the `[V,3]` result back. Tests only. */
export async function skinOnGpu(device: GPUDevice, problem: SkinProblem): Promise<Float32Array> {
  const pass = new SkinningPass(device);
  const target = pass.createTarget(problem, GPUBufferUsage.COPY_SRC);
  pass.writeTransforms(target, problem.transforms);
  const encoder = device.createCommandEncoder();
  const compute = encoder.beginComputePass();
  pass.encode(compute, target);
  compute.end();
  device.queue.submit([encoder.finish()]);
  const out = await readFloats(device, target.output, target.vertexCount * 3);
  target.destroy();
  return out;
}
