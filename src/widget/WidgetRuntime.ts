import { type Material, WebGPURenderer } from 'three/webgpu';
import { BodyModelGpu } from '../gpu/BodyModelGpu';
import { requestGpuDevice } from '../gpu/requestGpuDevice';
import { Kinematics } from '../kinematics/Kinematics';
import type { AtlasModel } from '../model/AtlasModel';
import { loadModel } from '../model/loadModel';
import type { ModelSource } from '../model/ModelSource';
import { toModelSource } from '../model/toModelSource';
import { createEyeMaterial } from '../scene/eyeMaterial';
import { createSkinMaterial, loadSkinMasks } from '../scene/skinMaterial';
import { assetUrl, wasmUrl } from './assets';
import { ProgressReader } from './ProgressReader';
import { type WebglSlotHolder, WebglSlots } from './WebglSlots';

/** The page's WebGPU device and the one renderer every widget draws with (each into its own canvas). */
export interface SharedGpu {
  /** The device every widget's buffers live on. */
  device: GPUDevice;
  /** Draws every widget: each sets its canvas target before drawing. */
  renderer: WebGPURenderer;
  /** Bumped when a lost device was replaced, so that widgets know to rebuild their bodies. */
  generation: number;
}

/** A model loaded once for the page, with what every evaluator of it shares. */
export interface SharedModel {
  /** The checked model. */
  model: AtlasModel;
  /** Its arrays as evaluators read them. */
  source: ModelSource;
  /** Skin and eye materials (one pair per page: their textures load once). */
  materials: Material[];
}

/** Counts of what the runtime holds, for tests and docs. */
export interface RuntimeStats {
  /** WebGPU renderers (0 or 1). */
  renderers: number;
  /** Models loaded (by URL). */
  models: number;
  /** Models uploaded to the device. */
  gpuModels: number;
  /** wasm modules instantiated (0 or 1). */
  wasmInstances: number;
  /** WebGL fallback renderers alive (one per active widget when WebGPU is missing). */
  webglRenderers: number;
}

/** The most WebGL fallback renderers alive at once: browsers keep about 16 contexts a page and drop the oldest. */
export const MAX_WEBGL_RENDERERS = 8;

/**
 * What every `<atlas-body>` on a page shares: one GPU device and one renderer, one wasm instance, one copy
 * of each model (parsed once, uploaded once per device), one pair of materials. Nothing is allocated until
 * a widget asks for it, so a page without a visible widget holds no renderer. A lost device is replaced
 * and the widgets told (`onDeviceReplaced`), which rebuild their bodies with their parameters.
 */
export class WidgetRuntime {
  private static instance: WidgetRuntime | null = null;
  private gpuPromise: Promise<SharedGpu | null> | null = null;
  private generation = 0;
  private kinematicsPromise: Promise<Kinematics> | null = null;
  private materialsPromise: Promise<Material[]> | null = null;
  private readonly models = new Map<string, { loaded: Promise<SharedModel>; reader: ProgressReader }>();
  private readonly gpuModels = new Map<string, BodyModelGpu<ModelSource>>();
  private readonly replacedListeners = new Set<() => void>();
  private readonly webglSlots = new WebglSlots(MAX_WEBGL_RENDERERS);

  /** The page's runtime (created, empty, on first use). */
  static shared(): WidgetRuntime {
    WidgetRuntime.instance ??= new WidgetRuntime();
    return WidgetRuntime.instance;
  }

  /** The shared device and renderer, or `null` where the browser has no WebGPU (widgets then use WebGL). */
  gpu(): Promise<SharedGpu | null> {
    this.gpuPromise ??= this.acquireGpu();
    return this.gpuPromise;
  }

  /** The wasm kinematics module, instantiated once. */
  kinematics(): Promise<Kinematics> {
    this.kinematicsPromise ??= Kinematics.load(wasmUrl());
    return this.kinematicsPromise;
  }

