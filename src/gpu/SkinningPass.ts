import skinShader from '../../shaders/skin_lbs.wgsl?raw';
import { packSkinParams } from './layouts';

/** Invocations per workgroup, `@workgroup_size` in `shaders/skin_lbs.wgsl`. */
export const SKIN_WORKGROUP_SIZE = 64;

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
  /** `[J,4,4]` f32 column-major skinning transforms; write it with {@link SkinningPass.writeTransforms}. */
  readonly transforms: GPUBuffer;
  /** `[V,3]` f32 skinned positions; also usable as a vertex buffer. */
  readonly output: GPUBuffer;
  /** Group 0 (mesh), group 1 (pose), group 2 (output). */
  readonly bindGroups: readonly [GPUBindGroup, GPUBindGroup, GPUBindGroup];
  /** Frees every GPU buffer of this target. */
  destroy(): void;
}

function storageEntry(binding: number, type: GPUBufferBindingType): GPUBindGroupLayoutEntry {
  return { binding, visibility: GPUShaderStage.COMPUTE, buffer: { type } };
}

/**
 * The 8-influence LBS compute pass. One per device: its pipeline is shared by every mesh.
 */
export class SkinningPass {
  /** The device the pipeline lives on. */
  readonly device: GPUDevice;
  private readonly pipeline: GPUComputePipeline;
  private readonly layouts: [GPUBindGroupLayout, GPUBindGroupLayout, GPUBindGroupLayout];

  /** @param device the device to build the pipeline on */
  constructor(device: GPUDevice) {
    this.device = device;
    this.layouts = [
      device.createBindGroupLayout({
        label: 'skin/mesh',
        entries: [
          storageEntry(0, 'read-only-storage'),
          storageEntry(1, 'read-only-storage'),
          storageEntry(2, 'read-only-storage'),
          storageEntry(3, 'uniform'),
        ],
      }),
      device.createBindGroupLayout({ label: 'skin/pose', entries: [storageEntry(0, 'read-only-storage')] }),
      device.createBindGroupLayout({ label: 'skin/output', entries: [storageEntry(0, 'storage')] }),
    ];
    this.pipeline = device.createComputePipeline({
      label: 'skin_lbs',
      layout: device.createPipelineLayout({ bindGroupLayouts: this.layouts }),
      compute: { module: device.createShaderModule({ label: 'skin_lbs.wgsl', code: skinShader }), entryPoint: 'main' },
    });
  }

  /**
   * Uploads a mesh and allocates its pose and output buffers.
   * @param mesh the skinning inputs; `rest.length / 3` vertices
   * @param outputUsage extra usages for the output buffer (e.g. `VERTEX`, `COPY_SRC`)
   */
  createTarget(mesh: SkinningMeshData, outputUsage: GPUBufferUsageFlags = 0): SkinningTarget {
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
    const upload = (label: string, data: ArrayBufferView<ArrayBuffer>, usage: GPUBufferUsageFlags): GPUBuffer => {
      const buffer = d.createBuffer({
        label,
        size: Math.max(16, data.byteLength),
        usage: usage | GPUBufferUsage.COPY_DST,
      });
      d.queue.writeBuffer(buffer, 0, data);
      return buffer;
    };
    const rest = upload('skin/rest', mesh.rest as Float32Array<ArrayBuffer>, GPUBufferUsage.STORAGE);
    const joints = upload('skin/joints', mesh.joints as Uint8Array<ArrayBuffer>, GPUBufferUsage.STORAGE);
    const weights = upload('skin/weights', mesh.weights as Float32Array<ArrayBuffer>, GPUBufferUsage.STORAGE);
    const params = upload(
      'skin/params',
      new Uint8Array(packSkinParams({ vertexCount, jointCount: mesh.jointCount })),
      GPUBufferUsage.UNIFORM,
    );
    const transforms = d.createBuffer({
      label: 'skin/transforms',
      size: mesh.jointCount * 64,
      usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_DST,
    });
    const output = d.createBuffer({
      label: 'skin/output',
      size: Math.max(16, vertexCount * 12),
      usage: GPUBufferUsage.STORAGE | outputUsage,
    });
    const buffers = [rest, joints, weights, params, transforms, output];
    const bind = (layout: GPUBindGroupLayout, list: GPUBuffer[]): GPUBindGroup =>
      d.createBindGroup({ layout, entries: list.map((buffer, binding) => ({ binding, resource: { buffer } })) });
    return {
      vertexCount,
      jointCount: mesh.jointCount,
      transforms,
      output,
      bindGroups: [
        bind(this.layouts[0], [rest, joints, weights, params]),
        bind(this.layouts[1], [transforms]),
        bind(this.layouts[2], [output]),
      ],
      destroy: () => {
        for (const b of buffers) b.destroy();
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
    pass.setPipeline(this.pipeline);
    target.bindGroups.forEach((group, index) => {
      pass.setBindGroup(index, group);
    });
    pass.dispatchWorkgroups(Math.ceil(target.vertexCount / SKIN_WORKGROUP_SIZE));
  }
}
