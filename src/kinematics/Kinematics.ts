import type { CorrectiveSet, SkeletonDescription } from '../model/ModelSource';
import { MeshBufferId } from './bufferIds';
import { CorrectiveMlp } from './CorrectiveMlp';
import { CpuMesh, type MeshSizes } from './CpuMesh';
import { ABI_VERSION, check, KinematicsError, type KinematicsExports } from './exports';
import { type KeypointDefinition, KeypointEvaluator } from './KeypointEvaluator';
import { Rig } from './Rig';
import { WasmBuffer } from './WasmBuffer';

export { ABI_VERSION, ErrorCode, KinematicsError } from './exports';

/** Influences per vertex, the crate's `skin::MAX_INFLUENCES`. */
export const MAX_INFLUENCES = 8;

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
  private readonly exports: KinematicsExports;

  private constructor(exports: KinematicsExports) {
    this.exports = exports;
  }

  /**
   * Instantiates the module.
   * @param source the module's URL or bytes; defaults to the copy built by `wasm/build.mjs`
   */
  static async load(source: URL | ArrayBuffer = DEFAULT_URL): Promise<Kinematics> {
    const bytes = source instanceof URL ? await readModuleBytes(source) : source;
    const { instance } = await WebAssembly.instantiate(bytes, {});
    const exports = instance.exports as unknown as KinematicsExports;
    const version = exports.atlas_abi_version();
    if (version !== ABI_VERSION) {
      throw new Error(`Kinematics module ABI ${version} does not match this build's ${ABI_VERSION}; rebuild wasm/`);
    }
    return new Kinematics(exports);
  }

  /**
   * The module's memory size in bytes. A wasm memory grows and never shrinks, so a count that keeps rising
   * over create/dispose cycles of rigs and meshes is a leak (tests/browser/memory.test.ts).
   */
  get memoryBytes(): number {
    return this.exports.memory.buffer.byteLength;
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
    check('skinPositions', code);
  }

  /**
   * Creates a rig from a skeleton description (copied into wasm memory). It starts in the zero pose
   * with zero attributes, unlimited, in `clamp` mode, already updated.
   * @throws KinematicsError for inconsistent lengths, NaN, a bad parent table or attribute
   */
  createRig(d: SkeletonDescription): Rig {
    const J = d.parents.length;
    const A = d.attributeKinds.length;
    const E = d.lengthJoints.length;
    const K = A === 0 ? 0 : d.skeletonBasis.length / A;
    if (!Number.isInteger(K)) throw new KinematicsError('createRig', 1);
    const arrays = [
      d.parents,
      d.restRotations,
      d.restOffsets,
      d.attributeKinds,
      d.attributeJoints,
      d.lengthStart,
      d.lengthJoints,
      d.lengthDirections,
      d.skeletonBasis,
      d.skeletonMean ?? null,
    ];
    const lengths = [J, J * 3, J * 3, A, A, A + 1, E, E * 3, K * A, A];
    const handle = this.withCopies('createRig', arrays, lengths, (p, status) =>
      this.exports.atlas_rig_new(J, p[0], p[1], p[2], A, p[3], p[4], p[5], E, p[6], p[7], K, p[8], p[9], status),
    );
    return new Rig(this.exports, handle);
  }

  /** Copies a model's pose correctives into wasm for their MLP stage (the GPU path's). */
  createCorrectiveMlp(set: CorrectiveSet): CorrectiveMlp {
    const s = set.sizes;
    const handle = this.withCopies('createCorrectiveMlp', [], [], (_, status) =>
      this.exports.atlas_correctives_new(
        s.groupCount,
        s.neighbourCount,
        s.hiddenWidth,
        s.outputWidth,
        s.vertexEntryCount,
        set.activation === 'relu' ? 0 : 1,
        status,
      ),
    );
    try {
      return new CorrectiveMlp(this.exports, handle, set);
    } catch (error) {
      this.exports.atlas_correctives_free(handle);
      throw error;
    }
  }

  /** Creates a zero-filled level of detail; fill its data arrays, then `validate()` it. */
  createMesh(sizes: MeshSizes): CpuMesh {
    const s = sizes;
    const handle = this.withCopies('createMesh', [], [], (_, status) =>
      this.exports.atlas_mesh_new(
        s.vertexCount,
        s.surfaceCount,
        s.expressionCount,
        s.expressionVertexCount,
        s.faceCount,
        s.stencilEntryCount,
        status,
      ),
    );
    return new CpuMesh(this.exports, handle, { ...sizes });
  }

  /**
   * Creates a keypoint set on `rig`. Entries that name vertices (index ≥ J) need `mesh`, whose skin
   * and current X̃ (`restVertices`) anchor them.
   * @throws KinematicsError for inconsistent rows or an index past J + V
   */
  createKeypoints(rig: Rig, def: KeypointDefinition, mesh?: CpuMesh): KeypointEvaluator {
    const N = def.indptr.length - 1;
    const nnz = def.indices.length;
    const V = mesh ? mesh.sizes.vertexCount : 0;
    const [rest, joints, weights] = mesh
      ? [MeshBufferId.restVertices, MeshBufferId.skinJoints, MeshBufferId.skinWeights].map((id) => mesh.address(id))
      : [0, 0, 0];
    const handle = this.withCopies(
      'createKeypoints',
      [def.indptr, def.indices, def.weights],
      [N + 1, nnz, nnz],
      (p, s) => this.exports.atlas_keypoints_new(rig.live(), N, p[0], p[1], p[2], V, rest, joints, weights, s),
    );
    return new KeypointEvaluator(this.exports, handle);
  }

  /**
   * The benchmarks' synthetic rig: 79 joints, 76 attributes, K = 16, in a random pose (only in the
   * module `node wasm/build.mjs --bench` builds).
   */
  createSyntheticRig(seed: number): Rig {
    const make = this.exports.atlas_synthetic_rig;
    if (!make) throw new Error('createSyntheticRig: this is not the benchmark build of the kinematics module');
    return new Rig(this.exports, make(seed));
  }

  /**
   * The benchmarks' synthetic levels base ..= `level` (0 base: 13,524 vertices, 64 surface components,
   * 52 expressions; each further level subdivides ×4) skinned to `rig` (benchmark build only).
   */
  createSyntheticLevels(rig: Rig, level: number, seed: number): CpuMesh[] {
    const make = this.exports.atlas_synthetic_levels;
    if (!make) throw new Error('createSyntheticLevels: this is not the benchmark build of the kinematics module');
    const out = this.allocF32(level + 1);
    try {
      const n = make(rig.live(), level, seed, out.ptr);
      const handles = Array.from(new Uint32Array(this.exports.memory.buffer, out.ptr, n));
      return handles.map((h) => {
        const len = (id: MeshBufferId) => this.exports.atlas_mesh_buffer_len(h, id);
        const sizes = {
          vertexCount: len(MeshBufferId.positions) / 3,
          surfaceCount: len(MeshBufferId.surfaceCoefficients),
          expressionCount: len(MeshBufferId.expressionCoefficients),
          expressionVertexCount: len(MeshBufferId.expressionIndices),
          faceCount: len(MeshBufferId.faces) / 4,
          stencilEntryCount: len(MeshBufferId.stencilCols),
        };
        return new CpuMesh(this.exports, h, sizes);
      });
    } finally {
      this.free(out);
    }
  }

  /**
   * Copies `arrays` into temporary wasm buffers (null stays a null pointer), calls `create` with their
   * addresses and a status slot, frees the copies, and throws unless a handle came back.
   */
  private withCopies(
    call: string,
    arrays: (Float32Array | Int32Array | Uint32Array | null)[],
    lengths: number[],
    create: (ptrs: number[], status: number) => number,
  ): number {
    arrays.forEach((a, i) => {
      if (a && a.length !== lengths[i]) throw new KinematicsError(call, 1);
    });
    const temps = arrays.map((a) => (a && a.length > 0 ? this.allocF32(a.length) : null));
    const status = this.allocF32(1);
    try {
      temps.forEach((t, i) => {
        const a = arrays[i];
        // Through a view of the array's own type, so integer data keeps its bits.
        if (t && a) new (a.constructor as Int32ArrayConstructor)(this.exports.memory.buffer, t.ptr, a.length).set(a);
      });
      const handle = create(
        temps.map((t) => t?.ptr ?? 0),
        status.ptr,
      );
      const code = new Int32Array(this.exports.memory.buffer, status.ptr, 1)[0];
      if (handle === 0) check(call, code === 0 ? 4 : code);
      return handle;
    } finally {
      for (const t of temps) if (t) this.free(t);
      this.free(status);
    }
  }

  private alloc(bytes: number): number {
    const ptr = this.exports.atlas_alloc(bytes);
    if (ptr === 0 && bytes > 0) throw new Error(`Kinematics module is out of memory (asked for ${bytes} bytes)`);
    return ptr;
  }
}
