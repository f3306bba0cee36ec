import { BodyModelGpu } from '../gpu/BodyModelGpu';
import { loadModel } from '../model/loadModel';
import { toGpuSource } from '../model/toGpuSource';
import { BodyMesh } from '../scene/BodyMesh';
import { createEyeMaterial } from '../scene/eyeMaterial';
import { createSkinMaterial, loadSkinMasks } from '../scene/skinMaterial';
import type { Viewer } from './Viewer';

/** URL of the embedded default model, served from `public/`. */
export const DEFAULT_MODEL_URL = `${import.meta.env.BASE_URL}models/default/model.json`;

/**
 * Loads the embedded default model into `viewer`'s scene as a {@link BodyMesh} in its rest pose.
 * @returns a status line for the page
 */
export async function showDefaultModel(viewer: Viewer): Promise<string> {
  const started = performance.now();
  const [model, masks] = await Promise.all([
    loadModel(new URL(DEFAULT_MODEL_URL, globalThis.location.href)),
    loadSkinMasks(),
  ]);
  const gpuModel = new BodyModelGpu(viewer.device, toGpuSource(model));
  const body = new BodyMesh(gpuModel, viewer.renderer, [
    createSkinMaterial({ masks }).material,
    createEyeMaterial().material,
  ]);
  viewer.scene.add(body);
  viewer.frameObject(body);
  const ms = Math.round(performance.now() - started);
  return `${model.meta.name} model: ${model.counts.V.toLocaleString('en')} vertices, ${model.counts.J} joints, loaded in ${ms} ms`;
}
