import type { OrtCorrectiveMlp } from '../kinematics/OrtCorrectiveMlp';
import type { Rig } from '../kinematics/Rig';
import type { OrtGpuCorrectiveMlp } from './OrtGpuCorrectiveMlp';

/** Where onnxruntime-web runs the corrective MLP. */
export type CorrectiveProvider = 'wasm' | 'webgpu';

/** What {@link probeCorrectiveProviders} measured on one adapter. */
export interface CorrectiveProbe {
  /** The faster one, WebGPU only where it beats wasm by {@link WEBGPU_MARGIN}. */
  provider: CorrectiveProvider;
  /** Median ms from the pose features to h in a GPU buffer, wasm EP (run, `writeBuffer`, queue done). */
  wasmMs: number;
  /** The same for the WebGPU EP (run into the GPU buffer, queue done). */
  webgpuMs: number;
  /** Timed runs of each (fewer than asked where the WebGPU EP was plainly slower). */
  runs: number;
}

/** The WebGPU EP is chosen only where its median is under this fraction of the wasm EP's. */
export const WEBGPU_MARGIN = 0.9;

/** The probe stops early once the WebGPU EP's median is over this many times the wasm EP's. */
const CLEAR_LOSS = 4;

/** Timed runs of each before the probe may stop early. */
const MIN_RUNS = 3;

/** Median of a non-empty list. */
function median(values: number[]): number {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

/**
 * Times both providers on `device`'s adapter, interleaved, from the rig's current pose features until
 * h is in a GPU buffer the sparse stage could read and the queue is done: the wasm EP's run, its upload
 * (`writeBuffer` into a scratch buffer, as `BodyEvaluator.setCorrectiveOutputs` does) and the GPU's
 * idle; the WebGPU EP's run into its output buffer and the GPU's idle. A few untimed runs go first
 * (shader compilation, buffer pools). Up to 2 × (warm + runs) evaluations, a few ms on a GPU; it stops
 * after {@link MIN_RUNS} where the WebGPU EP is already 4× slower, as on SwiftShader (a CPU emulating
 * the GPU, ~170 ms a WebGPU run, which the frames drawn meanwhile wait behind on the shared queue).
 */
export async function probeCorrectiveProviders(
  device: GPUDevice,
  wasm: OrtCorrectiveMlp,
  webgpu: OrtGpuCorrectiveMlp,
  rig: Rig,
  runs = 15,
  warm = 3,
): Promise<CorrectiveProbe> {
  const scratch = device.createBuffer({
    label: 'correctives/probe',
    size: wasm.outputs.byteLength,
    usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST,
  });
  const viaWasm = async () => {
    await wasm.evaluate(rig);
    device.queue.writeBuffer(scratch, 0, wasm.outputs as Float32Array<ArrayBuffer>);
    await device.queue.onSubmittedWorkDone();
  };
  const viaWebgpu = async () => {
    await webgpu.evaluate(rig);
    await device.queue.onSubmittedWorkDone();
  };
  const times: Record<CorrectiveProvider, number[]> = { wasm: [], webgpu: [] };
  try {
    for (let i = 0; i < warm + runs; i++) {
      for (const [provider, call] of [
        ['wasm', viaWasm],
        ['webgpu', viaWebgpu],
      ] as const) {
        const t0 = performance.now();
        await call();
        if (i >= warm) times[provider].push(performance.now() - t0);
      }
      if (times.wasm.length >= MIN_RUNS && median(times.webgpu) > CLEAR_LOSS * median(times.wasm)) break;
    }
  } finally {
    scratch.destroy();
  }
  const wasmMs = median(times.wasm);
  const webgpuMs = median(times.webgpu);
  return {
    provider: webgpuMs < WEBGPU_MARGIN * wasmMs ? 'webgpu' : 'wasm',
    wasmMs,
    webgpuMs,
    runs: times.wasm.length,
  };
}

/**
 * Key under which a probe's outcome is remembered: the adapter, onnxruntime-web's version and the
 * graph's sha256, so that a new GPU, driver-visible adapter, runtime or model is probed afresh.
 */
export function probeKey(info: GPUAdapterInfo, ortVersion: string, graphSha256: string): string {
  const adapter = [info.vendor, info.architecture, info.device, info.description].join('/');
  return `atlas.correctiveProvider:${adapter}:${ortVersion}:${graphSha256.slice(0, 16)}`;
}

/** A remembered probe under `key`, or null where there is none or it does not parse. */
export function recalledProbe(storage: Pick<Storage, 'getItem'> | null, key: string): CorrectiveProbe | null {
  try {
    const raw = storage?.getItem(key);
    if (!raw) return null;
    const p = JSON.parse(raw) as Partial<CorrectiveProbe>;
    if ((p.provider === 'wasm' || p.provider === 'webgpu') && typeof p.wasmMs === 'number') {
      return p as CorrectiveProbe;
    }
  } catch {
    // Storage can be disabled or full; the probe then simply runs again.
  }
  return null;
}

/** Remembers `probe` under `key` where storage works. */
export function rememberProbe(storage: Pick<Storage, 'setItem'> | null, key: string, probe: CorrectiveProbe): void {
  try {
    storage?.setItem(key, JSON.stringify(probe));
  } catch {
    // As above: not remembering only costs a probe next time.
  }
}
