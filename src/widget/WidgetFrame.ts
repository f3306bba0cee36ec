import { widgetStyles } from './widgetStyles';

/**
 * What a widget's shadow root holds: the canvas it draws on (replaceable, since a canvas whose WebGL
 * context was given back cannot have another), a poster image until the first frame, and a status line
 * that says what is happening or, as an alert, what went wrong.
 */
export class WidgetFrame {
  /** The canvas the view draws on now. */
  canvas: HTMLCanvasElement;
  private readonly still: HTMLCanvasElement;
  private readonly poster: HTMLImageElement;
  private readonly status: HTMLDivElement;

  /** Fills `root` with the canvas, the poster and the status line. */
  constructor(root: ShadowRoot) {
    root.adoptedStyleSheets = [widgetStyles()];
    this.canvas = WidgetFrame.createCanvas();
    // A 2D canvas: it costs no WebGL context, which is what a still stands in for.
    this.still = document.createElement('canvas');
    this.still.setAttribute('part', 'still');
    this.still.hidden = true;
    this.poster = document.createElement('img');
    this.poster.setAttribute('part', 'poster');
    this.poster.alt = '';
    this.status = document.createElement('div');
    this.status.setAttribute('part', 'status');
    this.status.setAttribute('role', 'status');
    root.append(this.canvas, this.still, this.poster, this.status);
  }

  /** Puts a fresh canvas in the old one's place (after a WebGL context was given back). */
  replaceCanvas(): void {
    const fresh = WidgetFrame.createCanvas();
    this.canvas.replaceWith(fresh);
    this.canvas = fresh;
  }

  /**
   * Keeps the canvas's picture as a still over it (call right after drawing, in the same task: a WebGL
   * canvas keeps its picture only until then).
   */
  showStill(): void {
    this.still.width = this.canvas.width;
    this.still.height = this.canvas.height;
    this.still.getContext('2d')?.drawImage(this.canvas, 0, 0);
    this.still.hidden = false;
  }

  /** Hides the still (a live view draws again). */
  hideStill(): void {
    this.still.hidden = true;
  }

  /** Whether a still stands in for the live view. */
  get showingStill(): boolean {
    return !this.still.hidden;
  }

  /** Shows `url` as the poster (none where `null`), unless the body is already drawn. */
  showPoster(url: string | null, drawn: boolean): void {
    this.poster.hidden = !url || drawn;
    if (url) this.poster.src = new URL(url, document.baseURI).href;
  }

  /** Hides the poster (the first frame is drawn). */
  hidePoster(): void {
    this.poster.hidden = true;
  }

  /** Shows `text` in the status line (hidden where empty), as an alert where `failed`. */
  say(text: string, failed: boolean): void {
    this.status.textContent = text;
    this.status.hidden = text === '';
    this.status.setAttribute('role', failed ? 'alert' : 'status');
  }

  /**
   * The picture shown now as an image: the still where one is shown, else the canvas's (draw first, in
   * the same task: WebGPU keeps it only till then).
   */
  toBlob(type: string, quality?: number): Promise<Blob> {
    const source = this.showingStill ? this.still : this.canvas;
    return new Promise((resolve, reject) =>
      source.toBlob((b) => (b ? resolve(b) : reject(new Error('atlas-body: the canvas gave no image'))), type, quality),
    );
  }

  private static createCanvas(): HTMLCanvasElement {
    const canvas = document.createElement('canvas');
    canvas.setAttribute('part', 'canvas');
    return canvas;
  }
}
