import { useEffect, useState } from 'react';
import type { Body } from '../../scene/Body';
import type { Viewer } from '../Viewer';
import { FpsReadout } from './FpsReadout';
import './viewport.css';

/** Props of {@link ViewToolbar}. */
export interface ViewToolbarProps {
  /** The viewer the toolbar drives. */
  viewer: Viewer;
  /** The body whose skeleton overlay the toolbar shows, or `null` while none is loaded. */
  body: Body | null;
}

/** One on/off button of the toolbar. */
function Toggle({ label, on, onToggle }: { label: string; on: boolean; onToggle: (on: boolean) => void }) {
  return (
    <button type="button" className="viewport-toggle" aria-pressed={on} onClick={() => onToggle(!on)}>
      {label}
    </button>
  );
}

/**
 * The view toolbar over the viewer's top right corner: wireframe, the skeleton overlay, the fps
 * readout, and "Frame" (the camera back to the front of the body).
 */
export function ViewToolbar({ viewer, body }: ViewToolbarProps) {
  const [wireframe, setWireframe] = useState(viewer.wireframeShown);
  const [skeleton, setSkeleton] = useState(body?.skeleton.visible ?? false);
  const [fps, setFps] = useState(false);
  // The overlay can be switched elsewhere too (the customizer): follow the body.
  useEffect(() => {
    if (!body) return;
    const follow = () => setSkeleton(body.skeleton.visible);
    follow();
    body.addEventListener('changed', follow);
    return () => body.removeEventListener('changed', follow);
  }, [body]);
  return (
    <div className="viewport-toolbar" role="toolbar" aria-label="view" data-testid="view-toolbar">
      <Toggle
        label="Wireframe"
        on={wireframe}
        onToggle={(on) => {
          viewer.setWireframe(on);
          setWireframe(on);
        }}
      />
      <Toggle
        label="Skeleton"
        on={skeleton}
        onToggle={(on) => {
          body?.showSkeleton(on);
          setSkeleton(on);
        }}
      />
      <Toggle label="FPS" on={fps} onToggle={setFps} />
      <button type="button" className="viewport-toggle" onClick={() => viewer.frameBodies()}>
        Frame
      </button>
      {fps && <FpsReadout viewer={viewer} />}
    </div>
  );
}
