import { WasmBuffer } from './WasmBuffer';

/** Version of the `extern "C"` ABI this wrapper speaks; must equal the crate's `ABI_VERSION`. */
export const ABI_VERSION = 1;

/** Influences per vertex, the crate's `skin::MAX_INFLUENCES`. */
export const MAX_INFLUENCES = 8;

const ERROR_TEXT: Record<number, string> = {
  1: 'array length does not match its shape',
  2: 'a skinning influence names a joint that does not exist',
  3: 'input contains NaN or infinity',
  4: 'null pointer for a non-empty array',
};

/** A kinematics call failed; `code` is the crate's `KinematicsError::code()`. */
export class KinematicsError extends Error {
  /** Numeric error code from the wasm module. */
  readonly code: number;
  /**
   * @param call the export that failed
   * @param code its return value
   */
  constructor(call: string, code: number) {
    super(`${call}: ${ERROR_TEXT[code] ?? `error code ${code}`}`);
    this.name = 'KinematicsError';
    this.code = code;
  }
}

interface Exports {
  memory: WebAssembly.Memory;
  atlas_abi_version(): number;
  atlas_alloc(bytes: number): number;
  atlas_free(ptr: number, bytes: number): void;
  atlas_skin_positions(
    rest: number,
    joints: number,
    weights: number,
    vertexCount: number,
    transforms: number,
    jointCount: number,
    out: number,
  ): number;
}

/** Buffers for {@link Kinematics.skinPositions}, all inside wasm memory. */
export interface SkinningBuffers {
  /** Vertex count V. */
  readonly vertexCount: number;
  /** Joint count J. */
  readonly jointCount: number;
  /** `[V,3]` rest positions. */
  readonly rest: WasmBuffer<Float32Array>;
  /** `[V,8]` joint index per influence, one byte each. */
  readonly joints: WasmBuffer<Uint8Array>;
  /** `[V,8]` weight per influence. */
  readonly weights: WasmBuffer<Float32Array>;
  /** `[J,4,4]` skinning transforms, column-major. */
  readonly transforms: WasmBuffer<Float32Array>;
  /** `[V,3]` skinned positions (output). */
  readonly out: WasmBuffer<Float32Array>;
}

/** Where the module is served from; vite rewrites this URL for dev and production builds. */
const DEFAULT_URL = new URL('../../wasm/pkg/atlas_kinematics.wasm', import.meta.url);

async function readModuleBytes(url: URL): Promise<ArrayBuffer> {
  if (url.protocol === 'file:') {
    // Node (vitest, benchmarks): fetch cannot read file URLs there.
    const { readFile } = await import('node:fs/promises');
    const bytes = await readFile(url);
    return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`Could not load the kinematics module ${url.href}: HTTP ${response.status}`);
  return response.arrayBuffer();
}

/**
 * The Rust→wasm kinematics core. Load it once with {@link Kinematics.load}; allocate buffers once;
 * call per frame.
 */
export class Kinematics {
  private readonly exports: Exports;

  private constructor(exports: Exports) {
    this.exports = exports;
  }

  /**
   * Instantiates the module.
   * @param source the module's URL or bytes; defaults to the copy built by `wasm/build.mjs`
   */
  static async load(source: URL | ArrayBuffer = DEFAULT_URL): Promise<Kinematics> {
    const bytes = source instanceof URL ? await readModuleBytes(source) : source;
    const { instance } = await WebAssembly.instantiate(bytes, {});
    const exports = instance.exports as unknown as Exports;
    const version = exports.atlas_abi_version();
    if (version !== ABI_VERSION) {
      throw new Error(`Kinematics module ABI ${version} does not match this build's ${ABI_VERSION}; rebuild wasm/`);
    }
    return new Kinematics(exports);
  }

  /** Allocates `length` floats in wasm memory. */
  allocF32(length: number): WasmBuffer<Float32Array> {
    return new WasmBuffer(this.exports.memory, Float32Array, this.alloc(length * 4), length);
  }

  /** Allocates `length` bytes in wasm memory. */
  allocU8(length: number): WasmBuffer<Uint8Array> {
    return new WasmBuffer(this.exports.memory, Uint8Array, this.alloc(length), length);
  }

  /** Returns a buffer's memory to the module. */
  free(buffer: WasmBuffer<Float32Array | Uint8Array | Uint32Array>): void {
    this.exports.atlas_free(buffer.ptr, buffer.byteLength);
  }

  /** Allocates every buffer {@link Kinematics.skinPositions} needs for `vertexCount` vertices. */
  createSkinningBuffers(vertexCount: number, jointCount: number): SkinningBuffers {
    return {
      vertexCount,
      jointCount,
      rest: this.allocF32(vertexCount * 3),
      joints: this.allocU8(vertexCount * MAX_INFLUENCES),
      weights: this.allocF32(vertexCount * MAX_INFLUENCES),
      transforms: this.allocF32(jointCount * 16),
      out: this.allocF32(vertexCount * 3),
    };
  }

  /**
   * Linear blend skinning with 8 influences: `out_i = Σ_k w_ik G_{j_ik} rest_i`.
   * @throws KinematicsError on a bad joint index, non-finite transforms or mismatched lengths
   */
  skinPositions(b: SkinningBuffers): void {
    const code = this.exports.atlas_skin_positions(
      b.rest.ptr,
      b.joints.ptr,
      b.weights.ptr,
      b.vertexCount,
      b.transforms.ptr,
      b.jointCount,
      b.out.ptr,
    );
    if (code !== 0) throw new KinematicsError('skinPositions', code);
  }

  private alloc(bytes: number): number {
    const ptr = this.exports.atlas_alloc(bytes);
    if (ptr === 0 && bytes > 0) throw new Error(`Kinematics module is out of memory (asked for ${bytes} bytes)`);
    return ptr;
  }
}
