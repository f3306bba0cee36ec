import { probeCorrectiveProviders } from '../src/gpu/chooseCorrectiveProvider';
import { OrtGpuCorrectiveMlp } from '../src/gpu/OrtGpuCorrectiveMlp';
import { BodyRig } from '../src/kinematics/BodyRig';
import { Kinematics } from '../src/kinematics/Kinematics';
import { loadOrt } from '../src/kinematics/loadOrt';
import { OrtCorrectiveMlp } from '../src/kinematics/OrtCorrectiveMlp';
import { loadModel, loadModelFile } from '../src/model/loadModel';
import { toModelSource } from '../src/model/toModelSource';
import { makeRandom } from '../tests/support/syntheticSkin';
import { type BenchFact, type BenchRow, type BenchSuite, median } from './types';

/**
 * Median over `batches` of the mean ms per call of `per` awaited calls in a row, after `warm` untimed
 * calls: the page's clock ticks in 0.1 ms (no cross-origin isolation), coarser than one call.
 */
async function timeAsync(batches: number, per: number, warm: number, call: () => Promise<unknown>): Promise<number> {
  for (let i = 0; i < warm; i++) await call();
  const times: number[] = [];
  for (let b = 0; b < batches; b++) {
    const t0 = performance.now();
    for (let i = 0; i < per; i++) await call();
    times.push((performance.now() - t0) / per);
  }
  return median(times);
}

/**
 * Median ms per call of each of `calls`, timed in turn batch by batch (`per` awaited calls a batch,
 * the mean of a batch taken), after one untimed batch of each.
 */
async function interleaved(calls: (() => Promise<unknown>)[], batches: number, per: number): Promise<number[]> {
  const times = calls.map(() => [] as number[]);
  for (let b = -1; b < batches; b++) {
    for (const [k, call] of calls.entries()) {
      const t0 = performance.now();
      for (let i = 0; i < per; i++) await call();
      if (b >= 0) times[k].push((performance.now() - t0) / per);
    }
  }
  return times.map(median);
}

/** ms of one async call. */
async function timeOnce<T>(call: () => Promise<T>): Promise<[T, number]> {
  const t0 = performance.now();
  const value = await call();
  return [value, performance.now() - t0];
}

/** fetch without the HTTP cache, so that every run downloads the file again. */
async function readUncached(url: URL): Promise<ArrayBuffer> {
  const response = await fetch(url, { cache: 'no-store' });
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  return response.arrayBuffer();
}

const maxDiff = (a: Float32Array, b: Float32Array) => {
  let d = 0;
  for (let i = 0; i < a.length; i++) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
};

/**
 * The pose correctives' MLP stage three ways on the default model, one body, side by side in one page:
 * the crate's `CorrectiveMlp` (wasm, what the body uses today), and the shipped `pose_correctives.onnx`
 * in onnxruntime-web on its wasm EP (`OrtCorrectiveMlp`) and on its WebGPU EP on this device
 * (`OrtGpuCorrectiveMlp`, JSEP). Per frame: from a fresh pose's features to h on the CPU side, and to
 * h in a GPU buffer the sparse stage reads with the queue done (the CPU paths `writeBuffer` it). Load:
 * the first session of each build (import, wasm fetch from this server and compile), a further
 * session, the graph's fetch. Also the outputs' largest difference and the `auto` probe's choice.
 */