  /**
   * The model at `url`, loaded once for the page (the bases and learned tensors; not the ONNX graphs, which
   * widgets do without: the crate runs the correctives' MLP).
   * @param onProgress bytes read so far of this load and their total (`model.json`'s sizes)
   * @throws ModelFormatError naming the file and field; a failed load is forgotten, so a retry loads again
   */
  model(url: URL, onProgress?: (loaded: number, total: number) => void): Promise<SharedModel> {
    const key = url.href;
    let entry = this.models.get(key);
    if (!entry) {
      const reader = new ProgressReader();
      const loaded = this.loadShared(url, reader);
      entry = { loaded, reader };
      this.models.set(key, entry);
      loaded.then(
        () => reader.finish(),
        () => this.models.delete(key),
      );
    }
    if (onProgress) entry.reader.follow(onProgress);
    return entry.loaded;
  }

  /** The model uploaded to `gpu`'s device, once per device. */
  gpuModel(url: URL, shared: SharedModel, gpu: SharedGpu): BodyModelGpu<ModelSource> {
    const key = `${gpu.generation} ${url.href}`;
    let m = this.gpuModels.get(key);
    if (!m) {
      m = new BodyModelGpu(gpu.device, shared.source);
      this.gpuModels.set(key, m);
    }
    return m;
  }

  /**
   * A WebGL fallback renderer slot for `holder` (at most {@link MAX_WEBGL_RENDERERS} alive at once): a free
   * one, else the least recently used widget's (which keeps a still of its last frame), else the first freed.
   * @returns a function that gives the slot back
   */
  acquireWebglSlot(holder: WebglSlotHolder): Promise<() => void> {
    return this.webglSlots.acquire(holder);
  }

  /** Says that a widget's WebGL view is built, so that a widget waiting for a slot may take its (LRU). */
  announceWebglViewReady(): void {
    this.webglSlots.announceYieldable();
  }

  /** Whether a widget asking for a WebGL slot now would take another's or wait. */
  get webglSlotsFull(): boolean {
    return this.webglSlots.full;
  }

  /** Calls `listener` after a lost device was replaced; returns a function that stops it. */
  onDeviceReplaced(listener: () => void): () => void {
    this.replacedListeners.add(listener);
    return () => this.replacedListeners.delete(listener);
  }

  /**
   * Destroys the shared device as a driver reset would lose it (diagnostics and tests): every widget then
   * rebuilds on a new one with its parameters.
   */
  async loseDevice(): Promise<void> {
    (await this.gpuPromise)?.device.destroy();
  }

  /** What is allocated now. */
  stats(): RuntimeStats {
    return {
      renderers: this.gpuPromise ? 1 : 0,
      models: this.models.size,
      gpuModels: this.gpuModels.size,
      wasmInstances: this.kinematicsPromise ? 1 : 0,
      webglRenderers: this.webglSlots.used,
    };
  }

  private async loadShared(url: URL, reader: ProgressReader): Promise<SharedModel> {
    const [model, materials] = await Promise.all([
      loadModel(url, { graphs: false, read: (u) => reader.read(u) }),
      this.materials(),
    ]);
    return { model, source: toModelSource(model), materials };
  }

  private materials(): Promise<Material[]> {
    this.materialsPromise ??= loadSkinMasks(assetUrl('assets/skin/').href).then((masks) => [
      createSkinMaterial({ masks }).material,
      createEyeMaterial().material,
    ]);
    return this.materialsPromise;
  }

  private async acquireGpu(): Promise<SharedGpu | null> {
    const got = await requestGpuDevice();
    if (!got.ok) return null;
    // The renderer's own canvas is never shown: each widget draws through its own CanvasTarget.
    const renderer = new WebGPURenderer({ device: got.device, antialias: true });
    await renderer.init();
    this.generation++;
    const gpu: SharedGpu = { device: got.device, renderer, generation: this.generation };
    got.device.lost.then((info) => {
      if (info.reason === 'destroyed' && this.gpuPromise === null) return;
      console.warn(`atlas-body: GPU device lost (${info.reason}): ${info.message}`);
      // Their buffers went with the device.
      for (const key of [...this.gpuModels.keys()])
        if (key.startsWith(`${gpu.generation} `)) this.gpuModels.delete(key);
      renderer.dispose();
      this.gpuPromise = null;
      for (const listener of this.replacedListeners) listener();
    });
    return gpu;
  }
}
