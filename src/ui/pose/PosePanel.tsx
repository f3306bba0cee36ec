import { useCallback, useEffect, useMemo, useRef, useState } from 'react';
import { PoseDecoder } from '../../fit/solve/PoseDecoder';
import { loadModelFile } from '../../model/loadModel';
import { mirrorRotations, presetRotations } from '../../model/poses/jointRotations';
import { PRESETS } from '../../model/poses/presetData';
import { SeededRandom } from '../../model/poses/SeededRandom';
import type { Body } from '../../scene/Body';
import { ClipPlayer } from '../../scene/ClipPlayer';
import { PoseControls } from '../PoseControls';
import { ClipTimeline } from './ClipTimeline';
import { randomPriorPose } from './randomPriorPose';
import './pose.css';

/** Props of {@link PosePanel}. */
export interface PosePanelProps {
  /** The body to pose. */
  body: Body;
  /** URL of the model's `model.json` (the pose prior's decoder is fetched beside it on first use). */
  modelJsonUrl: string;
  /** URL of the folder of motion clips (`manifest.json` and the clip files). */
  clipsUrl: string;
  /** Called after a randomise replaced skeleton or surface parameters, so that their sliders show them. */
  onParametersReplaced?: () => void;
}

/** Clip of the skeleton and surface draws, in standard deviations (the priors are N(0, I)). */
export const RANDOM_BOUND = 2.5;
const message = (error: unknown) => (error instanceof Error ? error.message : String(error));
const newSeed = () => Math.floor(Math.random() * 2 ** 32);

/**
 * Pose and motion: presets, mirror, rest pose, per-joint rotation sliders, clip playback, and random
 * skeleton, surface and pose from the model's priors. Every edit goes through `body.params`.
 */
