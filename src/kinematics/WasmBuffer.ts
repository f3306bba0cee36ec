import type { BufferElement } from './bufferIds';

/** Typed-array constructors a {@link WasmBuffer} can view wasm memory as. */
export type WasmArrayType = Float32ArrayConstructor | Uint8ArrayConstructor | Uint32ArrayConstructor;

/** The typed array that views each element type of the buffer tables. */
export const ARRAY_TYPE: Readonly<Record<BufferElement, WasmArrayType>> = {
  f32: Float32Array,
  u32: Uint32Array,
  u8: Uint8Array,
};

/**
 * One long-lived allocation inside the kinematics module's linear memory, seen as a typed array.
 * Allocate once, write and read through {@link WasmBuffer.view} every frame: no copies, no allocation
 * on the hot path. Growing wasm memory detaches old views, so `view` re-creates the array when the
 * memory's buffer has changed.
 */
export class WasmBuffer<T extends Float32Array | Uint8Array | Uint32Array> {
  /** Byte offset of the allocation in wasm memory. */
  readonly ptr: number;
  /** Number of elements. */
  readonly length: number;
  private readonly memory: WebAssembly.Memory;
  private readonly type: WasmArrayType;
  private cached: T | null = null;

  /**
   * @param memory the module's memory
   * @param type element type
   * @param ptr byte offset returned by `atlas_alloc`
   * @param length element count
   */
  constructor(memory: WebAssembly.Memory, type: WasmArrayType, ptr: number, length: number) {
    this.memory = memory;
    this.type = type;
    this.ptr = ptr;
    this.length = length;
  }

  /** Size of the allocation in bytes. */
  get byteLength(): number {
    return this.length * this.type.BYTES_PER_ELEMENT;
  }

  /** A typed array over the allocation, valid until the next call into wasm that may grow memory. */
  get view(): T {
    if (this.cached === null || this.cached.buffer !== this.memory.buffer) {
      this.cached = new this.type(this.memory.buffer, this.ptr, this.length) as T;
    }
    return this.cached;
  }
}
