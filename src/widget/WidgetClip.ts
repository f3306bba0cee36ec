import { type ClipManifest, parseClipManifest } from '../model/poses/clipManifest';
import { MotionClip } from '../model/poses/MotionClip';
import type { Body } from '../scene/Body';
import { ClipPlayer } from '../scene/ClipPlayer';
import { assetUrl } from './assets';

let manifest: Promise<unknown> | null = null;

async function fetchOk(url: URL): Promise<Response> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status}`);
  return response;
}

/**
 * A widget's `clip` attribute: one of the shipped CMU clips (docs/pose.md), fetched by id from the clips
 * folder beside the model (its manifest once a page), played in a loop, in place.
 * @param id the clip's id, e.g. `02_01`
 * @returns a player, paused at the clip's start (the widget plays it while it is in view)
 * @throws Error naming the clips where `id` is none of them, or what failed to load
 */
export async function loadWidgetClip(body: Body, id: string): Promise<ClipPlayer> {
  manifest ??= fetchOk(assetUrl('clips/manifest.json')).then((r) => r.json());
  manifest.catch(() => {
    manifest = null;
  });
  const parsed: ClipManifest = parseClipManifest(await manifest, body.params.names.joint);
  const entry = parsed.clips.find((c) => c.id === id);
  if (!entry) throw new Error(`clip "${id}" is not one of ${parsed.clips.map((c) => c.id).join(', ')}`);
  const bytes = await (await fetchOk(assetUrl(`clips/${entry.file}`))).arrayBuffer();
  const player = new ClipPlayer(body.params);
  player.loop = true;
  player.inPlace = true;
  player.load(MotionClip.fromBytes(parsed, entry, bytes));
  return player;
}