export function PosePanel({ body, modelJsonUrl, clipsUrl, onParametersReplaced }: PosePanelProps) {
  const params = body.params;
  const meta = body.model.meta;
  const limits = useMemo(
    () =>
      meta.learned.jointLimits
        ? {
            lower: body.model.f32(meta.learned.jointLimits.lower),
            upper: body.model.f32(meta.learned.jointLimits.upper),
          }
        : null,
    [body, meta],
  );
  const player = useMemo(() => new ClipPlayer(params), [params]);
  useEffect(() => () => player.dispose(), [player]);
  // The sliders remount (and so show the pose) when `revision` changes; `seen` is the pose revision they show.
  const [revision, setRevision] = useState(0);
  const seen = useRef(params.revisions.pose);
  const [note, setNote] = useState<{ text: string; failed: boolean } | null>(null);
  const decoder = useRef<Promise<PoseDecoder> | null>(null);
  // The joint last dragged in the viewport: the joint picker shows it.
  const [dragged, setDragged] = useState<{ joint: number } | null>(null);
  // A stool under a seated body: on with "Sitting", off with the other presets and the rest pose.
  const [stool, setStool] = useState(body.stoolShown);
  const showStool = (on: boolean) => {
    body.showStool(on);
    setStool(on);
  };

  const poseSet = useCallback(() => {
    seen.current = params.revisions.pose;
    setRevision((r) => r + 1);
  }, [params]);
  // A pose set elsewhere (the customizer's Reset, a photo fit, undo) reaches the sliders too.
  useEffect(() => {
    const evaluated = () => {
      if (params.revisions.pose !== seen.current && !player.playing) poseSet();
    };
    body.addEventListener('evaluated', evaluated);
    return () => body.removeEventListener('evaluated', evaluated);
  }, [body, params, player, poseSet]);
  // A joint dragged in the viewport stops a playing clip (which would set the pose back) and is picked.
  useEffect(() => {
    const dragging = ({ joint, active }: { joint: number; active: boolean }) => {
      if (!active) return;
      player.pause();
      setDragged({ joint });
    };
    body.addEventListener('jointDrag', dragging);
    return () => body.removeEventListener('jointDrag', dragging);
  }, [body, player]);

  const act = (what: () => string | undefined) => {
    player.pause();
    try {
      const text = what();
      setNote(text ? { text, failed: false } : null);
    } catch (error) {
      setNote({ text: message(error), failed: true });
    }
    poseSet();
  };
  const setRotations = (rotations: Float32Array) => params.setParams({ pose: { rotations } });

  const randomPose = async () => {
    player.pause();
    const prior = meta.learned.posePrior;
    if (!prior) {
      setNote({ text: 'This model has no pose prior to draw from.', failed: true });
      return;
    }
    try {
      decoder.current ??= loadModelFile(new URL(modelJsonUrl, globalThis.location.href), meta, prior.decoder).then(
        (bytes) => PoseDecoder.fromOnnx(bytes, prior),
      );
      const seed = newSeed();
      const { rotations, clamped } = randomPriorPose(
        await decoder.current,
        new SeededRandom(seed),
        params.rotations,
        limits ?? { lower: params.rotations.map(() => -Math.PI), upper: params.rotations.map(() => Math.PI) },
      );
      setRotations(rotations);
      setNote({
        text: `Pose from the prior (seed ${seed}; ${clamped} ${clamped === 1 ? 'angle' : 'angles'} clamped to the limits).`,
        failed: false,
      });
    } catch (error) {
      decoder.current = null;
      setNote({ text: `No random pose: ${message(error)}`, failed: true });
    }
    poseSet();
  };

  return (
    <details className="pose-panel">
      <summary>Pose</summary>
      <fieldset className="pose-presets">
        <legend>Presets</legend>
        {PRESETS.map((preset) => (
          <button
            key={preset.id}
            type="button"
            onClick={() =>
              act(() => {
                setRotations(presetRotations(preset, params.names.joint));
                showStool(preset.id === 'sitting');
                return undefined;
              })
            }
          >
            {preset.label}
          </button>
        ))}
      </fieldset>
      <label className="pose-row" title="A stool under the body while it sits (its seat below its knees)">
        <input type="checkbox" checked={stool} onChange={(e) => showStool(e.target.checked)} /> stool under a seated
        body
      </label>
      <div className="pose-row">
        <button
          type="button"
          title="Left and right swap: each joint takes its twin's angles, mirrored"
          onClick={() =>
            act(() => {
              setRotations(mirrorRotations(params.rotations, meta.joints));
              return undefined;
            })
          }
        >
          Mirror
        </button>
        <button
          type="button"
          title="Every joint back to 0: the model's rest pose"
          onClick={() =>
            act(() => {
              setRotations(new Float32Array(params.rotations.length));
              showStool(false);
              return undefined;
            })
          }
        >
          Rest pose
        </button>
        <button type="button" onClick={randomPose}>
          Random pose
        </button>
      </div>
      <div className="pose-row">
        <button
          type="button"
          title={`Skeleton components β^k ~ N(0, 1), clipped to ±${RANDOM_BOUND}`}
          onClick={() => {
            const seed = newSeed();
            act(() => {
              params.setParams({
                skeleton: { coefficients: new SeededRandom(seed).clippedNormals(params.skeleton.length, RANDOM_BOUND) },
              });
              return `Random skeleton (seed ${seed}).`;
            });
            onParametersReplaced?.();
          }}
        >
          Random skeleton
        </button>
        <button
          type="button"
          title={`Surface components β^s ~ N(0, 1), clipped to ±${RANDOM_BOUND}`}
          onClick={() => {
            const seed = newSeed();
            act(() => {
              params.setParams({ surface: new SeededRandom(seed).clippedNormals(params.surface.length, RANDOM_BOUND) });
              return `Random surface (seed ${seed}).`;
            });
            onParametersReplaced?.();
          }}
        >
          Random surface
        </button>
      </div>
      {note && (
        <p className={note.failed ? 'pose-error' : 'pose-note'} role={note.failed ? 'alert' : 'status'}>
          {note.text}
        </p>
      )}
      <h3>Motion</h3>
      <ClipTimeline body={body} player={player} clipsUrl={clipsUrl} onPoseSet={poseSet} />
      <h3>Joints</h3>
      <PoseControls
        params={params}
        limits={limits}
        revision={revision}
        focus={dragged}
        onEdited={() => {
          player.pause();
          seen.current = params.revisions.pose;
        }}
      />
    </details>
  );
}
