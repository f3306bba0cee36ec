import * as ort from 'onnxruntime-web/webgpu';
import { BodyRig } from '../src/kinematics/BodyRig';
import { Kinematics } from '../src/kinematics/Kinematics';
import { loadModel } from '../src/model/loadModel';
import { toModelSource } from '../src/model/toModelSource';
import { makeRandom } from '../tests/support/syntheticSkin';
import { type BenchFact, type BenchRow, type BenchSuite, median } from './types';

// onnxruntime-web loads its own wasm; the dev server serves it from node_modules (same origin).
ort.env.wasm.wasmPaths = '/node_modules/onnxruntime-web/dist/';
ort.env.wasm.numThreads = 1;

/** Median ms per call of an async `call`, after `warm` untimed calls. */
async function timeAsync(runs: number, warm: number, call: () => Promise<void>): Promise<number> {
  for (let i = 0; i < warm; i++) await call();
  const times: number[] = [];
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now();
    await call();
    times.push(performance.now() - t0);
  }
  return median(times);
}

/**
 * The pose correctives' MLP stage three ways on the default model, each from the rig's pose features
 * of a fresh random pose to the `[G,C]` outputs in JavaScript memory: the wasm `CorrectiveMlp` (what
 * the body uses), and the shipped `pose_correctives.onnx` in onnxruntime-web on its wasm and its
 * WebGPU execution providers. Also their largest output difference.
 */
export async function benchCorrectiveMlp(): Promise<BenchSuite> {
  const model = await loadModel(new URL('/models/default/model.json', location.href));
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const pc = model.meta.learned.poseCorrectives as { mlp: string } | null;
  if (!pc || !source.correctives) throw new Error('the default model has no pose correctives');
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
  const mlp = kinematics.createCorrectiveMlp(source.correctives);
  // Batches of 200 calls: a single call is below the browser clock's resolution.
  const batched = (call: () => void) => {
    for (let i = 0; i < 200; i++) call();
    const times: number[] = [];
    for (let r = 0; r < 15; r++) {
      const t0 = performance.now();
      for (let i = 0; i < 200; i++) call();
      times.push((performance.now() - t0) / 200);
    }
    return median(times);
  };
  const poseOnly = batched(pose);
  const ours = batched(() => {
    pose();
    mlp.evaluate(rig);
  });
  rows.push({ label: 'corrective MLP stage, wasm CorrectiveMlp', medianMs: Math.max(0, ours - poseOnly), runs: 15 });
  const bytes = new Uint8Array(model.file(pc.mlp));
  const J = rig.jointCount;
  for (const provider of ['wasm', 'webgpu'] as const) {
    try {
      const session = await ort.InferenceSession.create(bytes, { executionProviders: [provider] });
      const input = session.inputNames[0];
      let out: Float32Array = new Float32Array(0);
      const run = async () => {
        pose();
        const feeds = { [input]: new ort.Tensor('float32', rig.poseFeatures.slice(), [1, J, 6]) };
        const result = await session.run(feeds);
        out = (await result[session.outputNames[0]].getData()) as Float32Array;
      };
      const t = await timeAsync(50, 10, run);
      rows.push({
        label: `corrective MLP stage, onnxruntime-web ${provider}`,
        medianMs: Math.max(0, t - poseOnly),
        runs: 50,
      });
      mlp.evaluate(rig);
      if (out.length !== mlp.outputs.length) {
        throw new Error(`${out.length} outputs, the model has ${mlp.outputs.length}`);
      }
      let diff = 0;
      for (let i = 0; i < out.length; i++) diff = Math.max(diff, Math.abs(out[i] - mlp.outputs[i]));
      facts.push({ label: `max |onnxruntime-web ${provider} − wasm CorrectiveMlp|`, value: diff, unit: '' });
      await session.release();
    } catch (error) {
      facts.push({
        label: `onnxruntime-web ${provider} failed: ${String(error).slice(0, 80)}`,
        value: Number.NaN,
        unit: '',
      });
    }
  }
  mlp.dispose();
  body.dispose();
  return {
    name: 'correctives-mlp',
    method:
      "Default model pose correctives, MLP stage only, one body: median ms per evaluation from the rig's pose " +
      'features to the [G,C] outputs on the CPU side, FK time subtracted; onnxruntime-web 1.31.1, one thread.',
    rows,
    facts,
  };
}
