/** How a kernel sees one binding. */
export type BindingKind = 'uniform' | 'read-only-storage' | 'storage';

/** Invocations per workgroup of every ATLAS Web kernel (`@workgroup_size(64)` in `shaders/`). */
export const WORKGROUP_SIZE = 64;

/**
 * One WGSL compute kernel: its pipeline and bind-group layouts, built once per device and shared by
 * every mesh. Groups follow the update rate: group 0 changes per model or level of detail, the
 * middle groups per parameter change, the last one is the output.
 */
export class ComputeKernel {
  /** The device the pipeline lives on. */
  readonly device: GPUDevice;
  /** Kernel name, used in labels and errors. */
  readonly label: string;
  private readonly pipeline: GPUComputePipeline;
  private readonly layouts: GPUBindGroupLayout[];
  private readonly groups: readonly (readonly BindingKind[])[];

  /**
   * @param device where to build the pipeline
   * @param label kernel name (the WGSL file's)
   * @param code WGSL source with a `main` compute entry point
   * @param groups binding kinds per group, in binding order
   */
  constructor(device: GPUDevice, label: string, code: string, groups: readonly (readonly BindingKind[])[]) {
    this.device = device;
    this.label = label;
    this.groups = groups;
    this.layouts = groups.map((kinds, g) =>
      device.createBindGroupLayout({
        label: `${label}/group${g}`,
        entries: kinds.map((type, binding) => ({ binding, visibility: GPUShaderStage.COMPUTE, buffer: { type } })),
      }),
    );
    this.pipeline = device.createComputePipeline({
      label,
      layout: device.createPipelineLayout({ bindGroupLayouts: this.layouts }),
      compute: { module: device.createShaderModule({ label, code }), entryPoint: 'main' },
    });
  }

  /** Creates bind group `group` over `buffers`, one per binding. */
  bind(group: number, buffers: readonly GPUBuffer[]): GPUBindGroup {
    const kinds = this.groups[group];
    if (!kinds || kinds.length !== buffers.length) {
      throw new Error(`${this.label}: group ${group} takes ${kinds?.length ?? 0} buffers, got ${buffers.length}`);
    }
    return this.device.createBindGroup({
      label: `${this.label}/group${group}`,
      layout: this.layouts[group],
      entries: buffers.map((buffer, binding) => ({ binding, resource: { buffer } })),
    });
  }

  /** Records a dispatch of `invocations` threads (rounded up to whole workgroups). */
  encode(pass: GPUComputePassEncoder, bindGroups: readonly GPUBindGroup[], invocations: number): void {
    if (invocations === 0) return;
    pass.setPipeline(this.pipeline);
    bindGroups.forEach((group, index) => {
      pass.setBindGroup(index, group);
    });
    pass.dispatchWorkgroups(Math.ceil(invocations / WORKGROUP_SIZE));
  }
}

/**
 * Creates a buffer holding `data` (padded to 4 bytes, at least 16).
 * @param usage usages besides `COPY_DST`, which is always added
 */
export function uploadBuffer(
  device: GPUDevice,
  label: string,
  data: ArrayBufferView | ArrayBuffer,
  usage: GPUBufferUsageFlags,
): GPUBuffer {
  const bytes =
    data instanceof ArrayBuffer ? new Uint8Array(data) : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const size = Math.max(16, Math.ceil(bytes.byteLength / 4) * 4);
  const buffer = device.createBuffer({ label, size, usage: usage | GPUBufferUsage.COPY_DST, mappedAtCreation: true });
  new Uint8Array(buffer.getMappedRange()).set(bytes);
  buffer.unmap();
  return buffer;
}
