import { useEffect, useRef, useState } from 'react';
import type { Body } from '../scene/Body';
import { Customizer } from './Customizer';
import type { ShownBody } from './showDefaultModel';
import { Viewer } from './Viewer';

/** Props of {@link ViewerPanel}. */
export interface ViewerPanelProps {
  /** The app's WebGPU device, or `null` to draw with WebGL 2 and evaluate on the CPU. */
  device: GPUDevice | null;
  /** Called once the viewer exists, to fill its scene with a body. */
  onReady: (viewer: Viewer) => Promise<ShownBody>;
}

/** A canvas with a {@link Viewer} on it, redrawn every frame, a status line and the customizer. */
export function ViewerPanel({ device, onReady }: ViewerPanelProps) {
  const canvasRef = useRef<HTMLCanvasElement>(null);
  const [status, setStatus] = useState('Starting the renderer…');
  const [body, setBody] = useState<Body | null>(null);
  useEffect(() => {
    const canvas = canvasRef.current;
    if (!canvas) return;
    let viewer: Viewer | null = null;
    let shown: Body | null = null;
    let cancelled = false;
    Viewer.create(canvas, device)
      .then(async (v) => {
        if (cancelled) {
          v.dispose();
          return;
        }
        viewer = v;
        v.start();
        const result = await onReady(v);
        shown = result.body;
        if (cancelled) return;
        result.body.addEventListener('error', ({ error }) =>
          setStatus(
            `That change could not be shown (${error instanceof Error ? error.message : String(error)}); the body keeps its last shape.`,
          ),
        );
        setStatus(result.status);
        setBody(result.body);
      })
      .catch((error: unknown) =>
        setStatus(`The viewer failed to start: ${error instanceof Error ? error.message : String(error)}`),
      );
    return () => {
      cancelled = true;
      shown?.dispose();
      viewer?.dispose();
    };
  }, [device, onReady]);
  return (
    <div className="workspace">
      <div className="viewer">
        <canvas ref={canvasRef} data-testid="viewer-canvas" />
        <div className="status" data-testid="viewer-status">
          {status}
        </div>
      </div>
      {body && <Customizer body={body} attributes={body.model.meta.skeletalAttributes} />}
    </div>
  );
}
