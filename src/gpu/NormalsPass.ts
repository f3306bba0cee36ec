import normalsShader from '../../shaders/quad_normals.wgsl?raw';
import { buildVertexFaces } from '../model/topology';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packNormalsParams } from './layouts';

/** A quad mesh's topology on the GPU. Create with {@link NormalsPass.uploadTopology}. */
export interface GpuQuadTopology {
  /** Vertex count V. */
  readonly vertexCount: number;
  /** Group 0 of the kernel. */
  readonly bindGroup: GPUBindGroup;
  /** Frees the topology's buffers. */
  destroy(): void;
}

/** Area-weighted vertex normals of a quad mesh on the GPU (`shaders/quad_normals.wgsl`). One per device. */
export class NormalsPass {
  private readonly kernel: ComputeKernel;

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.kernel = new ComputeKernel(device, 'quad_normals', normalsShader, [
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage'],
    ]);
  }

  /**
   * Uploads a level's topology once; it serves every body at that level.
   * @param quads `[F,4]` vertex indices, counter-clockwise seen from outside
   */
  uploadTopology(quads: Uint32Array, vertexCount: number): GpuQuadTopology {
    const { offsets, faces } = buildVertexFaces(quads, vertexCount);
    const d = this.kernel.device;
    const storage = GPUBufferUsage.STORAGE;
    const buffers = [
      uploadBuffer(d, 'normals/quads', quads, storage),
      uploadBuffer(d, 'normals/faceOffsets', offsets, storage),
      uploadBuffer(d, 'normals/vertexFaces', faces, storage),
      uploadBuffer(d, 'normals/params', packNormalsParams({ vertexCount }), GPUBufferUsage.UNIFORM),
    ];
    return {
      vertexCount,
      bindGroup: this.kernel.bind(0, buffers),
      destroy: () => {
        for (const b of buffers) b.destroy();
      },
    };
  }

  /** Binds `[V,3]` positions and `[V,3]` normals buffers; returns bind groups 1 and 2. */
  bindBuffers(positions: GPUBuffer, normals: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    return [this.kernel.bind(1, [positions]), this.kernel.bind(2, [normals])];
  }

  /** Records the normals of `positions` into `normals`. */
  encode(pass: GPUComputePassEncoder, topology: GpuQuadTopology, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [topology.bindGroup, ...io], topology.vertexCount);
  }
}
