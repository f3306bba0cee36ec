import { useEffect, useRef, useState } from 'react';
import { Viewer } from './Viewer';

/** Props of {@link ViewerPanel}. */
export interface ViewerPanelProps {
  /** The app's WebGPU device. */
  device: GPUDevice;
  /** Called once the viewer exists, to fill its scene; returns a status line to show. */
  onReady: (viewer: Viewer) => Promise<string>;
}

/** A canvas with a {@link Viewer} on it, redrawn every frame, with a status line. */
export function ViewerPanel({ device, onReady }: ViewerPanelProps) {
  const canvasRef = useRef<HTMLCanvasElement>(null);
  const [status, setStatus] = useState('Starting the renderer…');

  useEffect(() => {
    const canvas = canvasRef.current;
    if (!canvas) return;
    let viewer: Viewer | null = null;
    let cancelled = false;
    Viewer.create(canvas, device)
      .then(async (v) => {
        if (cancelled) {
          v.dispose();
          return;
        }
        viewer = v;
        v.start();
        setStatus(await onReady(v));
      })
      .catch((error: unknown) => setStatus(`The viewer failed to start: ${String(error)}`));
    return () => {
      cancelled = true;
      viewer?.dispose();
    };
  }, [device, onReady]);

  return (
    <div className="viewer">
      <canvas ref={canvasRef} data-testid="viewer-canvas" />
      <div className="status" data-testid="viewer-status">
        {status}
      </div>
    </div>
  );
}
