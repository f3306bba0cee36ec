/**
 * A small glTF 2.0 reader for the export tests, written from the spec and independent of the exporter
 * and of three.js: GLB and embedded `.gltf`, accessors (sparse too), node world transforms, and
 * 8-influence LBS of a skinned primitive with the mesh's morph weights.
 */
/** The parts of a glTF node the tests read. */
export interface GltfNode {
  name?: string;
  children?: number[];
  translation?: number[];
  rotation?: number[];
  scale?: number[];
  mesh?: number;
  skin?: number;
}

interface Accessor {
  bufferView?: number;
  byteOffset?: number;
  componentType: number;
  count: number;
  type: string;
  sparse?: { count: number; indices: { bufferView: number; componentType: number }; values: { bufferView: number } };
}

/** The parts of a glTF JSON the tests read. */
export interface GltfJsonFile {
  buffers: { uri?: string; byteLength: number }[];
  bufferViews: { byteOffset: number; byteLength: number }[];
  accessors: Accessor[];
  nodes: GltfNode[];
  scene?: number;
  scenes: { nodes: number[] }[];
  meshes: {
    weights?: number[];
    extras?: { targetNames?: string[] };
    primitives: { attributes: Record<string, number>; indices: number; targets?: { POSITION: number }[] }[];
  }[];
  skins: { joints: number[]; inverseBindMatrices: number }[];
  animations?: {
    name?: string;
    samplers: { input: number; output: number }[];
    channels: { sampler: number; target: { node: number; path: string } }[];
  }[];
  extensionsUsed?: string[];
  extensions?: Record<string, unknown>;
}

const WIDTH: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const ARRAYS: Record<
  number,
  Float32ArrayConstructor | Uint16ArrayConstructor | Uint32ArrayConstructor | Uint8ArrayConstructor
> = {
  5126: Float32Array,
  5123: Uint16Array,
  5125: Uint32Array,
  5121: Uint8Array,
};

/** A parsed glTF file: its JSON and its one buffer. */
export interface GltfFile {
  json: GltfJsonFile;
  bin: Uint8Array;
}

/** Reads a GLB (bytes) or an embedded `.gltf` (text). */
export function readGltf(file: Uint8Array | string): GltfFile {
  if (typeof file === 'string') {
    const json = JSON.parse(file) as GltfJsonFile;
    const uri = json.buffers[0].uri ?? '';
    const bin = Uint8Array.from(Buffer.from(uri.slice(uri.indexOf(',') + 1), 'base64'));
    return { json, bin };
  }
  const dv = new DataView(file.buffer, file.byteOffset, file.byteLength);
  if (dv.getUint32(0, true) !== 0x46546c67) throw new Error('not a GLB');
  const jsonLength = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(file.subarray(20, 20 + jsonLength))) as GltfJsonFile;
  const binLength = dv.getUint32(20 + jsonLength, true);
  return { json, bin: file.subarray(28 + jsonLength, 28 + jsonLength + binLength) };
}

function view(f: GltfFile, index: number, component: number, count: number, offset = 0) {
  const bv = f.json.bufferViews[index];
  const T = ARRAYS[component];
  const bytes = f.bin.slice(bv.byteOffset + offset, bv.byteOffset + offset + count * T.BYTES_PER_ELEMENT);
  return new T(bytes.buffer);
}

/** An accessor's values as numbers, `[count, width]` row-major (sparse substitution applied). */
export function readAccessor(f: GltfFile, index: number): Float64Array {
  const a = f.json.accessors[index];
  const width = WIDTH[a.type];
  const out = new Float64Array(a.count * width);
  if (a.bufferView !== undefined) out.set(view(f, a.bufferView, a.componentType, a.count * width, a.byteOffset ?? 0));
  if (a.sparse) {
    const idx = view(f, a.sparse.indices.bufferView, a.sparse.indices.componentType, a.sparse.count);
    const values = view(f, a.sparse.values.bufferView, a.componentType, a.sparse.count * width);
    idx.forEach((r, i) => {
      for (let c = 0; c < width; c++) out[r * width + c] = values[i * width + c];
    });
  }
  return out;
}

/** Column-major T·R·S of a node. */
export function nodeMatrix(node: GltfNode): Float64Array {
  const [x, y, z, w] = node.rotation ?? [0, 0, 0, 1];
  const s = node.scale ?? [1, 1, 1];
  const t = node.translation ?? [0, 0, 0];
  return Float64Array.from([
    (1 - 2 * (y * y + z * z)) * s[0],
    2 * (x * y + z * w) * s[0],
    2 * (x * z - y * w) * s[0],
    0,
    2 * (x * y - z * w) * s[1],
    (1 - 2 * (x * x + z * z)) * s[1],
    2 * (y * z + x * w) * s[1],
    0,
    2 * (x * z + y * w) * s[2],
    2 * (y * z - x * w) * s[2],
    (1 - 2 * (x * x + y * y)) * s[2],
    0,
    t[0],
    t[1],
    t[2],
    1,
  ]);
}

function mul(a: ArrayLike<number>, b: ArrayLike<number>): Float64Array {
  const o = new Float64Array(16);
  for (let c = 0; c < 4; c++)
    for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return o;
}

/** World matrices of every node, from the scene's roots, with `local` overriding nodes' own transforms. */
export function worldMatrices(f: GltfFile, local: (n: number) => Float64Array = (n) => nodeMatrix(f.json.nodes[n])) {
  const world: Float64Array[] = [];
  const visit = (n: number, parent: Float64Array | null) => {
    world[n] = parent ? mul(parent, local(n)) : local(n);
    for (const c of f.json.nodes[n].children ?? []) visit(c, world[n]);
  };
  for (const n of f.json.scenes[f.json.scene ?? 0].nodes) visit(n, null);
  return world;
}

/**
 * `[R,3]` vertices of mesh 0's first primitive, morphed by the mesh's weights and skinned with every
 * JOINTS_k/WEIGHTS_k set the file has (LBS: Σ w·world(joint)·IBM·v).
 */
export function skinnedPositions(f: GltfFile, world: Float64Array[]): Float64Array {
  const mesh = f.json.meshes[0];
  const prim = mesh.primitives[0];
  const p = readAccessor(f, prim.attributes.POSITION);
  (prim.targets ?? []).forEach((t, k) => {
    const w = mesh.weights?.[k] ?? 0;
    if (w === 0) return;
    const d = readAccessor(f, t.POSITION);
    for (let i = 0; i < p.length; i++) p[i] += w * d[i];
  });
  const skin = f.json.skins[0];
  const ibm = readAccessor(f, skin.inverseBindMatrices);
  const m = skin.joints.map((node, k) => mul(world[node], ibm.subarray(k * 16, k * 16 + 16)));
  const out = new Float64Array(p.length);
  for (let set = 0; prim.attributes[`JOINTS_${set}`] !== undefined; set++) {
    const joints = readAccessor(f, prim.attributes[`JOINTS_${set}`]);
    const weights = readAccessor(f, prim.attributes[`WEIGHTS_${set}`]);
    for (let v = 0; v < p.length / 3; v++) {
      const [x, y, z] = [p[v * 3], p[v * 3 + 1], p[v * 3 + 2]];
      for (let i = 0; i < 4; i++) {
        const w = weights[v * 4 + i];
        if (w === 0) continue;
        const a = m[joints[v * 4 + i]];
        for (let c = 0; c < 3; c++) out[v * 3 + c] += w * (a[c] * x + a[4 + c] * y + a[8 + c] * z + a[12 + c]);
      }
    }
  }
  return out;
}
