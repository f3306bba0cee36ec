import { useCallback, useEffect, useRef, useState } from 'react';
import { Vector3 } from 'three/webgpu';
import type { PhotoFitResult } from '../fit/PhotoFitter';
import type { LoadProgress } from '../model/loadModel';
import type { Body } from '../scene/Body';
import { Customizer } from './Customizer';
import { ExportMenu } from './export/ExportMenu';
import { FitPanel } from './FitPanel';
import { MeasurementsPanel } from './measure/MeasurementsPanel';
import { PosePanel } from './pose/PosePanel';
import { DEFAULT_MODEL_URL, type ShownBody } from './showDefaultModel';
import type { BodyStateController } from './state/BodyStateController';
import { StateToolbar } from './state/StateToolbar';
import { useBodyState } from './state/useBodyState';
import { Viewer } from './Viewer';
import { LoadingProgress } from './viewport/LoadingProgress';
import { ViewToolbar } from './viewport/ViewToolbar';

declare global {
  interface Window {
    /** Development only: the page's viewer, for the e2e tests' frame counts and camera checks. */
    atlasViewer?: Viewer;
  }
}

/** Props of {@link ViewerPanel}. */
export interface ViewerPanelProps {
  /** The app's WebGPU device, or `null` to draw with WebGL 2 and evaluate on the CPU. */
  device: GPUDevice | null;
  /** Called once the viewer exists, to fill its scene with a body, reporting the download's progress. */
  onReady: (viewer: Viewer, onProgress: (progress: LoadProgress) => void) => Promise<ShownBody>;
}

const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

/**
 * A canvas with a {@link Viewer} on it, redrawn every frame, a status line (the level's vertex count,
 * or what failed) and the customizer. Where `onReady` first shows a mean body (`ShownBody.next`), a
 * "loading the surface and expression bases" notice stands in for the customizer until the whole body replaces it; if that
 * fails, the mean body stays and the status line says why.
 */
