import skinShader from '../../shaders/skin_lbs.wgsl?raw';
import type { SkinInfluences } from '../model/meshData';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packSkinParams } from './layouts';

/** Skin weights on the GPU, shared by every body at one level of detail. */
export interface GpuSkinInfluences {
  /** Vertex count V. */
  readonly vertexCount: number;
  /** Joint count J. */
  readonly jointCount: number;
  /** Group 0 of the kernel. */
  readonly bindGroup: GPUBindGroup;
  /** Frees the buffers. */
  destroy(): void;
}

/** The 8-influence LBS compute pass (`shaders/skin_lbs.wgsl`). One per device. */
export class SkinningPass {
  /** The device the pipeline lives on. */
  readonly device: GPUDevice;
  private readonly kernel: ComputeKernel;

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.device = device;
    this.kernel = new ComputeKernel(device, 'skin_lbs', skinShader, [
      ['read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage', 'read-only-storage'],
      ['storage'],
    ]);
  }

  /**
   * Uploads skin weights once per model and level of detail, each vertex's influences reordered
   * largest weight first, zero weights last (the kernel stops at the first zero).
   */
  uploadInfluences(s: SkinInfluences): GpuSkinInfluences {
    const vertexCount = s.joints.length / 8;
    if (!Number.isInteger(vertexCount) || s.weights.length !== s.joints.length) {
      throw new Error(`SkinningPass: ${s.joints.length} joint indices and ${s.weights.length} weights are not [V,8]`);
    }
    if (s.jointCount < 1 || s.jointCount > 256)
      throw new Error(`SkinningPass: jointCount ${s.jointCount} is outside 1..256`);
    for (const j of s.joints) {
      if (j >= s.jointCount) throw new Error(`SkinningPass: influence names joint ${j} of ${s.jointCount}`);
    }
    const { joints, weights } = sortInfluences(s);
    const d = this.device;
    const buffers = [
      uploadBuffer(d, 'skin/joints', joints, GPUBufferUsage.STORAGE),
      uploadBuffer(d, 'skin/weights', weights, GPUBufferUsage.STORAGE),
      uploadBuffer(d, 'skin/params', packSkinParams({ vertexCount, jointCount: s.jointCount }), GPUBufferUsage.UNIFORM),
    ];
    return {
      vertexCount,
      jointCount: s.jointCount,
      bindGroup: this.kernel.bind(0, buffers),
      destroy: () => {
        for (const b of buffers) b.destroy();
      },
    };
  }

  /**
   * Binds one body's buffers.
   * @param rest `[V,3]` f32 rest positions
   * @param transforms `[J,4,4]` f32 column-major skinning transforms
   * @param output `[V,3]` f32 skinned positions to write
   * @returns bind groups 1 and 2
   */
  bindBuffers(rest: GPUBuffer, transforms: GPUBuffer, output: GPUBuffer): [GPUBindGroup, GPUBindGroup] {
    return [this.kernel.bind(1, [rest, transforms]), this.kernel.bind(2, [output])];
  }

  /** Records output = LBS(rest, transforms). */
  encode(pass: GPUComputePassEncoder, influences: GpuSkinInfluences, io: readonly [GPUBindGroup, GPUBindGroup]): void {
    this.kernel.encode(pass, [influences.bindGroup, ...io], influences.vertexCount);
  }
}

/**
 * Each vertex's influences reordered by decreasing magnitude of weight, so zero weights come last
 * (ties keep their order).
 * @returns `[V,8]` joints and weights, new arrays
 */
export function sortInfluences(s: SkinInfluences): { joints: Uint8Array; weights: Float32Array } {
  const joints = s.joints.slice();
  const weights = s.weights.slice();
  for (let v = 0; v < joints.length; v += 8) {
    // Insertion sort: eight entries, usually already in order.
    for (let k = v + 1; k < v + 8; k++) {
      const w = weights[k];
      const j = joints[k];
      let m = k - 1;
      for (; m >= v && Math.abs(weights[m]) < Math.abs(w); m--) {
        weights[m + 1] = weights[m];
        joints[m + 1] = joints[m];
      }
      weights[m + 1] = w;
      joints[m + 1] = j;
    }
  }
  return { joints, weights };
}
