/**
 * The corrective MLP in onnxruntime-web in Chromium (SwiftShader WebGPU), against the crate's
 * `CorrectiveMlp` on the shared fixture poses: the WebGPU EP on the app's own device writing h into the
 * buffer the sparse WGSL stage binds (read back, and through `BodyEvaluator` to the drawn positions),
 * and the wasm EP. onnxruntime-web's files come from this page's origin (`/ort/`, the vite plugin);
 * `loadOrtCorrectives` picks a provider and remembers its probe.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import type { CorrectivePass } from '../../src/gpu/CorrectivePass';
import { loadOrtCorrectives } from '../../src/gpu/loadOrtCorrectives';
import { OrtGpuCorrectiveMlp } from '../../src/gpu/OrtGpuCorrectiveMlp';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { createLimitedRig } from '../../src/kinematics/BodyRig';
import type { CorrectiveMlp } from '../../src/kinematics/CorrectiveMlp';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadOrt } from '../../src/kinematics/loadOrt';
import { OrtCorrectiveMlp } from '../../src/kinematics/OrtCorrectiveMlp';
import { ORT_DIR } from '../../src/kinematics/ortFiles';
import type { Rig } from '../../src/kinematics/Rig';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { correctivePoses } from '../support/correctivePoses';
import { readFloats } from '../support/gpuReadback';
import { evaluateOnGpu } from '../support/referenceBody';
import { maxAbsDiff } from '../support/syntheticSkin';

// The bound on h. Measured here: 0 for both EPs on every pose (float32 in the same order).
const BOUND = 1e-6;
const MODEL_JSON = new URL('/models/default/model.json', location.href);

describe('corrective MLP in onnxruntime-web in Chromium', () => {
  let device: GPUDevice;
  let model: AtlasModel;
  let gpuModel: BodyModelGpu;
  let pass: CorrectivePass;
  let rig: Rig;
  let crate: CorrectiveMlp;
  let graph: ArrayBuffer;
  beforeAll(async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    device = got.device;
    model = await loadModel(MODEL_JSON);
    const kinematics = await Kinematics.load();
    const source = toModelSource(model);
    if (!source.correctives) throw new Error('the default model has no pose correctives');
    gpuModel = new BodyModelGpu(device, source);
    pass = gpuModel.correctives as CorrectivePass;
    rig = createLimitedRig(kinematics, source);
    crate = kinematics.createCorrectiveMlp(source.correctives);
    graph = model.file(model.meta.learned.poseCorrectives?.mlp ?? '');
  });
  afterAll(() => {
    crate?.dispose();
    rig?.dispose();
    gpuModel?.destroy();
    device?.destroy();
  });

  const sizes = () => ({ jointCount: rig.jointCount, groupCount: pass.groupCount, outputWidth: pass.outputWidth });
  const pose = (rotations: Float32Array) => {
    rig.rotations.set(rotations);
    rig.update();
    crate.evaluate(rig);
  };

  it(`WebGPU EP on the app's device writes the crate's h (within ${BOUND}) into the buffer the WGSL stage binds`, async () => {
    const ort = await loadOrt('webgpu');
    const mlp = await OrtGpuCorrectiveMlp.create(ort, device, graph, sizes());
    expect(await ort.env.webgpu.device).toBe(device);
    expect(mlp.fits(pass)).toBe(true);
    let worst = 0;
    let largest = 0;
    for (const rotations of correctivePoses(rig.jointCount)) {
      pose(rotations);
      expect(await mlp.evaluate(rig)).toBe(true);
      const h = await readFloats(device, mlp.output, pass.groupCount * pass.outputWidth);
      worst = Math.max(worst, maxAbsDiff(h, crate.outputs));
      for (const v of crate.outputs) largest = Math.max(largest, Math.abs(v));
    }
    console.log(`max |ORT WebGPU − crate| ${worst.toExponential(2)} (|h| up to ${largest.toFixed(3)})`);
    expect(largest).toBeGreaterThan(0.05);
    expect(worst).toBeLessThan(BOUND);

    // Through the sparse stage: the EP's buffer bound as h against the crate's h uploaded, same pose.
    const transforms = rig.skinningTransforms.slice();
    const fromOrt = new BodyEvaluator(gpuModel, 'base', GPUBufferUsage.COPY_SRC);
    const fromCrate = new BodyEvaluator(gpuModel, 'base', GPUBufferUsage.COPY_SRC);
    const withoutH = new BodyEvaluator(gpuModel, 'base', GPUBufferUsage.COPY_SRC);
    for (const body of [fromOrt, fromCrate, withoutH]) body.setSkinTransforms(transforms);
    fromOrt.bindCorrectiveOutputBuffer(mlp.output);
    fromCrate.setCorrectiveOutputs(crate.outputs);
    const [a, b, zero] = [await evaluateOnGpu(fromOrt), await evaluateOnGpu(fromCrate), await evaluateOnGpu(withoutH)];
    expect(fromOrt.lastStages).toContain('correctives');
    const drawn = maxAbsDiff(a.positions, b.positions);
    console.log(`drawn positions, ORT h vs crate h: ${drawn.toExponential(2)} m`);
    expect(drawn).toBeLessThan(BOUND);
    // The correctives move the body, so the agreement above is not two empty stages agreeing.
    expect(maxAbsDiff(b.positions, zero.positions)).toBeGreaterThan(1e-3);

    // A new pose reaches the stage through the same binding once marked written.
    pose(correctivePoses(rig.jointCount)[1]);
    await mlp.evaluate(rig);
    fromOrt.correctiveOutputsWritten();
    fromCrate.setCorrectiveOutputs(crate.outputs);
    const [a2, b2] = [await evaluateOnGpu(fromOrt), await evaluateOnGpu(fromCrate)];
    expect(fromOrt.lastStages).toContain('correctives');
    expect(maxAbsDiff(a2.positions, b2.positions)).toBeLessThan(BOUND);
    expect(maxAbsDiff(a2.positions, a.positions)).toBeGreaterThan(1e-3);
    for (const body of [fromOrt, fromCrate, withoutH]) body.destroy(true);
    await mlp.dispose();
  });

  it(`wasm EP gives the crate's h within ${BOUND}`, async () => {
    const ort = await loadOrt('wasm');
    const mlp = await OrtCorrectiveMlp.create(ort, graph, sizes());
    let worst = 0;
    for (const rotations of correctivePoses(rig.jointCount)) {
      pose(rotations);
      expect(await mlp.evaluate(rig)).toBe(true);
      worst = Math.max(worst, maxAbsDiff(mlp.outputs, crate.outputs));
    }
    console.log(`max |ORT wasm (browser) − crate| ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(BOUND);
    await mlp.dispose();
  });

  it('fetched every onnxruntime-web file from this origin', () => {
    const resources = performance.getEntriesByType('resource').map((e) => new URL(e.name));
    const ortFiles = resources.filter((u) => u.pathname.includes(`/${ORT_DIR}`));
    expect(ortFiles.map((u) => u.pathname.split('/').pop()).sort()).toEqual(
      expect.arrayContaining(['ort-wasm-simd-threaded.jsep.wasm', 'ort-wasm-simd-threaded.wasm']),
    );
    for (const u of resources) expect(u.origin, u.href).toBe(location.origin);
  });

  it('auto: probes both providers once, then loads only the one remembered for this adapter', async () => {
    const store = new Map<string, string>();
    const storage = {
      getItem: (k: string) => store.get(k) ?? null,
      setItem: (k: string, v: string) => store.set(k, v),
    };
    const options = { modelJsonUrl: MODEL_JSON, meta: model.meta, rig, device, pass, graph, storage };
    const first = await loadOrtCorrectives({ ...options, provider: 'auto' });
    const probe = first.probe;
    expect(probe).not.toBeNull();
    console.log(
      `probe: wasm ${probe?.wasmMs.toFixed(3)} ms, WebGPU ${probe?.webgpuMs.toFixed(3)} ms → ${probe?.provider}`,
    );
    expect(first.correctives.provider).toBe(probe?.provider);
    expect(store.size).toBe(1);
    await first.correctives.mlp.dispose();
    const second = await loadOrtCorrectives({ ...options, provider: 'auto' });
    expect(second.probe).toEqual(probe);
    expect(second.correctives.provider).toBe(probe?.provider);
    await second.correctives.mlp.dispose();
    // Without a device the WebGPU EP is not tried, and says why.
    const cpu = await loadOrtCorrectives({ ...options, device: null, provider: 'webgpu' });
    expect(cpu.correctives.provider).toBe('wasm');
    expect(cpu.fallback).toMatch(/no WebGPU device/);
    await cpu.correctives.mlp.dispose();
  });
});
