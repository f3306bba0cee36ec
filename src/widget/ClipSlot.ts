import type { Body } from '../scene/Body';
import type { ClipPlayer } from '../scene/ClipPlayer';
import { loadWidgetClip } from './WidgetClip';

/** A widget's `clip` attribute: the one shipped clip it plays (docs/pose.md), looped while in view. */
export class ClipSlot {
  private player: ClipPlayer | null = null;
  private generation = 0;

  /**
   * Plays clip `id` on `body` (stops the one playing; none where `id` is `null` or there is no body).
   * @param playing whether to start it now (the widget is in view) or leave it paused
   * @param fail told what went wrong (an unknown id names the shipped ones)
   */
  async show(id: string | null, body: Body | null, playing: boolean, fail: (text: string, e: unknown) => void) {
    this.dispose();
    const generation = this.generation;
    if (!id || !body) return;
    try {
      const player = await loadWidgetClip(body, id);
      // Replaced or stopped while it loaded.
      if (generation !== this.generation) return player.dispose();
      this.player = player;
      if (playing) player.play();
    } catch (error) {
      fail(`clip: ${error instanceof Error ? error.message : String(error)}`, error);
    }
  }

  /** Resumes the clip (the widget came into view). */
  play(): void {
    this.player?.play();
  }

  /** Pauses it (the widget left the view). */
  pause(): void {
    this.player?.pause();
  }

  /** Stops and frees the clip, and any still loading. */
  dispose(): void {
    this.generation++;
    this.player?.dispose();
    this.player = null;
  }
}
