/** Element types ATLAS Web reads from safetensors files. */
export type TensorDtype = 'F32' | 'F16' | 'I32' | 'U32' | 'I16' | 'U16' | 'U8' | 'I8';

const DTYPE_BYTES: Record<TensorDtype, number> = { F32: 4, F16: 2, I32: 4, U32: 4, I16: 2, U16: 2, U8: 1, I8: 1 };

/** One tensor of a safetensors file: its type, shape and little-endian bytes. */
export interface RawTensor {
  /** Element type. */
  dtype: TensorDtype;
  /** Shape, outermost first (row-major). */
  shape: number[];
  /** The tensor's bytes, a view into the file (no copy). */
  bytes: Uint8Array;
}

/** A model file is unusable; the message names the file and the field. */
export class ModelFormatError extends Error {
  /** File the problem is in. */
  readonly file: string;
  /** Field or tensor the problem is in. */
  readonly field: string;
  /**
   * @param file the file's name
   * @param field the field or tensor
   * @param problem what is wrong with it
   */
  constructor(file: string, field: string, problem: string) {
    super(`${file}: ${field}: ${problem}`);
    this.name = 'ModelFormatError';
    this.file = file;
    this.field = field;
  }
}

/**
 * Parses a safetensors file (8-byte little-endian header length, JSON header, data) without copying.
 * Checks every offset, dtype and shape against the file's length, so a truncated or corrupt file
 * fails here with a {@link ModelFormatError} instead of giving wrong numbers later.
 * @param file the file's name, for errors
 * @param buffer the whole file
 * @returns tensors by name (the `__metadata__` entry is skipped)
 */
export function parseSafetensors(file: string, buffer: ArrayBuffer): Map<string, RawTensor> {
  if (buffer.byteLength < 8)
    throw new ModelFormatError(file, 'header', `file is ${buffer.byteLength} bytes, too short`);
  const headerLength = Number(new DataView(buffer).getBigUint64(0, true));
  if (headerLength > buffer.byteLength - 8) {
    throw new ModelFormatError(file, 'header', `header length ${headerLength} exceeds the file (truncated?)`);
  }
  let header: Record<string, unknown>;
  try {
    header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 8, headerLength)));
  } catch (error) {
    throw new ModelFormatError(file, 'header', `is not valid JSON (${String(error)})`);
  }
  if (header === null || typeof header !== 'object' || Array.isArray(header)) {
    throw new ModelFormatError(file, 'header', 'is not a JSON object');
  }
  const dataStart = 8 + headerLength;
  const dataLength = buffer.byteLength - dataStart;
  const tensors = new Map<string, RawTensor>();
  const ranges: [number, number, string][] = [];
  for (const [name, entry] of Object.entries(header)) {
    if (name === '__metadata__') {
      checkMetadata(file, entry);
      continue;
    }
    if (entry === null || typeof entry !== 'object' || Array.isArray(entry)) {
      throw new ModelFormatError(file, name, `header entry is ${JSON.stringify(entry)}, not an object`);
    }
    const e = entry as { dtype?: unknown; shape?: unknown; data_offsets?: unknown };
    if (typeof e.dtype !== 'string' || !(e.dtype in DTYPE_BYTES)) {
      throw new ModelFormatError(file, name, `unsupported dtype ${JSON.stringify(e.dtype)}`);
    }
    const dtype = e.dtype as TensorDtype;
    if (!Array.isArray(e.shape) || !e.shape.every((d) => Number.isInteger(d) && d >= 0)) {
      throw new ModelFormatError(file, name, `bad shape ${JSON.stringify(e.shape)}`);
    }
    const shape = e.shape as number[];
    // A product past 2^53 would lose integers and could match a short byte range by accident.
    if (shape.reduce((a, b) => a * b, 1) > buffer.byteLength) {
      throw new ModelFormatError(file, name, `shape [${shape}] has more elements than the file has bytes`);
    }
    const offsets = e.data_offsets;
    if (!Array.isArray(offsets) || offsets.length !== 2 || !offsets.every((o) => Number.isInteger(o) && o >= 0)) {
      throw new ModelFormatError(file, name, `bad data_offsets ${JSON.stringify(offsets)}`);
    }
    const [begin, end] = offsets as [number, number];
    const want = shape.reduce((a, b) => a * b, 1) * DTYPE_BYTES[dtype];
    if (end - begin !== want) {
      throw new ModelFormatError(
        file,
        name,
        `holds ${end - begin} bytes but ${dtype}[${shape.join(',')}] needs ${want}`,
      );
    }
    if (end > dataLength) {
      throw new ModelFormatError(file, name, `data ends at byte ${end} beyond the file's ${dataLength} (truncated?)`);
    }
    tensors.set(name, { dtype, shape, bytes: new Uint8Array(buffer, dataStart + begin, want) });
    ranges.push([begin, end, name]);
  }
  checkCoverage(file, ranges, dataLength);
  return tensors;
}

