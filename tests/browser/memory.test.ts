/**
 * A body's resources over its life (issue 15, "Memory"): create/dispose cycles and many updates leave
 * the GPU buffer count and bytes and the wasm memory where they were after the first few — nothing is
 * allocated per update or kept past dispose. The default model at `base`, drawn by three.js each time
 * (three allocates its own buffers for a mesh it draws; those must go with the body too).
 */
import { PerspectiveCamera, Scene, WebGPURenderer } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { createSkinMaterial } from '../../src/scene/skinMaterial';
import { BufferLedger } from '../support/bufferLedger';
import { makeRandom } from '../support/syntheticSkin';

const CYCLES = 40;
const UPDATES = 300;

describe('a body leaks nothing', async () => {
  const model = await loadModel(new URL('/models/default/model.json', location.href));
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const { material } = createSkinMaterial();
  const camera = new PerspectiveCamera(35, 1, 0.01, 100);
  camera.position.set(0, 1, 3);

  it(`over ${CYCLES} create / draw / dispose cycles and ${UPDATES} drawn updates`, async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const ledger = new BufferLedger(got.device);
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = 64;
    const renderer = new WebGPURenderer({ device: got.device, canvas });
    await renderer.init();
    const gpuModel = new BodyModelGpu(got.device, source);
    const scene = new Scene();
    const counts: { buffers: number; bytes: number; wasm: number }[] = [];
    const snapshot = () => ({ buffers: ledger.count, bytes: ledger.bytes, wasm: kinematics.memoryBytes });
    for (let c = 0; c < CYCLES; c++) {
      const body = Body.createGpu({ model, gpuModel, renderer, kinematics, material, level: 'base' });
      body.params.setJointRotation('lowerarm01.L', [0, 0, 0.3 + c * 0.001]);
      scene.add(body);
      renderer.render(scene, camera);
      scene.remove(body);
      body.dispose();
      renderer.render(scene, camera);
      await got.device.queue.onSubmittedWorkDone();
      counts.push(snapshot());
    }
    // After the first few cycles (three.js's and the model's caches fill), nothing more.
    expect(counts[CYCLES - 1], 'after the last cycle').toEqual(counts[9]);

    const body = Body.createGpu({ model, gpuModel, renderer, kinematics, material, level: 'base' });
    scene.add(body);
    const rnd = makeRandom(15);
    const during: ReturnType<typeof snapshot>[] = [];
    for (let u = 0; u < UPDATES; u++) {
      // Every group in turn, so that every pass and upload path runs.
      const k = u % 4;
      if (k === 0) body.params.setSurface(u % 16, rnd() * 2 - 1);
      else if (k === 1) body.params.setAttributeOffset(u % 76, 0);
      else if (k === 2) body.params.setJointRotation('lowerarm01.L', [0, 0, rnd()]);
      else body.params.setExpression(u % 52, rnd());
      renderer.render(scene, camera);
      if (u % 50 === 49) {
        await got.device.queue.onSubmittedWorkDone();
        during.push(snapshot());
      }
    }
    console.info(
      'live buffers, bytes, wasm bytes:',
      { first: counts[0], tenth: counts[9], last: counts[CYCLES - 1] },
      { updates: during },
    );
    expect(during[during.length - 1], 'after the last update').toEqual(during[0]);
    scene.remove(body);
    body.dispose();
    renderer.render(scene, camera);
    await got.device.queue.onSubmittedWorkDone();
    expect(snapshot(), 'after disposing the updated body').toEqual(counts[CYCLES - 1]);
    ledger.stop();
    gpuModel.destroy();
    renderer.dispose();
    got.device.destroy();
  }, 600_000);
});
