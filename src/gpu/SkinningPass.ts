import skinShader from '../../shaders/skin_lbs.wgsl?raw';
import { ComputeKernel, uploadBuffer } from './ComputeKernel';
import { packSkinParams } from './layouts';

/** A mesh's skinning inputs on the CPU, as uploaded to the GPU. */
export interface SkinningMeshData {
  /** `[V,3]` rest positions x̃, metres. */
  rest: Float32Array;
  /** `[V,8]` joint index per influence, one byte each. */
  joints: Uint8Array;
  /** `[V,8]` weight per influence, summing to 1 per vertex. */
  weights: Float32Array;
  /** Joint count J. */
  jointCount: number;
}

/** GPU buffers and bind groups of one skinned mesh. Create with {@link SkinningPass.createTarget}. */
export interface SkinningTarget {
  /** Vertex count V. */
  readonly vertexCount: number;
  /** Joint count J. */
  readonly jointCount: number;
  /** `[V,3]` f32 rest positions; other passes may write it (it has `STORAGE` usage). */
  readonly rest: GPUBuffer;
  /** `[J,4,4]` f32 column-major skinning transforms; write it with {@link SkinningPass.writeTransforms}. */
  readonly transforms: GPUBuffer;
  /** `[V,3]` f32 skinned positions. */
  readonly output: GPUBuffer;
  /** Group 0 (mesh), group 1 (pose), group 2 (output). */
  readonly bindGroups: readonly [GPUBindGroup, GPUBindGroup, GPUBindGroup];
  /** Frees the GPU buffers this target created (not an `output` passed in). */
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
      ['read-only-storage', 'read-only-storage', 'read-only-storage', 'uniform'],
      ['read-only-storage'],
      ['storage'],
    ]);
  }

  /**
   * Uploads a mesh and allocates its pose and output buffers.
   * @param mesh the skinning inputs; `rest.length / 3` vertices
   * @param outputUsage extra usages for a new output buffer (e.g. `VERTEX`, `COPY_SRC`)
   * @param output an existing `[V,3]` f32 buffer with `STORAGE` usage to write instead
   */
  createTarget(mesh: SkinningMeshData, outputUsage: GPUBufferUsageFlags = 0, output?: GPUBuffer): SkinningTarget {
    const vertexCount = mesh.rest.length / 3;
    if (
      !Number.isInteger(vertexCount) ||
      mesh.joints.length !== vertexCount * 8 ||
      mesh.weights.length !== vertexCount * 8
    ) {
      throw new Error(`SkinningPass: mesh arrays disagree on the vertex count (rest ${mesh.rest.length / 3})`);
    }
    if (mesh.jointCount < 1 || mesh.jointCount > 256) {
      throw new Error(`SkinningPass: jointCount ${mesh.jointCount} is outside 1..256`);
    }
    const d = this.device;
    const storage = GPUBufferUsage.STORAGE;
    const rest = uploadBuffer(d, 'skin/rest', mesh.rest, storage);
    const joints = uploadBuffer(d, 'skin/joints', mesh.joints, storage);
    const weights = uploadBuffer(d, 'skin/weights', mesh.weights, storage);
    const params = uploadBuffer(
      d,
      'skin/params',
      packSkinParams({ vertexCount, jointCount: mesh.jointCount }),
      GPUBufferUsage.UNIFORM,
    );
    const transforms = d.createBuffer({
      label: 'skin/transforms',
      size: mesh.jointCount * 64,
      usage: storage | GPUBufferUsage.COPY_DST,
    });
    const out =
      output ??
      d.createBuffer({ label: 'skin/output', size: Math.max(16, vertexCount * 12), usage: storage | outputUsage });
    const owned = [rest, joints, weights, params, transforms, ...(output ? [] : [out])];
    return {
      vertexCount,
      jointCount: mesh.jointCount,
      rest,
      transforms,
      output: out,
      bindGroups: [
        this.kernel.bind(0, [rest, joints, weights, params]),
        this.kernel.bind(1, [transforms]),
        this.kernel.bind(2, [out]),
      ],
      destroy: () => {
        for (const b of owned) b.destroy();
      },
    };
  }

  /**
   * Uploads skinning transforms for the next dispatch.
   * @param transforms `[J,4,4]` f32 column-major
   */
  writeTransforms(target: SkinningTarget, transforms: Float32Array): void {
    if (transforms.length !== target.jointCount * 16) {
      throw new Error(`SkinningPass: expected ${target.jointCount * 16} transform floats, got ${transforms.length}`);
    }
    this.device.queue.writeBuffer(target.transforms, 0, transforms as Float32Array<ArrayBuffer>);
  }

  /** Records the dispatch into an open compute pass. */
  encode(pass: GPUComputePassEncoder, target: SkinningTarget): void {
    this.kernel.encode(pass, target.bindGroups, target.vertexCount);
  }
}