/** `__metadata__`: a flat object of strings (the safetensors format's rule). */
function checkMetadata(file: string, entry: unknown): void {
  if (entry === null || typeof entry !== 'object' || Array.isArray(entry)) {
    throw new ModelFormatError(file, '__metadata__', 'must be an object of strings');
  }
  for (const [key, value] of Object.entries(entry)) {
    if (typeof value !== 'string') {
      throw new ModelFormatError(file, `__metadata__.${key}`, `must be a string, got ${JSON.stringify(value)}`);
    }
  }
}

/**
 * The data section must be indexed entirely and without holes or overlaps (the safetensors format's
 * rule): two tensors sharing bytes would change together, and unindexed bytes are data nobody checked.
 * @param ranges `[begin, end, name]` per tensor, bytes from the start of the data section
 */
function checkCoverage(file: string, ranges: [number, number, string][], dataLength: number): void {
  ranges.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  let at = 0;
  let previous = '(start of data)';
  for (const [begin, end, name] of ranges) {
    if (begin < at) throw new ModelFormatError(file, name, `bytes ${begin}..${end} overlap ${previous}'s`);
    if (begin > at) throw new ModelFormatError(file, name, `bytes ${at}..${begin} before it belong to no tensor`);
    at = end;
    previous = name;
  }
  if (at !== dataLength) {
    throw new ModelFormatError(file, previous, `the data section has ${dataLength - at} bytes after it in no tensor`);
  }
}

/** Converts IEEE half-precision bits (binary16: sign, 5 exponent bits, 10 fraction bits) to a float. */
export function halfToFloat(h: number): number {
  const sign = h & 0x8000 ? -1 : 1;
  const exponent = (h >> 10) & 0x1f;
  const fraction = h & 0x3ff;
  if (exponent === 0) return sign * 2 ** -14 * (fraction / 1024);
  if (exponent === 31) return fraction ? Number.NaN : sign * Number.POSITIVE_INFINITY;
  return sign * 2 ** (exponent - 15) * (1 + fraction / 1024);
}

let halfTable: Float32Array | null = null;

/**
 * Widens float16 values to float32, exactly (every binary16 value, subnormals included, is a float32
 * value; NaNs come out as NaN). Through a 65,536-entry table built once: 5.2 M values of `shape.basis` in
 * a few tens of milliseconds, where calling {@link halfToFloat} per value takes several times longer.
 * @param half `[n]` binary16 bit patterns
 * @returns `[n]` the same values as float32
 */
export function decodeHalf(half: Uint16Array): Float32Array {
  if (!halfTable) {
    halfTable = new Float32Array(65536);
    for (let h = 0; h < 65536; h++) halfTable[h] = halfToFloat(h);
  }
  const table = halfTable;
  const out = new Float32Array(half.length);
  for (let i = 0; i < half.length; i++) out[i] = table[half[i]];
  return out;
}

/**
 * A tensor's values as a typed array (F16 widened to F32; a copy where the bytes are unaligned).
 * @param file the file's name, for errors
 * @param name the tensor's name, for errors
 */
export function tensorValues(
  file: string,
  name: string,
  t: RawTensor,
): Float32Array | Int32Array | Uint32Array | Int16Array | Uint16Array | Uint8Array | Int8Array {
  const aligned = (n: number) => (t.bytes.byteOffset % n === 0 ? t.bytes : t.bytes.slice());
  const count = t.shape.reduce((a, b) => a * b, 1);
  switch (t.dtype) {
    case 'F32': {
      const b = aligned(4);
      return new Float32Array(b.buffer, b.byteOffset, count);
    }
    case 'F16': {
      const b = aligned(2);
      return decodeHalf(new Uint16Array(b.buffer, b.byteOffset, count));
    }
    case 'I32': {
      const b = aligned(4);
      return new Int32Array(b.buffer, b.byteOffset, count);
    }
    case 'U32': {
      const b = aligned(4);
      return new Uint32Array(b.buffer, b.byteOffset, count);
    }
    case 'I16': {
      const b = aligned(2);
      return new Int16Array(b.buffer, b.byteOffset, count);
    }
    case 'U16': {
      const b = aligned(2);
      return new Uint16Array(b.buffer, b.byteOffset, count);
    }
    case 'U8':
      return t.bytes;
    case 'I8':
      return new Int8Array(t.bytes.buffer, t.bytes.byteOffset, count);
    default:
      throw new ModelFormatError(file, name, `unsupported dtype ${String(t.dtype)}`);
  }
}
