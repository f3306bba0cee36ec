import type { Ort } from '../kinematics/loadOrt';

/**
 * Puts onnxruntime-web's WebGPU EP (the JSEP build, `loadOrt('webgpu')`) on the app's own `device`,
 * so that its output buffers can be bound by the app's kernels. Call before the first WebGPU session.
 *
 * onnxruntime-web 1.31.1 ignores `ort.env.webgpu.device` (microsoft/onnxruntime#26107): its first
 * WebGPU session asks `ort.env.webgpu.adapter` (or a new adapter) for a device of its own. So the
 * adapter it is given answers with `device`, and reports that device's limits and features, which
 * are therefore what the EP plans its kernels for. `ort.env.webgpu.device` is set too, for builds
 * that honour it. {@link checkOrtDevice} confirms it took.
 * @throws Error where onnxruntime-web already runs WebGPU on another device (one per page)
 */
export function putOrtOnDevice(ort: Ort, device: GPUDevice): void {
  const current = Object.getOwnPropertyDescriptor(ort.env.webgpu, 'device');
  if (current && 'value' in current && current.value !== undefined) {
    if (current.value !== device) throw new Error('onnxruntime-web already runs WebGPU on another device');
    return;
  }
  const adapter: Pick<GPUAdapter, 'limits' | 'features' | 'info' | 'requestDevice'> = {
    limits: device.limits,
    features: device.features,
    info: device.adapterInfo,
    requestDevice: () => Promise.resolve(device),
  };
  // The EP reads no more of an adapter than these four members.
  ort.env.webgpu.adapter = adapter as GPUAdapter;
  ort.env.webgpu.device = device;
}

/**
 * Confirms that onnxruntime-web's WebGPU EP runs on `device` (after the first WebGPU session).
 * @throws Error where it created a device of its own
 */
export async function checkOrtDevice(ort: Ort, device: GPUDevice): Promise<void> {
  if ((await ort.env.webgpu.device) !== device) {
    throw new Error("onnxruntime-web's WebGPU EP runs on a device of its own, not the app's");
  }
}
