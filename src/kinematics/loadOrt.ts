import type * as OrtModule from 'onnxruntime-web';
import { ORT_DIR, ORT_FILES, type OrtBuild } from './ortFiles';

/** The onnxruntime-web module (either build: both have the same API). */
export type Ort = typeof OrtModule;

/** Options of {@link loadOrt}. */
export interface LoadOrtOptions {
  /** Folder serving {@link ORT_FILES} (default: `<BASE_URL>ort/` on the page's own origin). */
  base?: URL;
  /**
   * wasm threads. Default: 1, or up to 4 where the page is `crossOriginIsolated` (threads need
   * `SharedArrayBuffer`; elsewhere onnxruntime-web would only warn and fall back).
   */
  threads?: number;
}

/** Where the app's origin serves onnxruntime-web's files (the vite config's `ortFiles` plugin). */
export function defaultOrtBase(): URL {
  return new URL(`${import.meta.env.BASE_URL}${ORT_DIR}`, globalThis.location.href);
}

function defaultThreads(): number {
  if (!globalThis.crossOriginIsolated) return 1;
  return Math.max(1, Math.min(4, globalThis.navigator?.hardwareConcurrency ?? 1));
}

/**
 * Imports onnxruntime-web's `build` (its own chunk, so the first frame never waits for it) and points
 * it at its wasm binary and glue on the app's origin: `ort.env.wasm.wasmPaths` names both files
 * explicitly, so nothing is fetched from anywhere else. SIMD is on (every WebGPU browser has it).
 * The binary itself is fetched by the first `InferenceSession.create`.
 * @param build `wasm` (wasm EP, the smaller binary) or `webgpu` (JSEP: the WebGPU EP besides the wasm EP)
 * @throws Error where `base` is on another origin
 */
export async function loadOrt(build: OrtBuild, options: LoadOrtOptions = {}): Promise<Ort> {
  const base = options.base ?? defaultOrtBase();
  if (base.origin !== globalThis.location.origin) {
    throw new Error(`loadOrt: ${base.href} is not on this page's origin ${globalThis.location.origin}`);
  }
  const ort: Ort = build === 'wasm' ? await import('onnxruntime-web/wasm') : await import('onnxruntime-web');
  const files = ORT_FILES[build];
  ort.env.wasm.wasmPaths = { wasm: new URL(files.wasm, base).href, mjs: new URL(files.mjs, base).href };
  ort.env.wasm.numThreads = options.threads ?? defaultThreads();
  ort.env.wasm.simd = true;
  ort.env.wasm.proxy = false;
  return ort;
}
