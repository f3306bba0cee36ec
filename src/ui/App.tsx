import { useCallback, useEffect, useState } from 'react';
import { type GpuAcquisition, requestGpuDevice } from '../gpu/requestGpuDevice';
import { ErrorBoundary } from './ErrorBoundary';
import { GpuUnavailable } from './GpuUnavailable';
import { showDefaultModel } from './showDefaultModel';
import type { Viewer } from './Viewer';
import { ViewerPanel } from './ViewerPanel';

/** The ATLAS Web page: a WebGPU check, then the viewer. */
export function App() {
  const [gpu, setGpu] = useState<GpuAcquisition | null>(null);

  useEffect(() => {
    requestGpuDevice().then(setGpu);
  }, []);

  const fill = useCallback((viewer: Viewer) => showDefaultModel(viewer), []);

  let body = <p className="status">Starting WebGPU…</p>;
  if (gpu && !gpu.ok) body = <GpuUnavailable message={gpu.message} />;
  if (gpu?.ok) body = <ViewerPanel device={gpu.device} onReady={fill} />;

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
