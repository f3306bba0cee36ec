import { MeshStandardNodeMaterial } from 'three/webgpu';
import { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { Kinematics } from '../src/kinematics/Kinematics';
import type { BodyParameters } from '../src/model/BodyParameters';
import { loadModel } from '../src/model/loadModel';
import { LEVEL_NAMES } from '../src/model/lod';
import { toModelSource } from '../src/model/toModelSource';
import { Body } from '../src/scene/Body';
import { makeRandom } from '../tests/support/syntheticSkin';
import { setupRenderer } from './body';
import { type BenchRow, type BenchSuite, median } from './types';

/** One edit of each parameter group, a new value every frame so that every frame has work. */
function edits(rnd: () => number): [string, (p: BodyParameters) => void][] {
  const s = () => rnd() * 2 - 1;
  return [
    ['surface', (p) => p.setSurface(0, 1.5 * s())],
    ['expression', (p) => p.setExpression('jawOpen', 0.5 + 0.5 * s())],
    ['skeleton', (p) => p.setAttributeOffset('length.lowerarm.L', 0.02 * s())],
    ['pose', (p) => p.setJointRotation('lowerarm01.L', [0, 0, 0.8 + 0.3 * s()])],
    ['translation', (p) => p.setTranslation([0.05 * s(), 0, 0])],
  ];
}

/**
 * What a frame costs after an edit of each parameter group (issue 12: a group reruns only the stages
 * that read it), at each level: on the GPU a whole frame (the body's update, its compute passes and the
 * draw, to onSubmittedWorkDone), on the CPU the wasm evaluation and the upload of the drawn arrays
 * (`Body.update`), with the stages each ran.
 */
export async function benchBodyEdits(device: GPUDevice, frames: number): Promise<BenchSuite> {
  const model = await loadModel(new URL('/models/default/model.json', location.href), { graphs: false });
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const gpuModel = new BodyModelGpu(device, source);
  const s = await setupRenderer(device);
  const material = new MeshStandardNodeMaterial({ color: 0xd8a48f, roughness: 0.6 });
  const rnd = makeRandom(23);
  const rows: BenchRow[] = [];
  for (const backend of ['webgpu', 'cpu'] as const) {
    for (const level of LEVEL_NAMES) {
      const body =
        backend === 'webgpu'
          ? Body.createGpu({ model, gpuModel, renderer: s.renderer, kinematics, material, level })
          : Body.createCpu({ model, source, kinematics, material, level });
      if (backend === 'webgpu') s.scene.add(body);
      for (const [group, edit] of edits(rnd)) {
        const times: number[] = [];
        for (let f = -2; f < frames; f++) {
          edit(body.params);
          const t0 = performance.now();
          if (backend === 'webgpu') {
            s.pipeline.render(s.scene, s.camera);
            await device.queue.onSubmittedWorkDone();
          } else body.update();
          if (f >= 0) times.push(performance.now() - t0);
        }
        rows.push({
          label: `${backend === 'webgpu' ? 'frame' : 'CPU update'} after ${group === 'expression' ? 'an' : 'a'} ${group} edit (${level}): ${body.lastStages.join(', ')}`,
          vertices: body.vertexCount,
          medianMs: median(times),
          runs: frames,
        });
      }
      s.scene.remove(body);
      body.dispose();
    }
  }
  gpuModel.destroy();
  s.renderer.dispose();
  return {
    name: 'body-edits',
    method:
      'Median over frames of one edit of one parameter group (a new value each frame) on the default model: WebGPU, a whole ' +
      'frame from the body update through its compute passes and the 640×480 draw to onSubmittedWorkDone; CPU, Body.update ' +
      '(wasm evaluation and the copy into the drawn arrays, no draw). Each row names the stages the edit ran.',
    rows,
  };
}
