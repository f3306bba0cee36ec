import type { CorrectiveGraphSizes } from '../kinematics/correctiveGraph';
import { type LoadOrtOptions, loadOrt } from '../kinematics/loadOrt';
import { OrtCorrectiveMlp } from '../kinematics/OrtCorrectiveMlp';
import type { Rig } from '../kinematics/Rig';
import { type LoadModelOptions, loadModelFile } from '../model/loadModel';
import type { ModelMeta } from '../model/modelMeta';
import type { CorrectivePass } from './CorrectivePass';
import {
  type CorrectiveProbe,
  type CorrectiveProvider,
  probeCorrectiveProviders,
  probeKey,
  recalledProbe,
  rememberProbe,
} from './chooseCorrectiveProvider';
import { OrtGpuCorrectiveMlp } from './OrtGpuCorrectiveMlp';

/** The corrective MLP in onnxruntime-web, on the provider that was chosen. */
export type OrtCorrectives =
  | { provider: 'wasm'; mlp: OrtCorrectiveMlp }
  | { provider: 'webgpu'; mlp: OrtGpuCorrectiveMlp };

/** Options of {@link loadOrtCorrectives}. */
export interface LoadOrtCorrectivesOptions {
  /** URL of the model's `model.json`, for its ONNX graph. */
  modelJsonUrl: URL;
  /** The model's `model.json` (`AtlasModel.meta`). */
  meta: ModelMeta;
  /** A rig of the model: its joint count, and its current pose for the probe. */
  rig: Rig;
  /** `wasm` (default), `webgpu`, or `auto`: the faster on this adapter (see {@link loadOrtCorrectives}). */
  provider?: CorrectiveProvider | 'auto';
  /** The app's device, for the WebGPU EP. */
  device?: GPUDevice | null;
  /** The model's sparse stage on `device` (`BodyModelGpu.correctives`), which must bind the EP's output. */
  pass?: CorrectivePass | null;
  /** The graph's bytes where the caller has them already (`AtlasModel.file`); else fetched. */
  graph?: ArrayBuffer;
  /** Where `auto` remembers its probe per adapter (default `localStorage`, where there is one). */
  storage?: Pick<Storage, 'getItem' | 'setItem'> | null;
  /** How the graph is read (default `fetch`). */
  read?: LoadModelOptions['read'];
  /** Where onnxruntime-web's files are served (`loadOrt`). */
  ort?: LoadOrtOptions;
}

/** What {@link loadOrtCorrectives} gives. */
export interface LoadedOrtCorrectives {
  /** The evaluator to use. */
  correctives: OrtCorrectives;
  /** The probe behind an `auto` choice (fresh or remembered), else null. */
  probe: CorrectiveProbe | null;
  /** Why the WebGPU EP was asked for or probed but not used, else null. */
  fallback: string | null;
  /** ms to fetch and check the graph (0 where it was given). */
  graphMs: number;
  /** ms from the graph in hand to the evaluator ready: imports, wasm fetch and compile, sessions, probe. */
  sessionMs: number;
}

const storageOrNull = (): Pick<Storage, 'getItem' | 'setItem'> | null => {
  try {
    return globalThis.localStorage ?? null;
  } catch {
    return null;
  }
};

/**
 * Loads the corrective MLP into onnxruntime-web beside the crate's, which serves until this resolves:
 * call it once the model is in (it fetches the ONNX graph and onnxruntime-web's wasm, ~15 MB for the
 * wasm EP, ~30 MB for the WebGPU EP, from the app's origin), never before the first frame.
 *
 * - `wasm`: the wasm EP.
 * - `webgpu`: the WebGPU EP on `device`, writing into a buffer `pass` binds; falls back to `wasm`
 *   (saying why in `fallback`) without a device, where `pass` cannot bind `[G,C]` as it is, or where
 *   the EP fails to start.
 * - `auto`: the outcome of an earlier probe on this adapter where `storage` remembers one; else both
 *   sessions, {@link probeCorrectiveProviders}, the faster kept and the choice remembered.
 * @throws Error (or ModelFormatError for the graph) where the model has no corrective graph or the
 *   wasm EP fails
 */
