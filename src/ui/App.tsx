import { useCallback, useEffect } from 'react';
import type { LoadProgress } from '../model/loadModel';
import { ErrorBoundary } from './ErrorBoundary';
import { GpuUnavailable } from './GpuUnavailable';
import { showDefaultModel } from './showDefaultModel';
import { useGpuDevice } from './useGpuDevice';
import type { Viewer } from './Viewer';
import { ViewerPanel } from './ViewerPanel';

declare global {
  interface Window {
    /** Development-only hooks for the e2e tests (absent from production builds). */
    atlasDebug?: { loseDevice(): void };
  }
}

/** The ATLAS Web page: a WebGPU check, then the viewer; a lost device is replaced. */
export function App() {
  const gpu = useGpuDevice();
  const fill = useCallback(
    (viewer: Viewer, onProgress: (progress: LoadProgress) => void) => showDefaultModel(viewer, onProgress),
    [],
  );

  useEffect(() => {
    if (!import.meta.env.DEV || gpu.status !== 'ready') return;
    window.atlasDebug = { loseDevice: () => gpu.device.destroy() };
  }, [gpu]);

  let body = <p className="status">Starting WebGPU…</p>;
  if (gpu.status === 'unavailable') {
    body = (
      <>
        <GpuUnavailable message={gpu.message} />
        <ViewerPanel device={null} onReady={fill} />
      </>
    );
  }
  if (gpu.status === 'ready') {
    body = (
      <>
        {gpu.notice && (
          <p className="status" role="status" data-testid="gpu-notice">
            {gpu.notice}
          </p>
        )}
        <ViewerPanel key={gpu.generation} device={gpu.device} onReady={fill} />
      </>
    );
  }

  return (
    <ErrorBoundary>
      <div className="app">
        <header>
          <h1>ATLAS Web</h1>
          <span>parametric human body viewer</span>
        </header>
        {body}
      </div>
    </ErrorBoundary>
  );
}
