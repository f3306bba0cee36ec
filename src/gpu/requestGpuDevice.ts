/** Why WebGPU could not be started. */
export type GpuUnavailableReason = 'no-webgpu' | 'no-adapter' | 'device-failed';

/** A device, or the reason there is none, with words a user can act on. */
export type GpuAcquisition =
  | { ok: true; device: GPUDevice; adapter: GPUAdapter; adapterInfo: GPUAdapterInfo }
  | { ok: false; reason: GpuUnavailableReason; message: string };

/** What {@link requestGpuDevice} asks of the adapter beyond the defaults. */
export interface GpuDeviceOptions {
  /** Limits to raise, each capped at the adapter's own limit. */
  limits?: Record<string, number>;
  /** Features to enable where the adapter supports them (e.g. `timestamp-query` for benchmarks). */
  optionalFeatures?: GPUFeatureName[];
}

/** Where WebGPU is found, for messages to users. */
export const WEBGPU_HELP =
  'WebGPU is available in Chrome and Edge 113+ (Windows, macOS, ChromeOS, Android), Safari 26+ and ' +
  'Firefox 141+ on Windows. On Linux, start Chrome or Chromium with --enable-unsafe-webgpu ' +
  '(and --enable-features=Vulkan), or enable chrome://flags/#enable-unsafe-webgpu.';

/**
 * Requests a WebGPU adapter and device, never throwing: every failure comes back as a reason and a
 * message fit to show on the page.
 * @param gpu the `navigator.gpu` to use; `undefined` where the browser has none
 * @param options limits to raise (capped at what the adapter supports) and optional features to
 *   enable where the adapter has them
 */
export async function requestGpuDevice(
  gpu: GPU | undefined = globalThis.navigator?.gpu,
  options: GpuDeviceOptions = {},
): Promise<GpuAcquisition> {
  if (!gpu) {
    return { ok: false, reason: 'no-webgpu', message: `This browser does not expose WebGPU. ${WEBGPU_HELP}` };
  }
  let adapter: GPUAdapter | null = null;
  try {
    adapter = await gpu.requestAdapter({ powerPreference: 'high-performance' });
  } catch (error) {
    return {
      ok: false,
      reason: 'no-adapter',
      message: `WebGPU adapter request failed (${String(error)}). ${WEBGPU_HELP}`,
    };
  }
  if (!adapter) {
    return {
      ok: false,
      reason: 'no-adapter',
      message: `WebGPU is present but no GPU adapter is available (it may be disabled or blocklisted). ${WEBGPU_HELP}`,
    };
  }
  const requiredLimits: Record<string, number> = {};
  for (const [name, value] of Object.entries(options.limits ?? {})) {
    const supported = (adapter.limits as unknown as Record<string, number>)[name];
    if (typeof supported === 'number') requiredLimits[name] = Math.min(value, supported);
  }
  try {
    const requiredFeatures = (options.optionalFeatures ?? []).filter((f) => adapter.features.has(f));
    const device = await adapter.requestDevice({ requiredLimits, requiredFeatures });
    return { ok: true, device, adapter, adapterInfo: adapter.info };
  } catch (error) {
    return { ok: false, reason: 'device-failed', message: `The GPU refused to create a device: ${String(error)}` };
  }
}
