import { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { Kinematics } from '../src/kinematics/Kinematics';
import { loadModelProgressive } from '../src/model/loadModel';
import { toModelSource } from '../src/model/toModelSource';
import { type BenchRow, type BenchSuite, median } from './types';

/** fetch without the HTTP cache, so that every run downloads the files again from the server. */
async function readUncached(url: URL): Promise<ArrayBuffer> {
  const response = await fetch(url, { cache: 'no-store' });
  if (!response.ok) throw new Error(`HTTP ${response.status}`);
  return response.arrayBuffer();
}

/**
 * What the viewer does before its first frames, from localhost, as it does it (loadModelProgressive):
 * fetch and validate model.json and model.safetensors (the mean body), then the bases and learned parts
 * (hashes checked; not the ONNX graphs), load the wasm module, upload the model to the GPU. Median of 5
 * uncached runs.
 */
export async function benchLoad(device: GPUDevice): Promise<BenchSuite> {
  const url = new URL('/models/default/model.json', location.href);
  const phases = { core: [] as number[], load: [] as number[], upload: [] as number[], total: [] as number[] };
  for (let run = 0; run < 5; run++) {
    const t0 = performance.now();
    let core = 0;
    const onCore = () => {
      core = performance.now() - t0;
    };
    const [model] = await Promise.all([
      loadModelProgressive(url, { read: readUncached, graphs: false, onCore }),
      Kinematics.load(),
    ]);
    const t1 = performance.now();
    const gpu = new BodyModelGpu(device, toModelSource(model));
    gpu.level('base');
    await device.queue.onSubmittedWorkDone();
    const t2 = performance.now();
    phases.core.push(core);
    phases.load.push(t1 - t0);
    phases.upload.push(t2 - t1);
    phases.total.push(t2 - t0);
    gpu.destroy();
  }
  const rows: BenchRow[] = [
    { label: 'fetch + validate model.json + model.safetensors (mean body)', medianMs: median(phases.core), runs: 5 },
    { label: 'fetch + validate the whole model, load wasm', medianMs: median(phases.load), runs: 5 },
    { label: 'upload to the GPU (base level)', medianMs: median(phases.upload), runs: 5 },
    { label: 'total before the whole body', medianMs: median(phases.total), runs: 5 },
  ];
  return {
    name: 'load',
    method:
      "The default model from the benchmark's own localhost server, HTTP cache off, sha256 of every file checked; " +
      'goal: under 2 s in total.',
    rows,
  };
}
