import { useCallback, useEffect, useRef, useState } from 'react';
import { PhotoFitError, type PhotoFitResult, PhotoFitter } from '../fit/PhotoFitter';
import { loadPhoto, type Photo } from '../fit/photo/loadPhoto';
import { PhotoError } from '../fit/photo/PhotoError';
import type { BodyParams } from '../model/BodyParameters';
import type { Body } from '../scene/Body';
import { drawFitOverlay, type OverlayMode } from './drawFitOverlay';
import { fitResultJson } from './fitResultJson';

/** Props of {@link FitPanel}. */
export interface FitPanelProps {
  /** The body a fit drives. */
  body: Body;
  /** The model the solver loads in its Worker (the body's `model.json`, on this origin). */
  modelUrl: string;
  /** Called after a fit was applied to `body` (the customizer shows the new values). */
  onApplied: (result: PhotoFitResult) => void;
  /** Looks at the body from the photo's camera. */
  onViewFromPhoto: (result: PhotoFitResult) => void;
}

type FitState =
  | { kind: 'idle' }
  | { kind: 'running'; text: string; fraction: number }
  | { kind: 'failed'; text: string }
  | { kind: 'done'; result: PhotoFitResult; before: BodyParams };

const STAGE_TEXT: Record<string, string> = {
  load: 'Loading the person detector (about 22 MB, once)…',
  detect: 'Looking for people…',
  landmarks: 'Finding the body’s landmarks…',
  hands: 'Finding the hands…',
  face: 'Finding the face…',
  initialise: 'Placing the camera…',
  body: 'Fitting skeleton and pose',
  expression: 'Fitting the expression…',
  surface: 'Fitting the surface to the outline',
};

/** Pixels of the overlay's longest side. */
const OVERLAY_SIDE = 320;

/**
 * "Fit to a photo": pick, drop or paste a JPEG, PNG or WebP; the person's pose, skeleton and hands are
 * found and fitted in this browser (the photo is not uploaded), then set on the body. The photo is
 * shown with the detected keypoints (green) and the fitted body's (orange); several people offer a pick.
 */
