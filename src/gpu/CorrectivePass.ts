import correctiveShader from '../../shaders/corrective_add.wgsl?raw';
import type { CorrectiveSet } from '../model/ModelSource';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packCorrectiveParams } from './layouts';

/**
 * The sparse stage of the pose correctives on the GPU (`shaders/corrective_add.wgsl`): X̃ = expressed
 * + Σ P_j h_j at base resolution, h from the MLP stage: uploaded from the CPU (the crate's
 * `CorrectiveMlp`, onnxruntime-web's wasm EP), or a buffer another GPU producer writes (onnxruntime-web's
 * WebGPU EP, `OrtGpuCorrectiveMlp`). The model's group-major tables are turned vertex-major once at load
 * so that each invocation owns one vertex. One per model and device.
 */
export class CorrectivePass {
  /** Groups G. */
  readonly groupCount: number;
  /** MLP output width C. */
  readonly outputWidth: number;
  /** C rounded up to a multiple of 4: the kernel reads P and h as vec4 rows. */
  readonly paddedWidth: number;
  /** Vertices some corrective may move. */
  readonly touchedCount: number;
  private readonly kernel: ComputeKernel;
  private readonly tables: GPUBindGroup;
  private readonly buffers: GPUBuffer[];

  /**
   * Uploads the tables.
   * @param device the model's device
   * @param set the model's correctives (`correctivesOf(model)`)
   * @param vertexCount base vertex count V, to check the vertex indices against
   */
  constructor(device: GPUDevice, set: CorrectiveSet, vertexCount: number) {
    this.kernel = new ComputeKernel(device, 'correctives', correctiveShader, [
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage', 'read-only-storage'],
      ['storage'],
    ]);
    const { groupCount: G, outputWidth: C } = set.sizes;
    this.groupCount = G;
    this.outputWidth = C;
    const C4 = Math.ceil(C / 4) * 4;
    this.paddedWidth = C4;
    const start = set.groupVertexStart;
    const E = set.groupVertices.length;
    if (start.length !== G + 1 || start[G] !== E || set.p.length !== E * 3 * C) {
      throw new Error('CorrectivePass: corrective tables disagree on their sizes');
    }
    // Counting sort of the entries by vertex: [touched, entryStart, (row, group)].
    const perVertex = new Uint32Array(vertexCount + 1);
    for (const v of set.groupVertices) {
      if (v >= vertexCount) throw new Error(`CorrectivePass: vertex ${v} is past the mesh's ${vertexCount}`);
      perVertex[v + 1]++;
    }
    for (let v = 0; v < vertexCount; v++) perVertex[v + 1] += perVertex[v];
    const entries = new Uint32Array(E * 2);
    const fill = perVertex.slice(0, vertexCount);
    for (let g = 0; g < G; g++) {
      for (let e = start[g]; e < start[g + 1]; e++) {
        const slot = fill[set.groupVertices[e]]++;
        entries[slot * 2] = e;
        entries[slot * 2 + 1] = g;
      }
    }
    const touched: number[] = [];
    const entryStart: number[] = [0];
    for (let v = 0; v < vertexCount; v++) {
      if (perVertex[v + 1] === perVertex[v]) continue;
      touched.push(v);
      entryStart.push(perVertex[v + 1]);
    }
    this.touchedCount = touched.length;
    const storage = GPUBufferUsage.STORAGE;
    this.buffers = [
      uploadBuffer(device, 'correctives/touched', Uint32Array.from(touched), storage),
      uploadBuffer(device, 'correctives/entryStart', Uint32Array.from(entryStart), storage),
      uploadBuffer(device, 'correctives/entries', entries, storage),
      uploadBuffer(device, 'correctives/p', padRows(set.p, C, C4), storage),
      uploadBuffer(
        device,
        'correctives/params',
        packCorrectiveParams({ touchedCount: touched.length, paddedWidth: C4 }),
        GPUBufferUsage.UNIFORM,
      ),
    ];
    this.tables = this.kernel.bind(0, this.buffers);
  }

  /** Bytes of the h buffer the kernel reads: `[G,C4]` f32. */
  get outputBytes(): number {
    return this.groupCount * this.paddedWidth * 4;
  }

  /**
   * Whether an unpadded `[G,C]` f32 h buffer (an ONNX graph's output) is what the kernel reads: C is a
   * multiple of 4, so `[G,C]` is `[G,C4]`. Elsewhere h must go through {@link CorrectivePass.padOutputs}.
   */
  get acceptsUnpadded(): boolean {
    return this.paddedWidth === this.outputWidth;
  }

  /**
   * Binds one body's MLP outputs (`[G,C4]` f32, as {@link CorrectivePass.padOutputs} lays them out), its
   * `[V,3]` expressed rest shape and its `[V,3]` output. `h` may be a buffer this pass's owner did not
   * create (e.g. `OrtGpuCorrectiveMlp.output`), on the same device, with `STORAGE` usage.
   * @returns bind groups 1 and 2
   * @throws Error where `h` is smaller than `[G,C4]` or not a storage buffer
   */
  bindBuffers(h: GPUBuffer, expressed: GPUBuffer, corrected: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    if (h.size < this.outputBytes || !(h.usage & GPUBufferUsage.STORAGE)) {
      throw new Error(`CorrectivePass: h needs ${this.outputBytes} bytes of STORAGE ([G,C4] f32), got ${h.size}`);
    }
    return [this.kernel.bind(1, [h, expressed]), this.kernel.bind(2, [corrected])];
  }

  /** Records corrected = expressed + B^p on the touched vertices (copy the rest first). */
  encode(pass: GPUComputePassEncoder, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [this.tables, ...io], this.touchedCount);
  }

  /**
   * MLP outputs h `[G,C]` as the kernel reads them, `[G,C4]` with zeros after each group's C.
   * @returns `h` itself where C is already a multiple of 4
   */
  padOutputs(h: Float32Array): Float32Array {
    const expected = this.groupCount * this.outputWidth;
    if (h.length !== expected)
      throw new Error(`CorrectivePass: expected ${expected} MLP outputs ([G,C]), got ${h.length}`);
    return padRows(h, this.outputWidth, this.paddedWidth);
  }

  /** Frees the tables. */
  destroy(): void {
    for (const b of this.buffers) b.destroy();
  }
}

/** Rows of `width` floats copied into rows of `padded` floats, zero-filled; the input itself if equal. */
function padRows(values: Float32Array, width: number, padded: number): Float32Array {
  if (width === padded) return values;
  const rows = values.length / width;
  const out = new Float32Array(rows * padded);
  for (let r = 0; r < rows; r++) out.set(values.subarray(r * width, (r + 1) * width), r * padded);
  return out;
}
