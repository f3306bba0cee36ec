/**
 * The float32 initialisers of an ONNX graph, read straight from its protobuf bytes: enough to run a
 * small MLP (the pose prior's decoder) in TypeScript with its exact weights, without onnxruntime.
 * Wire format: ModelProto.graph = field 7, GraphProto.initializer = field 5, TensorProto fields
 * dims = 1, data_type = 2, float_data = 4, name = 8, raw_data = 9, data_location = 14.
 */

/** One float32 initialiser: `values` row-major in `dims`. */
export interface OnnxTensor {
  /** Its shape. */
  dims: number[];
  /** `[∏dims]` row-major values. */
  values: Float32Array;
}

const FLOAT = 1;

class Reader {
  pos: number;
  constructor(
    readonly bytes: Uint8Array,
    start: number,
    readonly end: number,
  ) {
    this.pos = start;
  }

  varint(): number {
    let value = 0;
    let scale = 1;
    for (;;) {
      if (this.pos >= this.end) throw new Error('ONNX: truncated varint');
      const b = this.bytes[this.pos++];
      value += (b & 0x7f) * scale;
      if (b < 0x80) return value;
      scale *= 128;
    }
  }

  /** Skips a field of wire type `wire`, or returns the [start, end) of a length-delimited one. */
  field(wire: number): [number, number] | null {
    if (wire === 0) this.varint();
    else if (wire === 1) this.pos += 8;
    else if (wire === 5) this.pos += 4;
    else if (wire === 2) {
      const n = this.varint();
      const start = this.pos;
      this.pos += n;
      if (this.pos > this.end) throw new Error('ONNX: truncated field');
      return [start, this.pos];
    } else throw new Error(`ONNX: unsupported wire type ${wire}`);
    return null;
  }
}

function each(
  bytes: Uint8Array,
  start: number,
  end: number,
  visit: (tag: number, r: Reader, wire: number) => boolean,
): void {
  const r = new Reader(bytes, start, end);
  while (r.pos < end) {
    const key = r.varint();
    const tag = Math.floor(key / 8);
    const wire = key % 8;
    if (!visit(tag, r, wire)) r.field(wire);
  }
}

function readTensor(bytes: Uint8Array, start: number, end: number): { name: string; tensor?: OnnxTensor } {
  const dims: number[] = [];
  let type = 0;
  let name = '';
  const found: { raw: [number, number] | null } = { raw: null };
  let floats: number[] | null = null;
  let external = false;
  each(bytes, start, end, (tag, r, wire) => {
    if (tag === 1 && wire === 0) dims.push(r.varint());
    else if (tag === 1 && wire === 2) {
      const [s, e] = r.field(2) as [number, number];
      const p = new Reader(bytes, s, e);
      while (p.pos < e) dims.push(p.varint());
    } else if (tag === 2 && wire === 0) type = r.varint();
    else if (tag === 8 && wire === 2) {
      const [s, e] = r.field(2) as [number, number];
      name = new TextDecoder().decode(bytes.subarray(s, e));
    } else if (tag === 9 && wire === 2) found.raw = r.field(2);
    else if (tag === 4 && wire === 2) {
      const [s, e] = r.field(2) as [number, number];
      const view = new DataView(bytes.buffer, bytes.byteOffset + s, e - s);
      floats = Array.from({ length: (e - s) / 4 }, (_, i) => view.getFloat32(4 * i, true));
    } else if (tag === 14 && wire === 0) external = r.varint() === 1;
    else return false;
    return true;
  });
  if (type !== FLOAT) return { name };
  if (external) throw new Error(`ONNX: initialiser ${name} keeps its data in an external file`);
  const count = dims.reduce((a, b) => a * b, 1);
  let values: Float32Array;
  if (found.raw) {
    const [s, e] = found.raw;
    if (e - s !== 4 * count) throw new Error(`ONNX: initialiser ${name} has ${e - s} bytes for ${count} floats`);
    const view = new DataView(bytes.buffer, bytes.byteOffset + s, e - s);
    values = Float32Array.from({ length: count }, (_, i) => view.getFloat32(4 * i, true));
  } else {
    values = Float32Array.from(floats ?? []);
    if (values.length !== count) throw new Error(`ONNX: initialiser ${name} has ${values.length} floats for ${count}`);
  }
  return { name, tensor: { dims, values } };
}

/**
 * Every float32 initialiser of the ONNX model `bytes`, by name.
 * @throws Error for a truncated file or data kept outside it
 */
export function readOnnxInitializers(bytes: Uint8Array): Map<string, OnnxTensor> {
  const out = new Map<string, OnnxTensor>();
  each(bytes, 0, bytes.length, (tag, r, wire) => {
    if (tag !== 7 || wire !== 2) return false;
    const [gs, ge] = r.field(2) as [number, number];
    each(bytes, gs, ge, (gtag, gr, gwire) => {
      if (gtag !== 5 || gwire !== 2) return false;
      const [ts, te] = gr.field(2) as [number, number];
      const { name, tensor } = readTensor(bytes, ts, te);
      if (tensor) out.set(name, tensor);
      return true;
    });
    return true;
  });
  return out;
}
