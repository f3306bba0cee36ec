import faceNormalsShader from '../../shaders/face_normals.wgsl?raw';
import normalsShader from '../../shaders/quad_normals.wgsl?raw';
import { buildVertexFaces } from '../model/topology';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packFaceNormalsParams, packNormalsParams } from './layouts';

/** A quad mesh's topology on the GPU. Create with {@link NormalsPass.uploadTopology}. */
export interface GpuQuadTopology {
  /** Mesh vertex count V. */
  readonly vertexCount: number;
  /** Quad count F. */
  readonly faceCount: number;
  /** Render vertex count R (mesh vertices split at texture seams). */
  readonly renderCount: number;
  /** Group 0 of the face-normal kernel. */
  readonly faceGroup: GPUBindGroup;
  /** Group 0 of the vertex kernel. */
  readonly vertexGroup: GPUBindGroup;
  /** Frees the topology's buffers. */
  destroy(): void;
}

/** One body's buffers for {@link NormalsPass.encode}. */
export interface NormalsBindings {
  /** `[F,4]` f32 face normals, scratch between the two kernels. */
  readonly faceNormals: GPUBuffer;
  /** Bind groups 1 and 2 of the face kernel, then of the vertex kernel. */
  readonly groups: readonly [GPUBindGroup, GPUBindGroup, GPUBindGroup, GPUBindGroup];
}

/**
 * Area-weighted vertex normals of a quad mesh on the GPU, written with the positions expanded to
 * render vertices: face normals first (`shaders/face_normals.wgsl`), then a gather per render vertex
 * (`shaders/quad_normals.wgsl`). One per device.
 */
export class NormalsPass {
  private readonly faceKernel: ComputeKernel;
  private readonly vertexKernel: ComputeKernel;

  /** @param device the device to build the pipelines on */
  constructor(device: GPUDevice) {
    this.faceKernel = new ComputeKernel(device, 'face_normals', faceNormalsShader, [
      ['read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage'],
    ]);
    this.vertexKernel = new ComputeKernel(device, 'quad_normals', normalsShader, [
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage', 'read-only-storage'],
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
    const d = this.faceKernel.device;
    const storage = GPUBufferUsage.STORAGE;
    const faceCount = quads.length / 4;
    const quadBuffer = uploadBuffer(d, 'normals/quads', quads, storage);
    const faceParams = uploadBuffer(
      d,
      'normals/faceParams',
      packFaceNormalsParams({ faceCount }),
      GPUBufferUsage.UNIFORM,
    );
    const vertexBuffers = [
      uploadBuffer(d, 'normals/faceOffsets', offsets, storage),
      uploadBuffer(d, 'normals/vertexFaces', faces, storage),
      uploadBuffer(d, 'normals/renderVertices', render, storage),
      uploadBuffer(d, 'normals/params', packNormalsParams({ renderCount: render.length }), GPUBufferUsage.UNIFORM),
    ];
    return {
      vertexCount,
      faceCount,
      renderCount: render.length,
      faceGroup: this.faceKernel.bind(0, [quadBuffer, faceParams]),
      vertexGroup: this.vertexKernel.bind(0, vertexBuffers),
      destroy: () => {
        for (const b of [quadBuffer, faceParams, ...vertexBuffers]) b.destroy();
      },
    };
  }

  /**
   * Allocates a body's face-normal scratch and binds its buffers.
   * @param positions `[V,3]` mesh positions to take normals of
   * @param outPositions `[R,3]` render positions to write
   * @param outNormals `[R,3]` render normals to write
   */
  bindBuffers(
    topology: GpuQuadTopology,
    positions: GPUBuffer,
    outPositions: GPUBuffer,
    outNormals: GPUBuffer,
  ): NormalsBindings {
    const faceNormals = this.faceKernel.device.createBuffer({
      label: 'normals/faceNormals',
      size: Math.max(16, topology.faceCount * 16),
      usage: GPUBufferUsage.STORAGE,
    });
    return {
      faceNormals,
      groups: [
        this.faceKernel.bind(1, [positions]),
        this.faceKernel.bind(2, [faceNormals]),
        this.vertexKernel.bind(1, [positions, faceNormals]),
        this.vertexKernel.bind(2, [outPositions, outNormals]),
      ],
    };
  }

  /** Records the render positions and normals. */
  encode(pass: GPUComputePassEncoder, topology: GpuQuadTopology, b: NormalsBindings): void {
    this.faceKernel.encode(pass, [topology.faceGroup, b.groups[0], b.groups[1]], topology.faceCount);
    this.vertexKernel.encode(pass, [topology.vertexGroup, b.groups[2], b.groups[3]], topology.renderCount);
  }
}
