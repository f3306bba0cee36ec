import { uploadBuffer } from '../../src/gpu/ComputeKernel';
import { SkinningPass } from '../../src/gpu/SkinningPass';
import { readFloats } from './gpuReadback';
import type { SkinProblem } from './syntheticSkin';

/** Runs the WGSL LBS pass on `problem` and reads the `[V,3]` result back. Tests only. */
export async function skinOnGpu(device: GPUDevice, problem: SkinProblem): Promise<Float32Array> {
  const pass = new SkinningPass(device);
  const influences = pass.uploadInfluences(problem);
  const storage = GPUBufferUsage.STORAGE;
  const rest = uploadBuffer(device, 'rest', problem.rest, storage);
  const transforms = uploadBuffer(device, 'transforms', problem.transforms, storage);
  const output = device.createBuffer({ size: problem.rest.byteLength, usage: storage | GPUBufferUsage.COPY_SRC });
  const encoder = device.createCommandEncoder();
  const compute = encoder.beginComputePass();
  pass.encode(compute, influences, pass.bindBuffers(rest, transforms, output));
  compute.end();
  device.queue.submit([encoder.finish()]);
  const out = await readFloats(device, output, problem.rest.length);
  for (const b of [rest, transforms, output]) b.destroy();
  influences.destroy();
  return out;
}
