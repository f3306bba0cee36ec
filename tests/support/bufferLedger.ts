/**
 * Counts a device's live GPU buffers and their bytes: wraps `device.createBuffer` and each buffer's
 * `destroy`, so that a test can tell whether create/dispose cycles or repeated updates leak buffers.
 */
export class BufferLedger {
  private readonly live = new Map<GPUBuffer, number>();
  private readonly restore: () => void;

  /** Starts counting the buffers `device` creates from now on. */
  constructor(device: GPUDevice) {
    const create = device.createBuffer.bind(device);
    device.createBuffer = (descriptor: GPUBufferDescriptor): GPUBuffer => {
      const buffer = create(descriptor);
      this.live.set(buffer, descriptor.size);
      const destroy = buffer.destroy.bind(buffer);
      buffer.destroy = () => {
        this.live.delete(buffer);
        destroy();
      };
      return buffer;
    };
    this.restore = () => {
      device.createBuffer = create;
    };
  }

  /** Buffers created since the ledger started and not destroyed yet. */
  get count(): number {
    return this.live.size;
  }

  /** Their sizes summed, bytes. */
  get bytes(): number {
    let sum = 0;
    for (const size of this.live.values()) sum += size;
    return sum;
  }

  /** Stops counting (the device's own `createBuffer` again). */
  stop(): void {
    this.restore();
  }
}
