import subdivideShader from '../../shaders/subdivide.wgsl?raw';
import type { SubdivisionStencil } from '../model/meshData';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packSubdivideParams } from './layouts';

/** The stencil of one level on the GPU. Create with {@link SubdivisionPass.uploadStencil}. */
export interface GpuStencil {
  /** Fine vertex count R. */
  readonly rowCount: number;
  /** Coarse vertex count C. */
  readonly colCount: number;
  /** Group 0 of the kernel. */
  readonly bindGroup: GPUBindGroup;
  /** Frees the stencil's buffers. */
  destroy(): void;
}

/** Applies subdivision stencils on the GPU (`shaders/subdivide.wgsl`). One per device. */
export class SubdivisionPass {
  private readonly kernel: ComputeKernel;

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.kernel = new ComputeKernel(device, 'subdivide', subdivideShader, [
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage'],
    ]);
  }

  /** Uploads a stencil once; it serves every body at that level. */
  uploadStencil(s: SubdivisionStencil): GpuStencil {
    if (s.rowOffsets.length !== s.rowCount + 1 || s.cols.length !== s.weights.length) {
      throw new Error('SubdivisionPass: stencil arrays disagree on their sizes');
    }
    if (s.rowOffsets[s.rowCount] !== s.cols.length) {
      throw new Error('SubdivisionPass: the last row offset must equal the entry count');
    }
    const d = this.kernel.device;
    const storage = GPUBufferUsage.STORAGE;
    const buffers = [
      uploadBuffer(d, 'subdivide/rowOffsets', s.rowOffsets, storage),
      uploadBuffer(d, 'subdivide/cols', s.cols, storage),
      uploadBuffer(d, 'subdivide/weights', s.weights, storage),
      uploadBuffer(d, 'subdivide/params', packSubdivideParams({ rowCount: s.rowCount }), GPUBufferUsage.UNIFORM),
    ];
    return {
      rowCount: s.rowCount,
      colCount: s.colCount,
      bindGroup: this.kernel.bind(0, buffers),
      destroy: () => {
        for (const b of buffers) b.destroy();
      },
    };
  }

  /**
   * Binds a coarse `[C,3]` input and a fine `[R,3]` output buffer for {@link SubdivisionPass.encode}.
   * @returns bind groups 1 and 2
   */
  bindBuffers(coarse: GPUBuffer, fine: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    return [this.kernel.bind(1, [coarse]), this.kernel.bind(2, [fine])];
  }

  /** Records fine = stencil × coarse. */
  encode(pass: GPUComputePassEncoder, stencil: GpuStencil, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [stencil.bindGroup, ...io], stencil.rowCount);
  }
}
