/**
 * Each parameter group reruns only the stages that read it, on both backends of a Body (the default
 * model at `high`, so that subdivision takes part): surface and expression edits rerun the blend shapes
 * and what follows; a pose edit the correctives, subdivision, skinning and normals; a skeleton or
 * translation edit only skinning and normals (the bone lengths do not reach the correctives' MLP, X̃ or
 * subdivision). And a level switch rebuilds the body from its parameters: the same vertices as a
 * body made at that level.
 */
import { WebGPURenderer } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { BodyParameters } from '../../src/model/BodyParameters';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { createSkinMaterial } from '../../src/scene/skinMaterial';

const EDITS: [string, (p: BodyParameters) => void][] = [
  ['surface', (p) => p.setSurface(0, 1.5)],
  ['expression', (p) => p.setExpression('jawOpen', 0.6)],
  ['skeleton', (p) => p.setAttributeOffset('length.lowerarm.L', 0.02)],
  ['pose', (p) => p.setJointRotation('lowerarm01.L', [0, 0, 0.9])],
  ['translation', (p) => p.setTranslation([0, 0.05, 0])],
];

const GPU_STAGES: Record<string, string[]> = {
  surface: ['surface', 'expressions', 'correctives', 'subdivide-high', 'skin', 'normals'],
  expression: ['expressions', 'correctives', 'subdivide-high', 'skin', 'normals'],
  skeleton: ['skin', 'normals'],
  pose: ['correctives', 'subdivide-high', 'skin', 'normals'],
  translation: ['skin', 'normals'],
};

const CPU_STAGES: Record<string, string[]> = {
  surface: ['rest', 'subdivide-high', 'skin', 'normals'],
  expression: ['rest', 'subdivide-high', 'skin', 'normals'],
  skeleton: ['skin', 'normals'],
  pose: ['rest', 'subdivide-high', 'skin', 'normals'],
  translation: ['skin', 'normals'],
};

describe('A body reruns only what an edit reaches', async () => {
  const model = await loadModel(new URL('/models/default/model.json', location.href));
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const { material } = createSkinMaterial();

  it('on the GPU', async () => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const renderer = new WebGPURenderer({ device: got.device });
    await renderer.init();
    const gpuModel = new BodyModelGpu(got.device, source);
    const body = Body.createGpu({ model, gpuModel, renderer, kinematics, material, level: 'high' });
    for (const [group, edit] of EDITS) {
      edit(body.params);
      body.update();
      expect([group, ...body.lastStages]).toEqual([group, ...GPU_STAGES[group]]);
    }
    body.dispose();
    gpuModel.destroy();
    renderer.dispose();
  });

  it('on the CPU, and a level switch rebuilds from the parameters', () => {
    const body = Body.createCpu({ model, source, kinematics, material, level: 'high' });
    for (const [group, edit] of EDITS) {
      edit(body.params);
      body.update();
      expect([group, ...body.lastStages]).toEqual([group, ...CPU_STAGES[group]]);
    }
    body.setLevel('base');
    body.update();
    const fresh = Body.createCpu({ model, source, kinematics, material, level: 'base' });
    fresh.params.setParams(body.params.getParams());
    fresh.update();
    const drawn = (b: Body) =>
      (b.children[0] as unknown as { geometry: { attributes: { position: { array: Float32Array } } } }).geometry
        .attributes.position.array;
    expect(drawn(body)).toEqual(drawn(fresh));
    expect(body.jointPositions).toEqual(fresh.jointPositions);
    body.dispose();
    fresh.dispose();
  });
});
