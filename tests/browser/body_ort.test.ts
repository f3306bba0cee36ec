/**
 * A GPU body hands its correctives' MLP to onnxruntime-web (the wasm EP here; the evaluators' own
 * outputs are checked against the crate's in ort_correctives.test.ts): h of the current pose follows at
 * once, a pose edit holds its skinning transforms back until that pose's h is in (no frame draws one
 * pose with another's correctives), a skeleton edit alone does not wait, and the CPU backend declines.
 */
import { WebGPURenderer } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { loadOrtCorrectives } from '../../src/gpu/loadOrtCorrectives';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { createLimitedRig } from '../../src/kinematics/BodyRig';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { createSkinMaterial } from '../../src/scene/skinMaterial';

const MODEL_JSON = new URL('/models/default/model.json', location.href);

/** Updates `body` until `done()` or 5 s, letting onnxruntime-web's promises settle in between. */
async function updateUntil(body: Body, done: () => boolean): Promise<void> {
  for (let i = 0; i < 500; i++) {
    body.update();
    if (done()) return;
    await new Promise((resolve) => setTimeout(resolve, 10));
  }
  throw new Error('timed out');
}

describe('a Body with its correctives on onnxruntime-web', async () => {
  const model = await loadModel(MODEL_JSON);
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const { material } = createSkinMaterial();

  it('takes h from onnxruntime-web and holds a pose back until its h is in', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const renderer = new WebGPURenderer({ device: got.device });
    await renderer.init();
    const gpuModel = new BodyModelGpu(got.device, source);
    const body = Body.createGpu({ model, gpuModel, renderer, kinematics, material });
    expect(body.correctiveRunner).toBe('crate');
    const rig = createLimitedRig(kinematics, source);
    const loaded = await loadOrtCorrectives({ modelJsonUrl: MODEL_JSON, meta: model.meta, rig, provider: 'wasm' });
    rig.dispose();
    expect(body.handCorrectivesToOrt(loaded.correctives)).toBe(true);
    expect(body.correctiveRunner).toBe('onnxruntime-web (wasm)');
    // The current pose's h arrives by itself. (Each evaluation that ran stages gives a new array.)
    let seen = body.lastStages;
    await updateUntil(body, () => body.lastStages !== seen);
    expect(body.lastStages).toEqual(['correctives', 'skin', 'normals']);
    // A pose edit: nothing is drawn differently until its h is in, then both together.
    seen = body.lastStages;
    body.params.setJointRotation('lowerarm01.L', [0, 0, 0.9]);
    body.update();
    expect(body.lastStages).toBe(seen);
    await updateUntil(body, () => body.lastStages !== seen);
    expect(body.lastStages).toEqual(['correctives', 'skin', 'normals']);
    // A bone-length edit alone goes straight to skinning.
    body.params.setAttributeOffset('length.lowerarm.L', 0.02);
    body.update();
    expect(body.lastStages).toEqual(['skin', 'normals']);
    body.dispose();
    gpuModel.destroy();
    renderer.dispose();
  });

  it('is declined by the CPU backend, which keeps the crate’s MLP', async () => {
    const body = Body.createCpu({ model, source, kinematics, material });
    const rig = createLimitedRig(kinematics, source);
    const loaded = await loadOrtCorrectives({ modelJsonUrl: MODEL_JSON, meta: model.meta, rig, provider: 'wasm' });
    rig.dispose();
    expect(body.handCorrectivesToOrt(loaded.correctives)).toBe(false);
    expect(body.correctiveRunner).toBe('crate');
    await loaded.correctives.mlp.dispose();
    body.dispose();
  });
});
