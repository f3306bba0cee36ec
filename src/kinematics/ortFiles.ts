/**
 * Which of onnxruntime-web's runtime files the app uses and where its own origin serves them: the
 * vite config (`scripts/ortFiles.ts`) copies them there in dev and build, `loadOrt` points
 * `ort.env.wasm.wasmPaths` at them. No browser globals here, so that the vite config can import it.
 */

/** The two onnxruntime-web builds the app loads: wasm EP only, or the WebGPU EP (JSEP, with the wasm EP). */
export type OrtBuild = 'wasm' | 'webgpu';

/** Folder under the app's base URL that holds onnxruntime-web's files. */
export const ORT_DIR = 'ort/';

/**
 * The wasm binary and its Emscripten glue per build, as `onnxruntime-web` 1.31 names them in `dist/`:
 * `onnxruntime-web/wasm` loads the plain SIMD build; `onnxruntime-web` (its main export) the JSEP
 * build, whose WebGPU EP can be put on the app's device. Not `onnxruntime-web/webgpu` (the native
 * WebGPU EP, Asyncify): in 1.31.1 it accepts an external device, but then fails every run whose output
 * stays on the GPU ("no data transfer registered … DeviceId:1 to … DeviceId:0").
 */
export const ORT_FILES: Record<OrtBuild, { wasm: string; mjs: string }> = {
  wasm: { wasm: 'ort-wasm-simd-threaded.wasm', mjs: 'ort-wasm-simd-threaded.mjs' },
  webgpu: { wasm: 'ort-wasm-simd-threaded.jsep.wasm', mjs: 'ort-wasm-simd-threaded.jsep.mjs' },
};
