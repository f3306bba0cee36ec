import normalsShader from '../../shaders/quad_normals.wgsl?raw';
import { buildVertexFaces } from '../model/topology';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packNormalsParams } from './layouts';

/** A quad mesh's topology on the GPU. Create with {@link NormalsPass.uploadTopology}. */
export interface GpuQuadTopology {
  /** Mesh vertex count V. */
  readonly vertexCount: number;
  /** Render vertex count R (mesh vertices split at texture seams). */
  readonly renderCount: number;
  /** Group 0 of the kernel. */
  readonly bindGroup: GPUBindGroup;
  /** Frees the topology's buffers. */
  destroy(): void;
}

/**
 * Area-weighted vertex normals of a quad mesh on the GPU, written with the positions expanded to
 * render vertices (`shaders/quad_normals.wgsl`). One per device.
 */
export class NormalsPass {
  private readonly kernel: ComputeKernel;

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.kernel = new ComputeKernel(device, 'quad_normals', normalsShader, [
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage', 'storage'],
    ]);
  }

  /**
   * Uploads a level's topology once; it serves every body at that level.
   * @param quads `[F,4]` mesh vertex indices, counter-clockwise seen from outside
   * @param vertexCount mesh vertex count V
   * @param renderVertices `[R]` mesh vertex of each render vertex; by default R = V, one each
   */
  uploadTopology(quads: Uint32Array, vertexCount: number, renderVertices?: Uint32Array): GpuQuadTopology {
    const { offsets, faces } = buildVertexFaces(quads, vertexCount);
    const render = renderVertices ?? Uint32Array.from({ length: vertexCount }, (_, i) => i);
    for (const v of render) {
      if (v >= vertexCount) throw new Error(`NormalsPass: render vertex maps to ${v}, beyond ${vertexCount} vertices`);
    }
    const d = this.kernel.device;
    const storage = GPUBufferUsage.STORAGE;
    const buffers = [
      uploadBuffer(d, 'normals/quads', quads, storage),
      uploadBuffer(d, 'normals/faceOffsets', offsets, storage),
      uploadBuffer(d, 'normals/vertexFaces', faces, storage),
      uploadBuffer(d, 'normals/renderVertices', render, storage),
      uploadBuffer(d, 'normals/params', packNormalsParams({ renderCount: render.length }), GPUBufferUsage.UNIFORM),
    ];
    return {
      vertexCount,
      renderCount: render.length,
      bindGroup: this.kernel.bind(0, buffers),
      destroy: () => {
        for (const b of buffers) b.destroy();
      },
    };
  }

  /**
   * Binds `[V,3]` mesh positions, and the `[R,3]` render positions and normals to write.
   * @returns bind groups 1 and 2
   */
  bindBuffers(positions: GPUBuffer, outPositions: GPUBuffer, outNormals: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    return [this.kernel.bind(1, [positions]), this.kernel.bind(2, [outPositions, outNormals])];
  }

  /** Records the render positions and normals of `positions`. */
  encode(pass: GPUComputePassEncoder, topology: GpuQuadTopology, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [topology.bindGroup, ...io], topology.renderCount);
  }
}
