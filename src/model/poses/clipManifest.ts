import { PoseError } from './jointRotations';

/** One clip of `public/clips/manifest.json` (written by `python -m tools.clips`, docs/pose.md). */
export interface ClipEntry {
  /** CMU clip id, e.g. `02_01`. */
  id: string;
  /** What the picker says, e.g. `Walk`. */
  title: string;
  /** The database's description of the motion. */
  action: string;
  /** File beside the manifest, `<id>.bin`. */
  file: string;
  /** F frames at the manifest's `fps`. */
  frames: number;
  /** `[C,2]` the channels shipped, `[joint, axis]` (axis 0 = x, 1 = y, 2 = z), in file column order. */
  channels: [number, number][];
  /** Size of the file, bytes: F·(C+3)·2. */
  bytes: number;
  /** Largest |decoded − retargeted| angle, degrees (the quantisation error). */
  maxAngleErrorDegrees: number;
  /** Where the motion comes from. */
  source: string;
}

/** `public/clips/manifest.json`: the clips and how their int16 codes scale. */
export interface ClipManifest {
  /** Frames per second of every clip. */
  fps: number;
  /** Radians per angle code. */
  angleStep: number;
  /** Metres per translation code. */
  translationStep: number;
  /** `[J]` the joint names the clips were retargeted to, in the model's order. */
  joints: string[];
  /** The clips. */
  clips: ClipEntry[];
}

type Json = Record<string, unknown>;

const fail = (field: string, problem: string): never => {
  throw new PoseError(`clips/manifest.json: ${field} ${problem}`);
};

function positive(field: string, v: unknown): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || v <= 0)
    fail(field, `must be a positive number, got ${JSON.stringify(v)}`);
  return v as number;
}

function text(field: string, v: unknown): string {
  if (typeof v !== 'string' || v === '') fail(field, `must be a non-empty string, got ${JSON.stringify(v)}`);
  return v as string;
}

/**
 * Checks a parsed clip manifest against the model's joints.
 * @param raw the parsed JSON
 * @param jointNames `[J]` the model's joint names: the clips must have been made for the same joints
 * @throws PoseError naming the field and what is wrong with it
 */
export function parseClipManifest(raw: unknown, jointNames: readonly string[]): ClipManifest {
  if (raw === null || typeof raw !== 'object' || Array.isArray(raw)) fail('(file)', 'must be a JSON object');
  const m = raw as Json;
  if (m.format !== 'atlas-web-clips') fail('format', `must be "atlas-web-clips", got ${JSON.stringify(m.format)}`);
  if (m.version !== 1) fail('version', `${JSON.stringify(m.version)} is not a version this viewer reads (1)`);
  const joints = m.joints;
  if (!Array.isArray(joints) || joints.length !== jointNames.length || joints.some((n, j) => n !== jointNames[j])) {
    fail('joints', `are not this model's ${jointNames.length} joints: the clips were retargeted to another skeleton`);
  }
  if (!Array.isArray(m.clips)) fail('clips', 'must be an array');
  const clips = (m.clips as unknown[]).map((c, i): ClipEntry => {
    const where = `clips[${i}]`;
    if (c === null || typeof c !== 'object') fail(where, 'must be an object');
    const e = c as Json;
    const frames = positive(`${where}.frames`, e.frames);
    if (!Number.isInteger(frames)) fail(`${where}.frames`, `must be an integer, got ${frames}`);
    if (!Array.isArray(e.channels)) fail(`${where}.channels`, 'must be an array of [joint, axis]');
    const channels = (e.channels as unknown[]).map((ch, k): [number, number] => {
      const ok =
        Array.isArray(ch) &&
        ch.length === 2 &&
        Number.isInteger(ch[0]) &&
        ch[0] >= 0 &&
        ch[0] < jointNames.length &&
        (ch[1] === 0 || ch[1] === 1 || ch[1] === 2);
      if (!ok)
        fail(`${where}.channels[${k}]`, `must be [joint < ${jointNames.length}, axis 0–2], got ${JSON.stringify(ch)}`);
      const pair = ch as number[];
      return [pair[0], pair[1]];
    });
    return {
      id: text(`${where}.id`, e.id),
      title: text(`${where}.title`, e.title),
      action: typeof e.action === 'string' ? e.action : '',
      file: text(`${where}.file`, e.file),
      frames,
      channels,
      bytes: positive(`${where}.bytes`, e.bytes),
      maxAngleErrorDegrees: typeof e.maxAngleErrorDegrees === 'number' ? e.maxAngleErrorDegrees : Number.NaN,
      source: typeof e.source === 'string' ? e.source : '',
    };
  });
  return {
    fps: positive('fps', m.fps),
    angleStep: positive('angleStep', m.angleStep),
    translationStep: positive('translationStep', m.translationStep),
    joints: joints as string[],
    clips,
  };
}