export async function benchCorrectiveMlp(device: GPUDevice): Promise<BenchSuite> {
  const modelJsonUrl = new URL('/models/default/model.json', location.href);
  const model = await loadModel(modelJsonUrl);
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const pc = model.meta.learned.poseCorrectives;
  const set = source.correctives;
  if (!pc || !set) throw new Error('the default model has no pose correctives');
  const body = BodyRig.create(kinematics, source);
  const rig = body.rig;
  const rnd = makeRandom(3);
  const pose = () => {
    const r = rig.rotations;
    for (let i = 3; i < r.length; i++) r[i] = (rnd() - 0.5) * 0.8;
    rig.update();
  };
  const rows: BenchRow[] = [];
  const facts: BenchFact[] = [];
  const sizes = { jointCount: rig.jointCount, groupCount: pc.groups, outputWidth: pc.outputWidth };
  const graph = model.file(pc.mlp);

  // Load: the first session of each build is cold (its wasm fetched and compiled in this page).
  const crateMs = await timeAsync(5, 1, 0, async () => kinematics.createCorrectiveMlp(set).dispose());
  rows.push({ label: 'load: crate CorrectiveMlp (tables into wasm)', medianMs: crateMs, runs: 5 });
  const graphMs = await timeAsync(5, 1, 0, () =>
    loadModelFile(modelJsonUrl, model.meta, pc.mlp, { read: readUncached }),
  );
  rows.push({ label: `load: fetch + sha256 ${pc.mlp}`, medianMs: graphMs, runs: 5 });
  const [wasm, wasmColdMs] = await timeOnce(async () => OrtCorrectiveMlp.create(await loadOrt('wasm'), graph, sizes));
  rows.push({ label: 'load: ORT wasm EP, import + wasm + 1st session', medianMs: wasmColdMs, runs: 1 });
  const ortWasm = await loadOrt('wasm');
  rows.push({
    label: 'load: ORT wasm EP, another session',
    medianMs: await timeAsync(3, 1, 0, async () => (await OrtCorrectiveMlp.create(ortWasm, graph, sizes)).dispose()),
    runs: 3,
  });
  let gpu: OrtGpuCorrectiveMlp | null = null;
  try {
    const [made, gpuColdMs] = await timeOnce(async () =>
      OrtGpuCorrectiveMlp.create(await loadOrt('webgpu'), device, graph, sizes),
    );
    gpu = made;
    rows.push({ label: 'load: ORT WebGPU EP, import + wasm + 1st session', medianMs: gpuColdMs, runs: 1 });
  } catch (error) {
    facts.push({ label: `ORT WebGPU EP failed: ${String(error).slice(0, 80)}`, value: Number.NaN, unit: '' });
  }

  // Per frame, the CPU paths interleaved batch by batch, so that a busy machine slows them alike.
  const mlp = kinematics.createCorrectiveMlp(set);
  const h = device.createBuffer({
    label: 'bench/h',
    size: mlp.outputs.byteLength,
    usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST,
  });
  // Until h is in a buffer the sparse stage binds and the queue is done, as a frame would wait for it.
  const upload = async (values: Float32Array) => {
    device.queue.writeBuffer(h, 0, values as Float32Array<ArrayBuffer>);
    await device.queue.onSubmittedWorkDone();
  };
  const variants: [string, () => Promise<unknown>][] = [
    ['pose (FK) alone', async () => pose()],
    [
      'to h on the CPU: crate',
      async () => {
        pose();
        mlp.evaluate(rig);
      },
    ],
    [
      'to h on the CPU: ORT wasm EP',
      () => {
        pose();
        return wasm.evaluate(rig);
      },
    ],
    [
      'to h on the GPU: queue round trip alone',
      () => {
        pose();
        return upload(mlp.outputs);
      },
    ],
    [
      'to h on the GPU: crate + writeBuffer',
      () => {
        pose();
        mlp.evaluate(rig);
        return upload(mlp.outputs);
      },
    ],
    [
      'to h on the GPU: ORT wasm EP + writeBuffer',
      async () => {
        pose();
        await wasm.evaluate(rig);
        await upload(wasm.outputs);
      },
    ],
  ];
  const [batches, per] = [15, 40];
  const times = await interleaved(
    variants.map(([, call]) => call),
    batches,
    per,
  );
  const poseOnly = times[0];
  // Every frame row includes a fresh pose (FK); its time alone is subtracted.
  const frame = (label: string, ms: number, runs: number) =>
    rows.push({ label: `frame, ${label}`, medianMs: Math.max(0, ms - poseOnly), runs });
  rows.push({ label: 'frame, pose (FK) alone, subtracted below', medianMs: poseOnly, runs: batches * per });
  variants.forEach(([label], k) => {
    if (k > 0) frame(label, times[k], batches * per);
  });
  h.destroy();
  if (gpu) {
    const g = gpu;
    // Its work takes ~100 ms a run on SwiftShader: a few runs, one per batch.
    frame(
      'to h on the GPU: ORT WebGPU EP into the bound buffer',
      await timeAsync(7, 1, 3, async () => {
        pose();
        await g.evaluate(rig);
        await device.queue.onSubmittedWorkDone();
      }),
      7,
    );
    // Until onnxruntime-web has submitted its work: the main thread's share of that frame (the GPU's
    // idle awaited between runs, untimed).
    const submits: number[] = [];
    for (let r = 0; r < 8; r++) {
      pose();
      const t0 = performance.now();
      await g.evaluate(rig);
      if (r > 0) submits.push(performance.now() - t0);
      await device.queue.onSubmittedWorkDone();
    }
    rows.push({ label: 'frame, ORT WebGPU EP, until submitted (CPU side)', medianMs: median(submits), runs: 7 });
  }

  // Agreement on the last pose, and what `auto` would pick on this adapter.
  pose();
  mlp.evaluate(rig);
  await wasm.evaluate(rig);
  facts.push({ label: 'max |ORT wasm EP − crate| (h)', value: maxDiff(wasm.outputs, mlp.outputs), unit: '' });
  if (gpu) {
    await gpu.evaluate(rig);
    const read = device.createBuffer({
      size: mlp.outputs.byteLength,
      usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ,
    });
    const encoder = device.createCommandEncoder();
    encoder.copyBufferToBuffer(gpu.output, 0, read, 0, mlp.outputs.byteLength);
    device.queue.submit([encoder.finish()]);
    await read.mapAsync(GPUMapMode.READ);
    const onGpu = new Float32Array(read.getMappedRange().slice(0));
    read.destroy();
    facts.push({ label: 'max |ORT WebGPU EP − crate| (h, read back)', value: maxDiff(onGpu, mlp.outputs), unit: '' });
    const probe = await probeCorrectiveProviders(device, wasm, gpu, rig);
    facts.push({
      label: `auto probe picks ${probe.provider}: WebGPU / wasm EP time (${probe.runs} runs)`,
      value: probe.webgpuMs / probe.wasmMs,
      unit: '×',
    });
    await gpu.dispose();
  }
  await wasm.dispose();
  mlp.dispose();
  body.dispose();
  return {
    name: 'correctives-mlp',
    method:
      "Default model pose correctives, MLP stage only, one body: median ms from a fresh pose's features to the " +
      '[G,C] outputs on the CPU (FK time subtracted) or in a GPU buffer with the queue done; onnxruntime-web ' +
      `${ortWasm.env.versions.web}, one thread (wasm EP) and JSEP on this page's device (WebGPU EP); loads from localhost.`,
    rows,
    facts,
  };
}
