/**
 * Ways to break a model folder, for the loader's fuzz test: byte flips, truncations, edits of
 * `model.json` and of safetensors headers, and finite but wrong tensor values. Each mutation takes the
 * folder's files by name and returns the broken copy; the originals are never changed.
 */

/** A model folder's files by name (`model.json`, `*.safetensors`, `*.onnx`). */
export type ModelFiles = Map<string, ArrayBuffer>;

/** A seeded source of numbers in [0, 1). */
export type Random = () => number;

const pick = <T>(rnd: Random, items: readonly T[]): T => items[Math.floor(rnd() * items.length)];

/** The header of a safetensors file and where its data starts. */
export function readHeader(bytes: ArrayBuffer): { header: Record<string, unknown>; dataStart: number } {
  const length = Number(new DataView(bytes).getBigUint64(0, true));
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(bytes, 8, length)));
  return { header, dataStart: 8 + length };
}

/** A safetensors file with a new header and the old data section. */
export function withHeader(bytes: ArrayBuffer, header: unknown): ArrayBuffer {
  const { dataStart } = readHeader(bytes);
  const json = new TextEncoder().encode(JSON.stringify(header));
  const out = new Uint8Array(8 + json.length + (bytes.byteLength - dataStart));
  new DataView(out.buffer).setBigUint64(0, BigInt(json.length), true);
  out.set(json, 8);
  out.set(new Uint8Array(bytes, dataStart), 8 + json.length);
  return out.buffer;
}

/** Flips 1–4 random bits in `[from, to)` of a copy. */
export function flipBytes(bytes: ArrayBuffer, rnd: Random, from = 0, to = bytes.byteLength): ArrayBuffer {
  const out = new Uint8Array(bytes.slice(0));
  const flips = 1 + Math.floor(rnd() * 4);
  for (let k = 0; k < flips; k++) out[from + Math.floor(rnd() * (to - from))] ^= 1 << Math.floor(rnd() * 8);
  return out.buffer;
}

/** Cuts a copy at a random length below the file's. */
export function truncate(bytes: ArrayBuffer, rnd: Random): ArrayBuffer {
  return bytes.slice(0, Math.floor(rnd() * bytes.byteLength));
}

type Json = Record<string, unknown> | unknown[];

/** Every path to a value inside `root` (object keys and array indices), up to `depth` levels deep. */
function paths(root: unknown, depth: number, prefix: (string | number)[] = []): (string | number)[][] {
  if (depth === 0 || root === null || typeof root !== 'object') return [];
  const keys: (string | number)[] = Array.isArray(root) ? root.map((_, i) => i) : Object.keys(root);
  const out: (string | number)[][] = [];
  for (const k of keys) {
    const p = [...prefix, k];
    out.push(p, ...paths((root as Record<string | number, unknown>)[k], depth - 1, p));
  }
  return out;
}

/** Values that break a field in a different way each: wrong types, absurd sizes, non-finite stand-ins. */
const WRONG_VALUES: unknown[] = [
  null,
  -1,
  0,
  1e300,
  2 ** 53 + 2,
  -1e300,
  0.5,
  'NaN',
  'Infinity',
  '',
  true,
  [],
  {},
  [null],
  [1e300, 1e300],
];

/**
 * One random structural edit of a JSON document: delete a field, or replace it with one of
 * {@link WRONG_VALUES}.
 * @returns the edited document and a description of the edit
 */
export function editJsonRandomly(doc: unknown, rnd: Random, depth = 4): { doc: unknown; edit: string } {
  const copy = structuredClone(doc) as Json;
  const all = paths(copy, depth);
  const path = pick(rnd, all);
  let parent: unknown = copy;
  for (const k of path.slice(0, -1)) parent = (parent as Record<string | number, unknown>)[k];
  const key = path[path.length - 1];
  const container = parent as Record<string | number, unknown>;
  if (rnd() < 0.3) {
    if (Array.isArray(container)) container.splice(Number(key), 1);
    else delete container[key];
    return { doc: copy, edit: `delete ${path.join('.')}` };
  }
  const value = pick(rnd, WRONG_VALUES);
  container[key] = structuredClone(value);
  return { doc: copy, edit: `${path.join('.')} = ${JSON.stringify(value)}` };
}

/** JSON text of a document as an ArrayBuffer. */
export function jsonBytes(doc: unknown): ArrayBuffer {
  return new TextEncoder().encode(JSON.stringify(doc)).buffer as ArrayBuffer;
}

/** JSON document of an ArrayBuffer. */
export function parseJson(bytes: ArrayBuffer): unknown {
  return JSON.parse(new TextDecoder().decode(bytes));
}

/**
 * A copy of a safetensors file with one F32 element of tensor `name` set to `value` (the header is
 * kept, so only the values are wrong).
 */
