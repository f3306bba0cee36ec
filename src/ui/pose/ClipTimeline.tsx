import { useEffect, useMemo, useRef, useState } from 'react';
import { type ClipManifest, parseClipManifest } from '../../model/poses/clipManifest';
import { MotionClip } from '../../model/poses/MotionClip';
import type { Body } from '../../scene/Body';
import type { ClipPlayer } from '../../scene/ClipPlayer';

/** Props of {@link ClipTimeline}. */
export interface ClipTimelineProps {
  /** The body the clips pose. */
  body: Body;
  /** The player (shared with the pose panel, which pauses it before its own edits). */
  player: ClipPlayer;
  /** URL of the folder holding `manifest.json` and the clip files (same origin). */
  clipsUrl: string;
  /** Called when playback leaves the body in a pose the sliders should show (paused, scrubbed, ended). */
  onPoseSet: () => void;
}

const SPEEDS = [0.25, 0.5, 1, 1.5, 2];
const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

async function fetchOk(url: URL): Promise<Response> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status}`);
  return response;
}

/**
 * Motion playback: a clip picker, play/pause, a timeline to scrub, speed, loop and in-place switches, and
 * the rate at which the body is re-evaluated while playing (each frame sets the pose, so the correctives'
 * MLP runs every frame). The manifest is fetched on mount, a clip's file when it is first picked.
 */
export function ClipTimeline({ body, player, clipsUrl, onPoseSet }: ClipTimelineProps) {
  const [manifest, setManifest] = useState<ClipManifest | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [clipId, setClipId] = useState('');
  const [time, setTime] = useState(0);
  const [playing, setPlaying] = useState(false);
  const [speed, setSpeed] = useState(player.speed);
  const [loop, setLoop] = useState(player.loop);
  const [inPlace, setInPlace] = useState(player.inPlace);
  const [rate, setRate] = useState<number | null>(null);
  const clips = useRef(new Map<string, MotionClip>());
  const base = useMemo(() => new URL(clipsUrl, globalThis.location.href), [clipsUrl]);

  useEffect(() => {
    let cancelled = false;
    fetchOk(new URL('manifest.json', base))
      .then((r) => r.json())
      .then((raw) => {
        if (cancelled) return;
        const m = parseClipManifest(raw, body.params.names.joint);
        setManifest(m);
        setClipId(m.clips[0]?.id ?? '');
      })
      .catch((e) => !cancelled && setError(`The motion clips could not be loaded: ${message(e)}`));
    return () => {
      cancelled = true;
    };
  }, [body, base]);

  useEffect(() => {
    player.onChange = () => {
      setTime(player.time);
      const now = player.playing;
      setPlaying(now);
      if (!now) onPoseSet();
    };
    return () => {
      player.onChange = null;
    };
  }, [player, onPoseSet]);

  // Body evaluations per second while playing: what the user sees of the clip's frame rate.
  useEffect(() => {
    if (!playing) return;
    let count = 0;
    const counted = () => {
      count++;
    };
    body.addEventListener('evaluated', counted);
    const started = performance.now();
    const timer = setInterval(() => {
      setRate((count * 1000) / (performance.now() - started));
    }, 1000);
    return () => {
      body.removeEventListener('evaluated', counted);
      clearInterval(timer);
    };
  }, [body, playing]);

  const clipFor = async (id: string): Promise<MotionClip> => {
    const cached = clips.current.get(id);
    if (cached) return cached;
    const entry = manifest?.clips.find((c) => c.id === id);
    if (!manifest || !entry) throw new Error(`no clip ${id}`);
    const bytes = await (await fetchOk(new URL(entry.file, base))).arrayBuffer();
    const clip = MotionClip.fromBytes(manifest, entry, bytes);
    clips.current.set(id, clip);
    return clip;
  };

  const load = async (id: string): Promise<MotionClip | null> => {
    try {
      const clip = await clipFor(id);
      if (player.current !== clip) player.load(clip);
      setError(null);
      return clip;
    } catch (e) {
      setError(`Clip ${id} could not be played: ${message(e)}`);
      return null;
    }
  };

  const current = player.current;
  const picked = manifest?.clips.find((c) => c.id === clipId);
  const duration = current?.duration ?? (picked && manifest ? (picked.frames - 1) / manifest.fps : 0);
  return (
    <div className="pose-motion">
      {error && (
        <p className="pose-error" role="alert">
          {error}
        </p>
      )}
      {manifest && (
        <>
          <div className="pose-row">
            <select
              aria-label="clip"
              value={clipId}
              onChange={(e) => {
                setClipId(e.target.value);
                player.pause();
                load(e.target.value);
              }}
            >
              {manifest.clips.map((c) => (
                <option key={c.id} value={c.id}>
                  {c.title} ({c.id})
                </option>
              ))}
            </select>
            <button
              type="button"
              onClick={async () => {
                if (player.playing) {
                  player.pause();
                  setPlaying(false);
                  onPoseSet();
                  return;
                }
                if (await load(clipId)) {
                  player.play();
                  setPlaying(player.playing);
                }
              }}
            >
              {playing ? 'Pause' : 'Play'}
            </button>
          </div>
          <input
            className="pose-timeline"
            type="range"
            aria-label="clip time"
            min={0}
            max={duration}
            step={current ? 1 / current.fps : 1}
            value={Math.min(time, duration)}
            disabled={!current}
            onChange={(e) => {
              player.seek(Number(e.target.value));
              onPoseSet();
            }}
          />
          <div className="pose-row">
            <span className="pose-time" data-testid="clip-time">
              {time.toFixed(2)} / {duration.toFixed(2)} s
            </span>
            <label>
              speed{' '}
              <select
                aria-label="playback speed"
                value={speed}
                onChange={(e) => {
                  player.speed = Number(e.target.value);
                  setSpeed(player.speed);
                }}
              >
                {SPEEDS.map((s) => (
                  <option key={s} value={s}>
                    {s}×
                  </option>
                ))}
              </select>
            </label>
            <label>
              <input
                type="checkbox"
                checked={loop}
                onChange={(e) => {
                  player.loop = e.target.checked;
                  setLoop(player.loop);
                }}
              />{' '}
              loop
            </label>
            <label>
              <input
                type="checkbox"
                checked={inPlace}
                onChange={(e) => {
                  player.inPlace = e.target.checked;
                  setInPlace(player.inPlace);
                  player.seek(player.time);
                }}
              />{' '}
              in place
            </label>
          </div>
          {playing && rate !== null && (
            <p className="pose-note" data-testid="clip-rate">
              {rate.toFixed(0)} poses/s evaluated (clip {current?.fps ?? 0} fps)
            </p>
          )}
        </>
      )}
    </div>
  );
}
