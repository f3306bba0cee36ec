/** Bytes per texel of the texture formats three.js and the app create (a format not listed is an error). */
const TEXEL_BYTES: Record<string, number> = {
  r8unorm: 1,
  rg8unorm: 2,
  rgba8unorm: 4,
  'rgba8unorm-srgb': 4,
  bgra8unorm: 4,
  'bgra8unorm-srgb': 4,
  r16float: 2,
  rg16float: 4,
  rgba16float: 8,
  r32float: 4,
  rg32float: 8,
  rgba32float: 16,
  rgb10a2unorm: 4,
  depth16unorm: 2,
  depth24plus: 4,
  'depth24plus-stencil8': 4,
  depth32float: 4,
  'depth32float-stencil8': 5,
  stencil8: 1,
};

/**
 * The bytes a texture of `descriptor` holds: every mip level of every layer, times its sample count
 * (a driver may pad or compress; this is what the page asked for).
 * @throws Error naming a format whose texel size is not in the table
 */
export function textureBytes(descriptor: GPUTextureDescriptor): number {
  const perTexel = TEXEL_BYTES[descriptor.format];
  if (perTexel === undefined) throw new Error(`bufferLedger: no texel size for texture format ${descriptor.format}`);
  const size = descriptor.size;
  const [w, h, layers] =
    Symbol.iterator in Object(size)
      ? [...(size as Iterable<number>)]
      : [
          (size as GPUExtent3DDict).width,
          (size as GPUExtent3DDict).height,
          (size as GPUExtent3DDict).depthOrArrayLayers,
        ];
  let bytes = 0;
  for (let level = 0; level < (descriptor.mipLevelCount ?? 1); level++) {
    bytes += Math.max(1, (w ?? 1) >> level) * Math.max(1, (h ?? 1) >> level) * perTexel;
  }
  return bytes * (layers ?? 1) * (descriptor.sampleCount ?? 1);
}

/**
 * Counts a device's live GPU buffers and textures and their bytes: wraps `device.createBuffer` and
 * `device.createTexture` and each one's `destroy`, so that a test can tell whether create/dispose cycles
 * or repeated updates leak either (a widget's canvas target holds render-target textures, not buffers).
 */
export class BufferLedger {
  private readonly live = new Map<GPUBuffer, number>();
  private readonly liveTextures = new Map<GPUTexture, number>();
  private readonly restore: () => void;
  private readonly problems = new Set<string>();

  /** Starts counting the buffers and textures `device` creates from now on. */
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
    const createTexture = device.createTexture.bind(device);
    device.createTexture = (descriptor: GPUTextureDescriptor): GPUTexture => {
      const texture = createTexture(descriptor);
      // Thrown inside three.js, an error would stall the renderer silently: kept, and thrown by the reader.
      let bytes = Number.NaN;
      try {
        bytes = textureBytes(descriptor);
      } catch (error) {
        this.problems.add(String(error));
      }
      this.liveTextures.set(texture, bytes);
      const destroy = texture.destroy.bind(texture);
      texture.destroy = () => {
        this.liveTextures.delete(texture);
        destroy();
      };
      return texture;
    };
    this.restore = () => {
      device.createBuffer = create;
      device.createTexture = createTexture;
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

  /** Textures created since the ledger started and not destroyed yet. */
  get textureCount(): number {
    return this.liveTextures.size;
  }

  /**
   * Their bytes summed ({@link textureBytes}).
   * @throws Error naming a texture format the ledger could not size
   */
  get textureBytes(): number {
    if (this.problems.size) throw new Error([...this.problems].join('; '));
    let sum = 0;
    for (const size of this.liveTextures.values()) sum += size;
    return sum;
  }

  /** Stops counting (the device's own `createBuffer` and `createTexture` again). */
  stop(): void {
    this.restore();
  }
}
