import { BodyModelGpu } from '../gpu/BodyModelGpu';
import { Kinematics } from '../kinematics/Kinematics';
import { toCpuSource } from '../model/cpu/cpuModelSource';
import { loadModel } from '../model/loadModel';
import { Body } from '../scene/Body';
import { createEyeMaterial } from '../scene/eyeMaterial';
import { createSkinMaterial, loadSkinMasks } from '../scene/skinMaterial';
import type { Viewer } from './Viewer';

/** URL of the embedded default model, served from `public/`. */
export const DEFAULT_MODEL_URL = `${import.meta.env.BASE_URL}models/default/model.json`;

/** What {@link showDefaultModel} put in the scene. */
export interface ShownBody {
  /** The body, in its rest pose. */
  body: Body;
  /** A status line for the page: the model, the level the body draws and its vertex count. */
  describe(): string;
}

/**
 * Loads the embedded default model into `viewer`'s scene as a {@link Body} in its rest pose: on the
 * GPU where the viewer has WebGPU, else evaluated on the CPU.
 */
export async function showDefaultModel(viewer: Viewer): Promise<ShownBody> {
  const started = performance.now();
  const [model, masks, kinematics] = await Promise.all([
    loadModel(new URL(DEFAULT_MODEL_URL, globalThis.location.href), { graphs: false }),
    loadSkinMasks(),
    Kinematics.load(),
  ]);
  const source = toCpuSource(model);
  const materials = [createSkinMaterial({ masks }).material, createEyeMaterial().material];
  const body = viewer.device
    ? Body.createGpu(model, new BodyModelGpu(viewer.device, source), source, viewer.renderer, kinematics, materials)
    : Body.createCpu(model, source, kinematics, materials);
  viewer.scene.add(body);
  viewer.frameObject(body.boundingBox);
  const ms = Math.round(performance.now() - started);
  const where = body.backend === 'webgpu' ? 'WebGPU' : 'CPU (wasm) + WebGL';
  return {
    body,
    describe: () =>
      `${model.meta.name} model: ${body.vertexCount.toLocaleString('en')} vertices (${body.level} detail), ` +
      `${model.counts.J} joints, loaded in ${ms} ms, evaluated on ${where}`,
  };
}