export async function loadOrtCorrectives(options: LoadOrtCorrectivesOptions): Promise<LoadedOrtCorrectives> {
  const pc = options.meta.learned.poseCorrectives;
  if (!pc) throw new Error('loadOrtCorrectives: the model has no pose correctives');
  const t0 = performance.now();
  const graph =
    options.graph ?? (await loadModelFile(options.modelJsonUrl, options.meta, pc.mlp, { read: options.read }));
  const t1 = performance.now();
  const sizes: CorrectiveGraphSizes = {
    jointCount: options.rig.jointCount,
    groupCount: pc.groups,
    outputWidth: pc.outputWidth,
  };
  const wanted = options.provider ?? 'wasm';
  const { device, pass } = options;
  let fallback: string | null = null;
  if (wanted !== 'wasm') {
    if (!device || !pass) fallback = 'no WebGPU device or corrective pass';
    else if (!pass.acceptsUnpadded) fallback = `C = ${pass.outputWidth} is not a multiple of 4`;
  }
  const wasm = () => loadOrt('wasm', options.ort).then((ort) => OrtCorrectiveMlp.create(ort, graph, sizes));
  const webgpu = async () => {
    const ort = await loadOrt('webgpu', options.ort);
    return OrtGpuCorrectiveMlp.create(ort, device as GPUDevice, graph, sizes);
  };
  const done = (correctives: OrtCorrectives, probe: CorrectiveProbe | null): LoadedOrtCorrectives => ({
    correctives,
    probe,
    fallback,
    graphMs: options.graph ? 0 : t1 - t0,
    sessionMs: performance.now() - t1,
  });
  if (wanted === 'wasm' || fallback) return done({ provider: 'wasm', mlp: await wasm() }, null);
  const gpu = device as GPUDevice;
  const failed = (error: unknown) => {
    fallback = `the WebGPU EP failed: ${error instanceof Error ? error.message : String(error)}`;
  };
  // The WebGPU EP where it is asked for or was measured faster, else the wasm EP.
  const webgpuElseWasm = async (probe: CorrectiveProbe | null) => {
    try {
      return done({ provider: 'webgpu', mlp: await webgpu() }, probe);
    } catch (error) {
      failed(error);
      return done({ provider: 'wasm', mlp: await wasm() }, probe);
    }
  };
  if (wanted === 'webgpu') return webgpuElseWasm(null);
  const storage = options.storage === undefined ? storageOrNull() : options.storage;
  const version = (await loadOrt('wasm', options.ort)).env.versions.web ?? 'unknown';
  const key = probeKey(gpu.adapterInfo, version, options.meta.files[pc.mlp]?.sha256 ?? '');
  const recalled = recalledProbe(storage, key);
  if (recalled?.provider === 'wasm') return done({ provider: 'wasm', mlp: await wasm() }, recalled);
  if (recalled?.provider === 'webgpu') return webgpuElseWasm(recalled);
  const cpu = await wasm();
  let onGpu: OrtGpuCorrectiveMlp;
  try {
    onGpu = await webgpu();
  } catch (error) {
    failed(error);
    return done({ provider: 'wasm', mlp: cpu }, null);
  }
  const probe = await probeCorrectiveProviders(gpu, cpu, onGpu, options.rig);
  rememberProbe(storage, key, probe);
  if (probe.provider === 'webgpu') {
    await cpu.dispose();
    return done({ provider: 'webgpu', mlp: onGpu }, probe);
  }
  await onGpu.dispose();
  fallback = `WebGPU EP ${probe.webgpuMs.toFixed(3)} ms, wasm EP ${probe.wasmMs.toFixed(3)} ms on this adapter`;
  return done({ provider: 'wasm', mlp: cpu }, probe);
}