export function setF32(bytes: ArrayBuffer, name: string, index: number, value: number): ArrayBuffer {
  const { header, dataStart } = readHeader(bytes);
  const entry = header[name] as { dtype: string; data_offsets: [number, number] };
  if (entry.dtype !== 'F32') throw new Error(`${name} is ${entry.dtype}, not F32`);
  const out = bytes.slice(0);
  new DataView(out).setFloat32(dataStart + entry.data_offsets[0] + index * 4, value, true);
  return out;
}

/** A copy of a safetensors file with one U32 element of tensor `name` set to `value`. */
export function setU32(bytes: ArrayBuffer, name: string, index: number, value: number): ArrayBuffer {
  const { header, dataStart } = readHeader(bytes);
  const entry = header[name] as { dtype: string; data_offsets: [number, number] };
  if (entry.dtype !== 'U32') throw new Error(`${name} is ${entry.dtype}, not U32`);
  const out = bytes.slice(0);
  new DataView(out).setUint32(dataStart + entry.data_offsets[0] + index * 4, value, true);
  return out;
}

/** A copy of a safetensors file with one F16 element of tensor `name` set to the bit pattern `bits`. */
export function setF16Bits(bytes: ArrayBuffer, name: string, index: number, bits: number): ArrayBuffer {
  const { header, dataStart } = readHeader(bytes);
  const entry = header[name] as { dtype: string; data_offsets: [number, number] };
  if (entry.dtype !== 'F16') throw new Error(`${name} is ${entry.dtype}, not F16`);
  const out = bytes.slice(0);
  new DataView(out).setUint16(dataStart + entry.data_offsets[0] + index * 2, bits, true);
  return out;
}

/** A copy of a safetensors file with `extra` bytes appended as one more U8 tensor named `name`. */
export function appendTensor(bytes: ArrayBuffer, name: string, extra: number): ArrayBuffer {
  const { header, dataStart } = readHeader(bytes);
  const dataLength = bytes.byteLength - dataStart;
  header[name] = { dtype: 'U8', shape: [extra], data_offsets: [dataLength, dataLength + extra] };
  const withEntry = new Uint8Array(withHeader(bytes, header));
  const out = new Uint8Array(withEntry.length + extra);
  out.set(withEntry);
  return out.buffer;
}

/** The object at `path` inside a parsed JSON document, for edits; throws where there is none. */
export function node(doc: unknown, ...path: (string | number)[]): Record<string, unknown> {
  let at: unknown = doc;
  for (const k of path) at = (at as Record<string | number, unknown>)?.[k];
  if (at === null || typeof at !== 'object') throw new Error(`no object at ${path.join('.')}`);
  return at as Record<string, unknown>;
}

/**
 * The folder with only the first `components` surface components (`shape.basis` cut, `model.json`'s
 * counts, sizes and hashes to match): a valid model that loads several times faster, so that a fuzz run
 * of a thousand cases stays short.
 */
export async function withFewerComponents(files: ModelFiles, components: number): Promise<ModelFiles> {
  const bases = files.get('bases.safetensors') as ArrayBuffer;
  const { header, dataStart } = readHeader(bases);
  const entries = Object.entries(header).filter(([k]) => k !== '__metadata__') as [
    string,
    { dtype: string; shape: number[]; data_offsets: [number, number] },
  ][];
  entries.sort((a, b) => a[1].data_offsets[0] - b[1].data_offsets[0]);
  const parts: Uint8Array[] = [];
  const out: Record<string, unknown> = { __metadata__: header.__metadata__ };
  let at = 0;
  for (const [name, e] of entries) {
    let bytes = new Uint8Array(bases, dataStart + e.data_offsets[0], e.data_offsets[1] - e.data_offsets[0]);
    let shape = e.shape;
    if (name === 'shape.basis') {
      shape = [components, ...e.shape.slice(1)];
      bytes = bytes.subarray(0, (bytes.length / e.shape[0]) * components);
    }
    out[name] = { dtype: e.dtype, shape, data_offsets: [at, at + bytes.length] };
    parts.push(bytes);
    at += bytes.length;
  }
  const data = new Uint8Array(at);
  let k = 0;
  for (const p of parts) {
    data.set(p, k);
    k += p.length;
  }
  const cut = new Uint8Array(withHeader(bases.slice(0, dataStart), out).byteLength + data.length);
  cut.set(new Uint8Array(withHeader(bases.slice(0, dataStart), out)));
  cut.set(data, cut.length - data.length);
  const meta = parseJson(files.get('model.json') as ArrayBuffer) as Record<string, unknown>;
  meta.shapeComponents = components;
  node(meta, 'tensors', 'shape.basis').shape = [
    components,
    ...(node(meta, 'tensors', 'shape.basis').shape as number[]).slice(1),
  ];
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', cut));
  node(meta, 'files', 'bases.safetensors').bytes = cut.length;
  node(meta, 'files', 'bases.safetensors').sha256 = Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
  return new Map([...files, ['bases.safetensors', cut.buffer], ['model.json', jsonBytes(meta)]]);
}
