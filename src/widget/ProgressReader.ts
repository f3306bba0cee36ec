import { describeFetchFailure } from '../model/fetchFailure';
import type { ModelFileReader } from '../model/loadModel';

/**
 * A model file reader (`loadModel`'s `read`) that streams each response and reports the bytes read so far
 * of the whole model to its followers. The total comes from `model.json`'s `files` sizes once that is
 * in (the ONNX graphs left out, which widgets do not fetch), so the fraction is right from the first
 * file on.
 */
export class ProgressReader {
  private loaded = 0;
  private total = 0;
  private finished = false;
  private readonly followers = new Set<(loaded: number, total: number) => void>();

  /**
   * Reports progress to `follower` from now on (and at once, where some has been made), until
   * {@link ProgressReader.finish}; after it, once.
   */
  follow(follower: (loaded: number, total: number) => void): void {
    if (this.total > 0) follower(Math.min(this.loaded, this.total), this.total);
    if (!this.finished) this.followers.add(follower);
  }

  /**
   * Forgets every follower: the load is over. Each holds its widget, which would otherwise stay in
   * memory for the page's life after its removal.
   */
  finish(): void {
    this.finished = true;
    this.followers.clear();
  }

  /** Reads `url` with `fetch`, counting its bytes as they arrive. */
  readonly read: ModelFileReader = async (url) => {
    const response = await fetch(url).catch((error) => {
      throw describeFetchFailure(url, error);
    });
    if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`.trim());
    const bytes = await this.collect(response);
    if (url.pathname.endsWith('.json')) this.readTotal(bytes);
    return bytes;
  };

  private async collect(response: Response): Promise<ArrayBuffer> {
    if (!response.body) return response.arrayBuffer();
    const reader = response.body.getReader();
    const chunks: Uint8Array[] = [];
    let length = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      chunks.push(value);
      length += value.length;
      this.loaded += value.length;
      this.report();
    }
    const out = new Uint8Array(length);
    let at = 0;
    for (const c of chunks) {
      out.set(c, at);
      at += c.length;
    }
    return out.buffer;
  }

  private readTotal(json: ArrayBuffer): void {
    try {
      const files = (JSON.parse(new TextDecoder().decode(json)) as { files?: Record<string, { bytes?: unknown }> })
        .files;
      let total = json.byteLength;
      for (const [name, f] of Object.entries(files ?? {})) {
        if (name.endsWith('.safetensors') && typeof f?.bytes === 'number') total += f.bytes;
      }
      this.total = total;
      this.report();
    } catch {
      // The loader reports a broken model.json with the field named; progress just stays unknown.
    }
  }

  private report(): void {
    if (this.total === 0) return;
    for (const f of this.followers) f(Math.min(this.loaded, this.total), this.total);
  }
}