export function FitPanel({ body, modelUrl, onApplied, onViewFromPhoto }: FitPanelProps) {
  const [state, setState] = useState<FitState>({ kind: 'idle' });
  const [photo, setPhoto] = useState<Photo | null>(null);
  const [mode, setMode] = useState<OverlayMode>('fitted');
  const fitter = useRef<PhotoFitter | null>(null);
  const running = useRef<AbortController | null>(null);
  const canvas = useRef<HTMLCanvasElement>(null);
  const input = useRef<HTMLInputElement>(null);

  useEffect(
    () => () => {
      running.current?.abort();
      fitter.current?.dispose();
    },
    [],
  );

  const run = useCallback(
    async (next: Photo, person?: number) => {
      running.current?.abort();
      const controller = new AbortController();
      running.current = controller;
      fitter.current ??= new PhotoFitter(modelUrl);
      setState({ kind: 'running', text: STAGE_TEXT.load, fraction: 0 });
      try {
        const result = await fitter.current.fit(next, {
          person,
          signal: controller.signal,
          onProgress: (p) => {
            const base = STAGE_TEXT[p.stage] ?? 'Working…';
            const text = p.stage === 'body' || p.stage === 'surface' ? `${base} (iteration ${p.iteration})…` : base;
            setState({ kind: 'running', text, fraction: p.fraction });
          },
        });
        if (controller.signal.aborted) return;
        // The fitted translation is the body's place in the photo's camera frame; in the viewer the body
        // stays where it stands (onViewFromPhoto moves the camera instead).
        const before = body.params.getParams();
        const { rotations } = result.fit.parameters.pose;
        body.params.setParams({ ...result.fit.parameters, pose: { rotations, translation: before.pose.translation } });
        setState({ kind: 'done', result, before });
        onApplied(result);
      } catch (error) {
        if (controller.signal.aborted || (error instanceof Error && error.name === 'AbortError')) {
          setState({ kind: 'idle' });
          return;
        }
        const known = error instanceof PhotoFitError || error instanceof PhotoError;
        const text = error instanceof Error ? error.message : String(error);
        setState({ kind: 'failed', text: known ? text : `The fit failed: ${text}` });
      } finally {
        if (running.current === controller) running.current = null;
      }
    },
    [body, modelUrl, onApplied],
  );

  const take = useCallback(
    async (file: Blob | null | undefined) => {
      if (!file) return;
      let next: Photo;
      try {
        next = await loadPhoto(file);
      } catch (error) {
        // The body and any earlier photo stay as they were.
        setState({ kind: 'failed', text: error instanceof Error ? error.message : String(error) });
        return;
      }
      setPhoto((old) => {
        old?.bitmap.close();
        return next;
      });
      await run(next);
    },
    [run],
  );

  useEffect(() => {
    const onPaste = (event: ClipboardEvent) => {
      const item = Array.from(event.clipboardData?.items ?? []).find((i) => i.kind === 'file');
      if (!item) return;
      event.preventDefault();
      void take(item.getAsFile());
    };
    document.addEventListener('paste', onPaste);
    return () => document.removeEventListener('paste', onPaste);
  }, [take]);

  const result = state.kind === 'done' ? state.result : null;
  // Redrawn when the photo, the result or the mode changes, not on every progress report of a fit.
  useEffect(() => {
    if (!canvas.current || !photo) return;
    drawFitOverlay(canvas.current, photo.bitmap, OVERLAY_SIDE, result, { mode, faces: body.model.faces });
  }, [photo, result, mode, body]);

  return (
    <details
      className="fit-panel"
      open
      data-testid="fit-panel"
      onDragOver={(e) => e.preventDefault()}
      onDrop={(e) => {
        e.preventDefault();
        void take(e.dataTransfer.files[0]);
      }}
    >
      <summary>Fit to a photo</summary>
      <div className="fit-drop" data-testid="fit-drop">
        <p>
          Drop, paste or{' '}
          <button type="button" onClick={() => input.current?.click()}>
            choose a photo
          </button>{' '}
          of one person (JPEG, PNG or WebP). It is fitted in this browser and never uploaded.
        </p>
        <input
          ref={input}
          type="file"
          accept="image/jpeg,image/png,image/webp"
          aria-label="photo to fit"
          hidden
          onChange={(e) => {
            void take(e.target.files?.[0]);
            e.target.value = '';
          }}
        />
      </div>
      {state.kind === 'running' && (
        <div className="fit-progress" role="status" data-testid="fit-status">
          <progress value={state.fraction} max={1} /> {state.text}{' '}
          <button type="button" onClick={() => running.current?.abort()}>
            Cancel
          </button>
        </div>
      )}
      {state.kind === 'failed' && (
        <p className="customizer-error" role="alert" data-testid="fit-error">
          {state.text}
        </p>
      )}
      {photo && <canvas ref={canvas} className="fit-overlay" data-testid="fit-overlay" />}
      {result && (
        <div className="fit-result" data-testid="fit-result" role="status">
          <p>
            Fitted in {((result.milliseconds.perception + result.milliseconds.solve) / 1000).toFixed(1)} s: keypoints{' '}
            {meanPixelError(result).toFixed(1)} px from the detections on average; camera{' '}
            {result.fit.camera.fovYDegrees.toFixed(0)}° vertical field of view (
            {result.fit.camera.focalSource === 'exif'
              ? 'from the photo’s EXIF'
              : 'assumed: the photo has no focal length'}
            ). The surface comes from the person's outline; loose clothing widens it, so the fit leans thin there.
          </p>
          {result.people.length > 1 && (
            <p>
              {result.people.length} people found; fit{' '}
              {result.people.map((d, i) => (
                <button
                  type="button"
                  key={`${d.xmin.toFixed(5)},${d.ymin.toFixed(5)}`}
                  disabled={i === result.person}
                  onClick={() => photo && void run(photo, i)}
                >
                  person {i + 1}
                </button>
              ))}
            </p>
          )}
          <fieldset className="fit-mode">
            <legend>Over the photo</legend>
            <label>
              <input type="radio" name="fit-mode" checked={mode === 'fitted'} onChange={() => setMode('fitted')} />
              fitted body
            </label>
            <label>
              <input
                type="radio"
                name="fit-mode"
                checked={mode === 'detections'}
                onChange={() => setMode('detections')}
              />
              detections and mask
            </label>
          </fieldset>
          <div className="fit-actions">
            <button type="button" onClick={() => onViewFromPhoto(result)}>
              View from the photo’s camera
            </button>
            <button
              type="button"
              onClick={() => {
                if (state.kind !== 'done') return;
                body.params.setParams(state.before);
                setState({ kind: 'idle' });
                onApplied(result);
              }}
            >
              Undo the fit
            </button>
            <button type="button" onClick={() => download(fitResultJson(result), 'atlas-fit.json')}>
              Save the result (JSON)
            </button>
          </div>
        </div>
      )}
    </details>
  );
}

/** Offers `text` as a file download; nothing leaves the page. */
function download(text: string, name: string): void {
  const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

/** Mean distance between the fitted body's projected keypoints and the visible detections, pixels. */
export function meanPixelError(result: PhotoFitResult): number {
  const { keypoints, visibility } = result.input;
  const projected = result.fit.projected;
  let sum = 0;
  let count = 0;
  for (let i = 0; i < visibility.length; i++) {
    if (visibility[i] < 0.5) continue;
    sum += Math.hypot(projected[2 * i] - keypoints[2 * i], projected[2 * i + 1] - keypoints[2 * i + 1]);
    count++;
  }
  return count ? sum / count : Number.NaN;
}
