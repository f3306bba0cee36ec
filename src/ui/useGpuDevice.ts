import { useEffect, useState } from 'react';
import { type GpuAcquisition, requestGpuDevice } from '../gpu/requestGpuDevice';

/** The app's GPU state: starting, unavailable (with why), or a device with its generation. */
export type GpuState =
  | { status: 'starting' }
  | { status: 'unavailable'; message: string }
  | { status: 'ready'; device: GPUDevice; adapterInfo: GPUAdapterInfo; generation: number; notice: string | null };

/**
 * Holds a WebGPU device for the app and replaces it when it is lost (driver reset, GPU removed,
 * tab in the background too long): the components keyed on `generation` then rebuild on the new
 * device, and `notice` says what happened.
 */
export function useGpuDevice(): GpuState {
  const [state, setState] = useState<GpuState>({ status: 'starting' });

  useEffect(() => {
    let disposed = false;
    let generation = 0;
    let current: GPUDevice | null = null;
    /** `lost`: why the previous device went, where this replaces one. */
    const acquire = async (lost: string | null): Promise<void> => {
      const got: GpuAcquisition = await requestGpuDevice();
      if (disposed) {
        if (got.ok) got.device.destroy();
        return;
      }
      if (!got.ok) {
        const message = lost
          ? `The GPU device was lost (${lost}) and a new one could not be created. ${got.message}`
          : got.message;
        setState({ status: 'unavailable', message });
        return;
      }
      const notice = lost ? `The GPU device was lost (${lost}); it was recreated and the body redrawn.` : null;
      current = got.device;
      generation += 1;
      setState({ status: 'ready', device: got.device, adapterInfo: got.adapterInfo, generation, notice });
      got.device.lost.then((info) => {
        if (disposed || current !== got.device) return;
        console.warn(`GPU device lost (${info.reason}): ${info.message}`);
        acquire(info.reason || 'unknown');
      });
    };
    acquire(null);
    return () => {
      disposed = true;
      current?.destroy();
    };
  }, []);

  return state;
}
