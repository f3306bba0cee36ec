import type { Material } from 'three/webgpu';
import { BodyModelGpu } from '../gpu/BodyModelGpu';
import { loadOrtCorrectives } from '../gpu/loadOrtCorrectives';
import { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import { type LoadProgress, loadModelProgressive } from '../model/loadModel';
import type { ModelSource } from '../model/ModelSource';
import { toModelSource } from '../model/toModelSource';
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
  /** Frees the body and its GPU model (once; later calls do nothing). It stays in the scene. */
  dispose(): void;
  /**
   * Only while `body` is the mean body drawn from the core file (no surface components, expressions
   * or correctives yet): the whole body, which replaces it in the scene when the bases and learned
   * parts have arrived. Rejects if they fail; the mean body then stays in the scene.
   */
  next?: Promise<ShownBody>;
  /**
   * Only on the whole body drawn on the GPU: settles once onnxruntime-web has taken over the correctives'
   * MLP from the crate's, with why it kept the wasm EP or, where it failed, why the crate's MLP stayed
   * (`describe()` then says which runs it).
   */
  correctives?: Promise<string | null>;
}

/**
 * A body of `model` in the viewer's backend (GPU where the viewer has WebGPU, else the CPU), and a
 * function that frees it with its GPU model (the body is that model's only user; a second call does nothing).
 */
function createBody(viewer: Viewer, model: AtlasModel, kinematics: Kinematics, materials: Material[]) {
  const source = toModelSource(model);
  const gpuModel = viewer.device ? new BodyModelGpu(viewer.device, source) : null;
  const body = gpuModel
    ? Body.createGpu({ model, gpuModel, renderer: viewer.renderer, kinematics, material: materials })
    : Body.createCpu({ model, source, kinematics, material: materials });
  let freed = false;
  return {
    body,
    gpuModel,
    free: () => {
      if (freed) return;
      freed = true;
      body.dispose();
      gpuModel?.destroy();
    },
  };
}

/**
 * Hands the GPU body's correctives' MLP to onnxruntime-web (`provider: 'auto'`: the WebGPU EP where a
 * probe measures it faster on this adapter, else the wasm EP), after the whole model is in: its ~15 MB
 * (4 MB gzip) of wasm and graph never delay the first frame, and the crate's MLP serves meanwhile.
 * @returns why the WebGPU EP was not used, or null
 */
async function moveCorrectivesToOrt(
  viewer: Viewer,
  model: AtlasModel,
  body: Body,
  gpuModel: BodyModelGpu<ModelSource>,
  kinematics: Kinematics,
): Promise<string | null> {
  // A scratch rig for the provider probe, so that the body's own rig is not touched.
  const rig = kinematics.createRig(gpuModel.source.skeleton);
  try {
    const loaded = await loadOrtCorrectives({
      modelJsonUrl: new URL(DEFAULT_MODEL_URL, globalThis.location.href),
      meta: model.meta,
      rig,
      provider: 'auto',
      device: viewer.device,
      pass: gpuModel.correctives,
    });
    if (!body.handCorrectivesToOrt(loaded.correctives)) await loaded.correctives.mlp.dispose();
    return loaded.fallback;
  } finally {
    rig.dispose();
  }
}

/**
 * Loads the embedded default model into `viewer`'s scene as a {@link Body} in its rest pose: on the
 * GPU where the viewer has WebGPU, else evaluated on the CPU. Resolves as soon as the mean body is
 * drawn from `model.json` and `model.safetensors` (~0.6 MB gzip); the returned `next` resolves with the
 * whole body once the bases and learned parts (the other ~13 MB) are in. The bodies stand on the
 * floor ({@link Body.setStandsOnFloor}).
 * @param onProgress called as the model's files arrive (bytes read and their total, per step)
 */
export async function showDefaultModel(
  viewer: Viewer,
  onProgress?: (progress: LoadProgress) => void,
): Promise<ShownBody> {
  const started = performance.now();
  let coreArrived: (core: AtlasModel) => void = () => {};
  const core = new Promise<AtlasModel>((resolve) => {
    coreArrived = resolve;
  });
  const whole = loadModelProgressive(new URL(DEFAULT_MODEL_URL, globalThis.location.href), {
    graphs: false,
    onCore: (m) => coreArrived(m),
    onProgress,
  });
  // Whichever settles first: the core model, or a failure before it (model.json, the core file).
  const [coreModel, masks, kinematics] = await Promise.all([
    Promise.race([core, whole.then(() => core)]),
    loadSkinMasks(),
    Kinematics.load(),
  ]);
  const materials = [createSkinMaterial({ masks }).material, createEyeMaterial().material];
  const where = (body: Body) => (body.backend === 'webgpu' ? 'WebGPU' : 'CPU (wasm) + WebGL');
  const { body: mean, free } = createBody(viewer, coreModel, kinematics, materials);
  const ms = Math.round(performance.now() - started);
  // Worded without "evaluated on", which the status line says only of the whole body.
  const first: ShownBody = {
    body: mean,
    dispose: free,
    describe: () =>
      `${coreModel.meta.name} model: the mean body, ${mean.vertexCount.toLocaleString('en')} vertices, drawn ` +
      `on ${where(mean)} after ${ms} ms; loading the surface and expression bases…`,
  };
  mean.setStandsOnFloor(true);
  viewer.scene.add(mean);
  viewer.frameBodies();
  const next = whole.then((model) => {
    const { body, gpuModel, free: freeBody } = createBody(viewer, model, kinematics, materials);
    body.setStandsOnFloor(true);
    // Added before the mean body goes, so that no frame is drawn without a body.
    viewer.scene.add(body);
    viewer.scene.remove(mean);
    free();
    const loaded = Math.round(performance.now() - started);
    const correctives =
      gpuModel?.correctives && model.meta.learned.poseCorrectives
        ? moveCorrectivesToOrt(viewer, model, body, gpuModel, kinematics)
        : undefined;
    return {
      body,
      dispose: freeBody,
      correctives,
      describe: () =>
        `${model.meta.name} model: ${body.vertexCount.toLocaleString('en')} vertices (${body.level} detail), ` +
        `${model.counts.J} joints, loaded in ${loaded} ms, evaluated on ${where(body)}` +
        (model.meta.learned.poseCorrectives ? `, correctives' MLP on ${body.correctiveRunner}` : ''),
    };
  });
  return { ...first, next };
}
