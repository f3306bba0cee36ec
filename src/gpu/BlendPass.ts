import blendShader from '../../shaders/blend_add.wgsl?raw';
import type { BlendBasis } from '../model/meshData';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packBlendParams } from './layouts';

/** A basis on the GPU. Create with {@link BlendPass.uploadBasis}. */
export interface GpuBlendBasis {
  /** Row count K. */
  readonly rowCount: number;
  /** Component count N. */
  readonly componentCount: number;
  /** N rounded up to a multiple of 4: the floats a coefficient buffer holds (the kernel reads vec4s). */
  readonly coefficientSlots: number;
  /** Group 0 of the kernel. */
  readonly bindGroup: GPUBindGroup;
  /** Frees the basis buffers. */
  destroy(): void;
}

/** Adds blend shapes on the GPU (`shaders/blend_add.wgsl`). One per device. */
export class BlendPass {
  private readonly kernel: ComputeKernel;

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.kernel = new ComputeKernel(device, 'blend_add', blendShader, [
      ['read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage'],
    ]);
  }

  /**
   * Uploads a basis once; it serves every body of the model. It is stored vertex-major, `[K,3,N4]`
   * with N4 = N rounded up to 4 and zeros after N, so that each invocation reads its row's offsets
   * as vec4s against four coefficients at a time.
   */
  uploadBasis(b: BlendBasis): GpuBlendBasis {
    const rowCount = b.rows.length;
    const N = b.componentCount;
    if (b.basis.length !== N * rowCount * 3) {
      throw new Error(`BlendPass: basis holds ${b.basis.length} floats, not ${N}×${rowCount}×3`);
    }
    const slots = Math.ceil(N / 4) * 4;
    const vertexMajor = new Float32Array(rowCount * 3 * slots);
    const K3 = rowCount * 3;
    // In tiles of 64 rows, so that the strided writes stay in cache (half the time of a plain loop).
    for (let i0 = 0; i0 < K3; i0 += 64) {
      const i1 = Math.min(K3, i0 + 64);
      for (let n = 0; n < N; n++) {
        const from = n * K3;
        for (let i = i0; i < i1; i++) vertexMajor[i * slots + n] = b.basis[from + i];
      }
    }
    const d = this.kernel.device;
    const buffers = [
      uploadBuffer(d, 'blend/basis', vertexMajor, GPUBufferUsage.STORAGE),
      uploadBuffer(d, 'blend/rows', b.rows, GPUBufferUsage.STORAGE),
      uploadBuffer(d, 'blend/params', packBlendParams({ rowCount, coefficientSlots: slots }), GPUBufferUsage.UNIFORM),
    ];
    return {
      rowCount,
      componentCount: N,
      coefficientSlots: slots,
      bindGroup: this.kernel.bind(0, buffers),
      destroy: () => {
        for (const buffer of buffers) buffer.destroy();
      },
    };
  }

  /**
   * Binds the coefficients (`coefficientSlots` floats: N values, then zeros) and the `[V,3]`
   * vertices to update; returns bind groups 1 and 2.
   */
  bindBuffers(coefficients: GPUBuffer, vertices: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    return [this.kernel.bind(1, [coefficients]), this.kernel.bind(2, [vertices])];
  }

  /** Records vertices += basis × coefficients. */
  encode(pass: GPUComputePassEncoder, basis: GpuBlendBasis, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [basis.bindGroup, ...io], basis.rowCount);
  }
}
