import { uploadBuffer } from '../src/gpu/ComputeKernel';
import { SkinningPass } from '../src/gpu/SkinningPass';
import { Kinematics } from '../src/kinematics/Kinematics';
import { makeSkinProblem } from '../tests/support/syntheticSkin';
import { type BenchRow, type BenchSuite, median } from './types';

/** Vertex counts of the model's three levels of detail (base, high, ultra). */
export const LOD_VERTEX_COUNTS = [13380, 53514, 214050];
const JOINTS = 77;

async function timeGpu(device: GPUDevice, vertices: number, runs: number): Promise<BenchRow> {
  const problem = makeSkinProblem(vertices, JOINTS, vertices);
  const pass = new SkinningPass(device);
  const influences = pass.uploadInfluences(problem);
  const storage = GPUBufferUsage.STORAGE;
  const rest = uploadBuffer(device, 'rest', problem.rest, storage);
  const transforms = uploadBuffer(device, 'transforms', problem.transforms, storage);
  const output = device.createBuffer({ size: problem.rest.byteLength, usage: storage });
  const io = pass.bindBuffers(rest, transforms, output);
  const timestamps = device.features.has('timestamp-query');
  const querySet = timestamps ? device.createQuerySet({ type: 'timestamp', count: 2 }) : null;
  const resolve = device.createBuffer({ size: 16, usage: GPUBufferUsage.QUERY_RESOLVE | GPUBufferUsage.COPY_SRC });
  const readback = device.createBuffer({ size: 16, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const wall: number[] = [];
  const gpu: number[] = [];
  for (let r = -3; r < runs; r++) {
    // A new pose every evaluation, as in an animation: the transforms upload is part of the cost.
    problem.transforms[12] = r * 1e-3;
    const t0 = performance.now();
    device.queue.writeBuffer(transforms, 0, problem.transforms);
    const encoder = device.createCommandEncoder();
    const compute = encoder.beginComputePass(
      querySet ? { timestampWrites: { querySet, beginningOfPassWriteIndex: 0, endOfPassWriteIndex: 1 } } : {},
    );
    pass.encode(compute, influences, io);
    compute.end();
    if (querySet) {
      encoder.resolveQuerySet(querySet, 0, 2, resolve, 0);
      encoder.copyBufferToBuffer(resolve, 0, readback, 0, 16);
    }
    device.queue.submit([encoder.finish()]);
    await device.queue.onSubmittedWorkDone();
    const t1 = performance.now();
    if (querySet) {
      await readback.mapAsync(GPUMapMode.READ);
      const [begin, end] = new BigUint64Array(readback.getMappedRange());
      if (r >= 0) gpu.push(Number(end - begin) / 1e6);
      readback.unmap();
    }
    if (r >= 0) wall.push(t1 - t0);
  }
  for (const b of [rest, transforms, output]) b.destroy();
  influences.destroy();
  querySet?.destroy();
  resolve.destroy();
  readback.destroy();
  return {
    label: 'WGSL LBS, 8 influences',
    vertices,
    medianMs: median(wall),
    gpuMedianMs: gpu.length ? median(gpu) : undefined,
    runs,
  };
}

function timeWasm(kinematics: Kinematics, vertices: number, runs: number): BenchRow {
  const problem = makeSkinProblem(vertices, JOINTS, vertices);
  const b = kinematics.createSkinningBuffers(vertices, JOINTS);
  b.rest.view.set(problem.rest);
  b.joints.view.set(problem.joints);
  b.weights.view.set(problem.weights);
  const times: number[] = [];
  for (let r = -3; r < runs; r++) {
    problem.transforms[12] = r * 1e-3;
    const t0 = performance.now();
    b.transforms.view.set(problem.transforms);
    kinematics.skinPositions(b);
    if (r >= 0) times.push(performance.now() - t0);
  }
  for (const buffer of [b.rest, b.joints, b.weights, b.transforms, b.out]) kinematics.free(buffer);
  return { label: 'wasm LBS, 8 influences (1 thread)', vertices, medianMs: median(times), runs };
}

/** Skinning benchmark: the WGSL pass at every level of detail, with the wasm CPU path beside it. */
export async function benchSkinning(device: GPUDevice): Promise<BenchSuite> {
  const kinematics = await Kinematics.load();
  const rows: BenchRow[] = [];
  for (const v of LOD_VERTEX_COUNTS) rows.push(await timeGpu(device, v, v > 100_000 ? 15 : 30));
  for (const v of LOD_VERTEX_COUNTS) rows.push(timeWasm(kinematics, v, v > 100_000 ? 15 : 30));
  return {
    name: 'skinning',
    method:
      'Synthetic mesh, 77 joints, 8 random influences per vertex; one dispatch per evaluation with a fresh ' +
      'transform upload; wall = writeBuffer..onSubmittedWorkDone, gpu = timestamp queries around the pass.',
    rows,
  };
}
