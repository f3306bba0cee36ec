/** glTF component types (`accessor.componentType`). */
export const COMPONENT = { u8: 5121, u16: 5123, u32: 5125, f32: 5126 } as const;

/** What an accessor holds per element. */
export type AccessorType = 'SCALAR' | 'VEC2' | 'VEC3' | 'VEC4' | 'MAT4';

const WIDTH: Record<AccessorType, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;

type Data = Float32Array | Uint16Array | Uint32Array | Uint8Array;

function componentOf(data: Data): number {
  if (data instanceof Float32Array) return COMPONENT.f32;
  if (data instanceof Uint16Array) return COMPONENT.u16;
  if (data instanceof Uint32Array) return COMPONENT.u32;
  return COMPONENT.u8;
}

/** Per-component minimum and maximum of `[count, width]` row-major `data`. */
function bounds(data: ArrayLike<number>, width: number): { min: number[]; max: number[] } {
  const min = new Array<number>(width).fill(Number.POSITIVE_INFINITY);
  const max = new Array<number>(width).fill(Number.NEGATIVE_INFINITY);
  for (let i = 0; i < data.length; i++) {
    const c = i % width;
    if (data[i] < min[c]) min[c] = data[i];
    if (data[i] > max[c]) max[c] = data[i];
  }
  return { min, max };
}

/** A glTF JSON object, as loose as the format: the writer fills `buffers`, `bufferViews`, `accessors`. */
export type GltfJson = Record<string, unknown> & {
  asset: { version: string; generator?: string };
  accessors?: Record<string, unknown>[];
  bufferViews?: Record<string, unknown>[];
  buffers?: Record<string, unknown>[];
};

/**
 * Collects the binary data of one glTF file (one buffer) and the accessors and buffer views that
 * describe it, then writes the file as GLB (binary container) or as `.gltf` with the buffer embedded as
 * a base64 data URI. Every buffer view starts on a 4-byte boundary, as the spec asks of vertex data.
 */
export class GltfWriter {
  private readonly chunks: Uint8Array[] = [];
  private byteLength = 0;
  private readonly views: Record<string, unknown>[] = [];
  private readonly accessors: Record<string, unknown>[] = [];

  /** Appends `data` as a buffer view; returns its index. */
  addBufferView(data: Data, target?: 'vertex' | 'index'): number {
    const pad = (4 - (this.byteLength % 4)) % 4;
    if (pad) this.push(new Uint8Array(pad));
    const view: Record<string, unknown> = { buffer: 0, byteOffset: this.byteLength, byteLength: data.byteLength };
    if (target) view.target = target === 'vertex' ? ARRAY_BUFFER : ELEMENT_ARRAY_BUFFER;
    this.push(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    this.views.push(view);
    return this.views.length - 1;
  }

  /**
   * Adds an accessor over `data` (`[count, width(type)]` row-major) in a new buffer view.
   * @param options `bounds` writes min/max (required for POSITION); `target` marks vertex or index data
   * @returns the accessor's index
   */
  addAccessor(
    data: Data,
    type: AccessorType,
    options: { bounds?: boolean; target?: 'vertex' | 'index'; normalized?: boolean } = {},
  ): number {
    const width = WIDTH[type];
    if (data.length % width !== 0) throw new Error(`GltfWriter: ${data.length} values are not whole ${type}s`);
    const accessor: Record<string, unknown> = {
      bufferView: this.addBufferView(data, options.target),
      componentType: componentOf(data),
      count: data.length / width,
      type,
    };
    if (options.normalized) accessor.normalized = true;
    if (options.bounds) Object.assign(accessor, bounds(data, width));
    this.accessors.push(accessor);
    return this.accessors.length - 1;
  }

  /**
   * Adds a sparse VEC3 float accessor: `count` elements, zero except at `indices` (`[n]` strictly
   * increasing) where they are `values` (`[n,3]` row-major). min/max include the implicit zeros where
   * `n < count`.
   * @returns the accessor's index
   */
  addSparseVec3(count: number, indices: Uint16Array | Uint32Array, values: Float32Array): number {
    const n = values.length / 3;
    if (n === 0) {
      // An accessor without data is all zeros; a sparse one must hold at least one entry.
      this.accessors.push({ componentType: COMPONENT.f32, count, type: 'VEC3', min: [0, 0, 0], max: [0, 0, 0] });
      return this.accessors.length - 1;
    }
    const indexView = this.addBufferView(indices);
    const { min, max } = bounds(values, 3);
    if (n < count) {
      for (let c = 0; c < 3; c++) {
        min[c] = Math.min(min[c], 0);
        max[c] = Math.max(max[c], 0);
      }
    }
    this.accessors.push({
      componentType: COMPONENT.f32,
      count,
      type: 'VEC3',
      min,
      max,
      sparse: {
        count: n,
        indices: { bufferView: indexView, componentType: componentOf(indices) },
        values: { bufferView: this.addBufferView(values) },
      },
    });
    return this.accessors.length - 1;
  }

  /** Fills `json`'s buffers, buffer views and accessors and returns the GLB file's bytes. */
  toGlb(json: GltfJson): Uint8Array {
    const bin = this.binary();
    const text = new TextEncoder().encode(JSON.stringify(this.complete(json, undefined)));
    const jsonLength = Math.ceil(text.length / 4) * 4;
    const binLength = bin.length;
    const total = 12 + 8 + jsonLength + 8 + binLength;
    const out = new Uint8Array(total);
    const dv = new DataView(out.buffer);
    dv.setUint32(0, 0x46546c67, true); // 'glTF'
    dv.setUint32(4, 2, true);
    dv.setUint32(8, total, true);
    dv.setUint32(12, jsonLength, true);
    dv.setUint32(16, 0x4e4f534a, true); // 'JSON'
    out.set(text, 20);
    out.fill(0x20, 20 + text.length, 20 + jsonLength);
    dv.setUint32(20 + jsonLength, binLength, true);
    dv.setUint32(24 + jsonLength, 0x004e4942, true); // 'BIN\0'
    out.set(bin, 28 + jsonLength);
    return out;
  }

  /** Fills `json`'s buffers, buffer views and accessors and returns a `.gltf` text with an embedded buffer. */
  toGltf(json: GltfJson): string {
    const bin = this.binary();
    let binary = '';
    const step = 0x8000;
    for (let i = 0; i < bin.length; i += step) binary += String.fromCharCode(...bin.subarray(i, i + step));
    return JSON.stringify(this.complete(json, `data:application/octet-stream;base64,${btoa(binary)}`));
  }

  private complete(json: GltfJson, uri: string | undefined): GltfJson {
    const length = Math.ceil(this.byteLength / 4) * 4;
    const buffer: Record<string, unknown> = { byteLength: length };
    if (uri) buffer.uri = uri;
    return { ...json, buffers: [buffer], bufferViews: this.views, accessors: this.accessors };
  }

  private binary(): Uint8Array {
    const out = new Uint8Array(Math.ceil(this.byteLength / 4) * 4);
    let at = 0;
    for (const c of this.chunks) {
      out.set(c, at);
      at += c.length;
    }
    return out;
  }

  private push(bytes: Uint8Array): void {
    this.chunks.push(bytes.slice());
    this.byteLength += bytes.length;
  }
}