export function ViewerPanel({ device, onReady }: ViewerPanelProps) {
  const canvasRef = useRef<HTMLCanvasElement>(null);
  const [shown, setShown] = useState<ShownBody | null>(null);
  // What the body shows (its level and vertex count), or what failed; a failure stays until the next
  // level switch.
  const [status, setStatus] = useState({ text: 'Starting the renderer…', failed: false });
  // The mean body is shown while the bases load: no customizer yet, a notice in its place.
  const [waiting, setWaiting] = useState<string | null>(null);
  // Bumped whenever something replaced the body's parameters (a fit, undo/redo, a link, a file): what
  // shows parameter values is keyed on it and remounts to show the new ones.
  const [generation, setGeneration] = useState(0);
  const viewerRef = useRef<Viewer | null>(null);
  // The viewer and the body it draws (the mean body first), for the view toolbar.
  const [viewerShown, setViewerShown] = useState<Viewer | null>(null);
  const [drawn, setDrawn] = useState<Body | null>(null);
  // The model's download: which step and how many bytes, until the whole body is in.
  const [loading, setLoading] = useState<{ label: string; progress: LoadProgress | null } | null>(null);
  const stateRef = useRef<BodyStateController | null>(null);
  // The one path after a change of the parameters from code: a history step, the link, the views.
  const onParametersReplaced = useCallback(() => {
    stateRef.current?.commit();
    setGeneration((n) => n + 1);
    if (shown) setStatus({ text: shown.describe(), failed: false });
  }, [shown]);
  const bodyState = useBodyState(shown?.body ?? null, onParametersReplaced, viewerShown);
  stateRef.current = bodyState;
  const onViewFromPhoto = useCallback(
    (result: PhotoFitResult) => {
      const viewer = viewerRef.current;
      if (!viewer || !shown) return;
      // The fit places the body in the photo's camera frame (camera at the origin, looking down −Z);
      // the viewer keeps the body where it stands, so the camera goes to the body's place minus that offset.
      const t = result.fit.parameters.pose.translation;
      const here = shown.body.params.getParams().pose.translation ?? [0, 0, 0];
      // The body's displayed root also moved it onto the floor (Body.setStandsOnFloor).
      const lift = shown.body.position;
      const position = new Vector3(here[0] - t[0], here[1] - t[1], here[2] - t[2]).add(lift);
      const target = position.clone().add(new Vector3(0, 0, t[2]));
      viewer.viewFrom(position, target, result.fit.camera.fovYDegrees);
    },
    [shown],
  );
  useEffect(() => {
    const canvas = canvasRef.current;
    if (!canvas) return;
    let viewer: Viewer | null = null;
    let current: ShownBody | null = null;
    let cancelled = false;
    const show = (result: ShownBody) => {
      current = result;
      setDrawn(result.body);
      result.body.addEventListener('error', ({ error }) =>
        setStatus({
          text: `That change could not be shown (${message(error)}); the body keeps its last shape.`,
          failed: true,
        }),
      );
      setStatus({ text: result.describe(), failed: false });
    };
    const start = async () => {
      try {
        viewer = await Viewer.create(canvas, device);
        viewerRef.current = viewer;
      } catch (error) {
        setStatus({ text: `The renderer failed to start: ${message(error)}`, failed: true });
        return;
      }
      if (cancelled) {
        viewer.dispose();
        return;
      }
      viewer.start();
      if (import.meta.env.DEV) window.atlasViewer = viewer;
      setViewerShown(viewer);
      setStatus({ text: 'Downloading the body model…', failed: false });
      setLoading({ label: 'Downloading the body model', progress: null });
      // Files still arriving after the whole body settled (one failed, the others go on) report nothing.
      let settled = false;
      const onProgress = (progress: LoadProgress) => {
        if (cancelled || settled) return;
        const label =
          progress.step === 'core' ? 'Downloading the body model' : 'Loading the surface and expression bases';
        setLoading({ label, progress });
      };
      let result: ShownBody;
      try {
        result = await onReady(viewer, onProgress);
      } catch (error) {
        if (cancelled) return;
        setLoading(null);
        setStatus({ text: `The body model could not be loaded: ${message(error)}`, failed: true });
        return;
      }
      if (cancelled) {
        result.dispose();
        return;
      }
      show(result);
      if (!result.next) {
        settled = true;
        setLoading(null);
        setShown(result);
        return;
      }
      setWaiting('Loading the surface and expression bases… The sliders appear when they have arrived.');
      try {
        const whole = await result.next.finally(() => {
          settled = true;
        });
        if (cancelled) {
          whole.dispose();
          return;
        }
        show(whole);
        setLoading(null);
        setWaiting(null);
        setShown(whole);
        // The status line names what runs the correctives' MLP once onnxruntime-web has taken it over.
        whole.correctives?.then(
          () => !cancelled && setStatus({ text: whole.describe(), failed: false }),
          () => !cancelled && setStatus({ text: whole.describe(), failed: false }),
        );
      } catch (error) {
        if (cancelled) return;
        const text = `The surface and expression bases could not be loaded: ${message(error)}. The mean body stays; reload to try again.`;
        setLoading(null);
        setStatus({ text, failed: true });
        setWaiting(text);
      }
    };
    start();
    return () => {
      cancelled = true;
      viewerRef.current = null;
      if (window.atlasViewer === viewer) window.atlasViewer = undefined;
      (current as ShownBody | null)?.dispose();
      viewer?.dispose();
    };
  }, [device, onReady]);
  return (
    <div className="workspace">
      <div className="viewer">
        <canvas ref={canvasRef} data-testid="viewer-canvas" />
        {viewerShown && <ViewToolbar viewer={viewerShown} body={drawn} />}
        {loading && !drawn && <LoadingProgress {...loading} placement="center" />}
        <div className="status" data-testid="viewer-status" role={status.failed ? 'alert' : 'status'}>
          {loading && drawn && <LoadingProgress {...loading} placement="inline" />}
          {status.text}
        </div>
      </div>
      {waiting && !shown && (
        <aside className="customizer customizer-loading" data-testid="customizer-loading">
          <p>{waiting}</p>
        </aside>
      )}
      {shown && (
        <div className="side-panel">
          {bodyState && <StateToolbar controller={bodyState} />}
          <ExportMenu body={shown.body} viewer={viewerRef.current} />
          <FitPanel
            body={shown.body}
            modelUrl={new URL(DEFAULT_MODEL_URL, globalThis.location.href).href}
            onApplied={onParametersReplaced}
            onViewFromPhoto={onViewFromPhoto}
          />
          <MeasurementsPanel body={shown.body} onParametersReplaced={onParametersReplaced} />
          <PosePanel
            body={shown.body}
            modelJsonUrl={DEFAULT_MODEL_URL}
            clipsUrl={`${import.meta.env.BASE_URL}clips/`}
            onParametersReplaced={onParametersReplaced}
          />
          <Customizer
            key={generation}
            body={shown.body}
            onLevelChange={() => setStatus({ text: shown.describe(), failed: false })}
          />
        </div>
      )}
    </div>
  );
}
