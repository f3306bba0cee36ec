import type { SkinnedExportOptions } from '../export/BodyExporter';
import type { BodyParams, ParameterNames } from '../model/BodyParameters';
import { assetUrl } from './assets';
import { ClipSlot } from './ClipSlot';
import { parseParamsAttribute, presetPose } from './paramsAttribute';
import { applyViewAttributes, OBSERVED_ATTRIBUTES, readLevel } from './viewAttributes';
import type { WebglSlotHolder } from './WebglSlots';
import { WidgetFrame } from './WidgetFrame';
import { WidgetRuntime } from './WidgetRuntime';
import { WidgetView } from './WidgetView';
import type { AtlasBodyErrorDetail, AtlasBodyProgress } from './widgetEvents';

export type { AtlasBodyErrorDetail, AtlasBodyProgress } from './widgetEvents';

/** The bundled default model, relative to the widget's asset base (`assets.ts`). */
export const DEFAULT_SRC = 'models/default/model.json';

const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

/**
 * `<atlas-body>`: a body viewer any page can host with one tag. Attributes: `src` (model.json URL,
 * default the bundled model), `params` (parameters as JSON, `BodyParameters.setParams` form), `pose` (a
 * preset's id, e.g. `t-pose`), `clip` (a shipped motion clip's id, e.g. `02_01`, played in a loop), `level`
 * (`base`, `high`, `ultra`), `controls` (orbit with the pointer), `auto-rotate`, `camera-orbit`
 * (`"θ φ r"`, e.g. `"30deg 75deg 2.5m"`), `loading` (`lazy`, the default: nothing is allocated until the
 * element nears the viewport; or `eager`), `poster` (an image shown until the first frame), `background`
 * (a CSS colour; transparent by default). Events: `progress`, `load`, `error`, `change`. Every widget on
 * a page shares one GPU device, renderer, wasm instance and copy of each model ({@link WidgetRuntime});
 * each draws only when something changed.
 */
export class AtlasBodyElement extends HTMLElement {
  /** Attributes whose changes the element follows. */
  static readonly observedAttributes = OBSERVED_ATTRIBUTES;

  private readonly frame: WidgetFrame;
  private view: WidgetView | null = null;
  private starting: Promise<void> | null = null;
  private pending: BodyParams | null = null;
  private readonly poses: (() => BodyParams)[] = [];
  private visible = false;
  private animationFrame = 0;
  private readonly clip = new ClipSlot();
  private readonly failer = (text: string, error: unknown) => this.fail(text, error);
  private stopParams: (() => void) | null = null;
  private intersection: IntersectionObserver | null = null;
  private inViewObserver: IntersectionObserver | null = null;
  private inView = false;
  private resize: ResizeObserver | null = null;
  private stopDeviceWatch: (() => void) | null = null;
  private loadedOnce = false;
  private frames = 0;
  private lastUse = 0;
  // On WebGL, the page's least recently used widget gives its context to one that needs it.
  private readonly slotHolder: WebglSlotHolder = {
    lastUsed: () => this.lastUse,
    yieldSlot: () => this.yieldWebglSlot(),
  };

  constructor() {
    super();
    this.frame = new WidgetFrame(this.attachShadow({ mode: 'open' }));
    // A still (no context left for it) comes back to life when the user reaches for it.
    for (const type of ['pointerdown', 'wheel', 'keydown'] as const)
      this.addEventListener(type, () => this.use(), { passive: true });
  }

  /** Whether the body is loaded and drawn (after the `load` event). */
  get loaded(): boolean {
    return this.view !== null;
  }

  /** Frames this widget has drawn (it draws only when something changed: diagnostics, tests). */
  get framesDrawn(): number {
    return this.frames;
  }

  /** Every parameter's name per group, in the order `getParameters` lists them; `null` before the load. */
  get parameterNames(): ParameterNames | null {
    return this.view?.body.params.names ?? null;
  }

  /** `webgpu` or `webgl` once loaded, else `null`. */
  get backend(): 'webgpu' | 'webgl' | null {
    return this.view?.backend ?? null;
  }

  /** What the page's widgets share and hold now (one renderer, one wasm instance, models by URL). */
  static runtimeStats(): ReturnType<WidgetRuntime['stats']> {
    return WidgetRuntime.shared().stats();
  }

  /** Destroys the page's shared GPU device as a driver reset would (diagnostics, tests): every widget recovers. */
  static loseSharedDevice(): Promise<void> {
    return WidgetRuntime.shared().loseDevice();
  }

  /** @internal custom element callback */
  connectedCallback(): void {
    this.updatePoster();
    if (this.getAttribute('loading') === 'eager') this.visible = true;
    this.intersection = new IntersectionObserver(
      (entries) => {
        this.visible = entries.some((e) => e.isIntersecting);
        if (this.visible) {
          this.start();
          this.clip.play();
        } else {
          this.clip.pause();
        }
        this.scheduleDraw();
      },
      { rootMargin: '200px' },
    );
    this.intersection.observe(this);
    // A WebGL context is scarce (about 16 a page): a widget out of view gives its slot to one in view.
    this.inViewObserver = new IntersectionObserver((entries) => {
      this.inView = entries.some((e) => e.isIntersecting);
      if (!this.inView && this.view?.backend === 'webgl') this.teardown();
      else if (this.inView && this.visible) this.start();
    });
    this.inViewObserver.observe(this);
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(this);
    this.stopDeviceWatch = WidgetRuntime.shared().onDeviceReplaced(() => this.rebuild());
    if (this.visible) this.start();
  }

  /** @internal custom element callback: frees the body and this widget's renderer target; keeps the parameters. */
  disconnectedCallback(): void {
    this.intersection?.disconnect();
    this.inViewObserver?.disconnect();
    this.resize?.disconnect();
    this.stopDeviceWatch?.();
    cancelAnimationFrame(this.animationFrame);
    this.animationFrame = 0;
    this.teardown();
  }

  /** @internal custom element callback */
  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (old === value) return;
    switch (name) {
      case 'src':
        if (this.view || this.starting) this.rebuild();
        return;
      case 'params':
        if (value !== null) this.applyParams(() => parseParamsAttribute(value));
        return;
      case 'pose':
        if (value !== null)
          this.applyParams(() => presetPose(value, this.view?.body.params.names.joint ?? null), true, true);
        return;
      case 'clip':
        void this.clip.show(value, this.view?.body ?? null, this.visible, this.failer);
        return;
      case 'poster':
        this.updatePoster();
        return;
      case 'loading':
        if (value === 'eager' && this.isConnected) {
          this.visible = true;
          this.start();
        }
        return;
      default:
        this.applyView();
    }
  }

  /**
   * Sets the body's parameters (`BodyParameters.setParams` form: groups omitted keep their values) and
   * fires `change`.
   * @throws ParameterError naming the parameter, where one is unknown, not finite or past its hard limit
   *   (nothing changes); before the body has loaded, the parameters wait and such an error fires `error`
   */
  setParameters(p: BodyParams): void {
    if (this.view) {
      this.view.body.params.setParams(p);
      this.changed();
    } else {
      this.pending = { ...(this.pending ?? {}), ...p };
      this.use();
    }
  }

  /** The body's parameters (`BodyParameters.getParams` form), or those waiting for it to load. */
  getParameters(): BodyParams {
    return this.view ? this.view.body.params.getParams() : structuredClone(this.pending ?? {});
  }

  /**
   * The current frame as an image.
   * @param type an image MIME type the browser encodes (`image/png` by default)
   * @throws Error before the body has loaded
   */
  async toBlob(type = 'image/png', quality?: number): Promise<Blob> {
    // A still (its WebGL context given to another widget) gives the frame it keeps.
    if (!this.view && this.frame.showingStill) return this.frame.toBlob(type, quality);
    if (!this.view) throw new Error('atlas-body: toBlob before the body has loaded (wait for the load event)');
    // Drawn and read in one task: a WebGPU canvas keeps its picture only until the task ends.
    this.draw(this.view);
    return this.frame.toBlob(type, quality);
  }

  /**
   * The body as it is now as a binary glTF (skinned, named joints, the 52 expressions as morph targets;
   * docs/export.md), evaluated once on the CPU.
   * @param options level, pose, 4 or 8 influences (default: the zero pose, 8 influences, base)
   * @throws Error before the body has loaded
   */
  async exportGLB(options: SkinnedExportOptions = {}): Promise<Blob> {
    const view = this.view;
    const why = this.frame.showingStill ? 'of a still: click it or set its parameters first' : 'before the load event';
    if (!view) throw new Error(`atlas-body: exportGLB ${why}`);
    return view.exportGlb(await WidgetRuntime.shared().kinematics(), options);
  }

  private start(): Promise<void> {
    this.starting ??= this.build().finally(() => {
      this.starting = null;
    });
    return this.starting;
  }

  private async build(): Promise<void> {
    if (this.view) return;
    const runtime = WidgetRuntime.shared();
    const src = this.getAttribute('src');
    const url = src ? new URL(src, document.baseURI) : assetUrl(DEFAULT_SRC);
    if (!this.frame.showingStill) this.say('Loading the body…', false);
    try {
      const shared = await runtime.model(url, (loaded, total) => {
        this.dispatchEvent(new CustomEvent<AtlasBodyProgress>('progress', { detail: { loaded, total } }));
        if (!this.view && !this.loadedOnce)
          this.say(`Loading the body… ${(loaded / 1e6).toFixed(1)} of ${(total / 1e6).toFixed(1)} MB`, false);
      });
      if (runtime.stats().renderers === 0 && runtime.webglSlotsFull && !this.frame.showingStill)
        this.say('Waiting for a free 3D view on this page…', false);
      const level = readLevel(this, this.failer);
      const view = await WidgetView.create(this.frame.canvas, runtime, url, shared, level, this.slotHolder);
      if (!this.isConnected) {
        view.dispose();
        return;
      }
      this.view = view;
      this.lastUse = performance.now();
      if (view.backend === 'webgl') runtime.announceWebglViewReady();
      view.controls.addEventListener('change', () => this.scheduleDraw());
      // A clip (or any code holding the parameters) changes them between frames: draw then too.
      this.stopParams = view.body.params.onChange(() => this.scheduleDraw());
      // What was set while there was no view, in order: the parameters, then any pose preset chosen.
      const waiting = this.pending;
      this.pending = null;
      if (waiting) this.trySet(waiting);
      for (const read of this.poses.splice(0)) this.applyParams(read, false);
      const clip = this.getAttribute('clip');
      if (clip) void this.clip.show(clip, view.body, this.visible, this.failer);
      this.fit();
      this.applyView();
      this.draw(view);
      this.frame.hidePoster();
      this.frame.hideStill();
      this.say('', false);
      if (!this.loadedOnce) {
        this.loadedOnce = true;
        this.dispatchEvent(new CustomEvent('load'));
      }
      // Scrolled away while it waited for a WebGL slot: the slot goes to a widget in view.
      if (view.backend === 'webgl' && !this.inView) this.teardown();
    } catch (error) {
      this.fail(`The body could not be shown: ${message(error)}`, error);
    }
  }

  private rebuild(): void {
    const params = this.view?.body.params.getParams() ?? this.pending;
    this.teardown();
    this.pending = params;
    if (this.visible && this.isConnected) this.start();
  }

  /** Marks the widget used now (for the WebGL slots' LRU), and brings a still back to life. */
  private use(): void {
    this.lastUse = performance.now();
    if (!this.view && this.loadedOnce && this.visible && this.isConnected) this.start();
  }

  /** On WebGL, gives the context to a widget that needs it and keeps a still of the last frame. */
  private yieldWebglSlot(): boolean {
    if (this.view?.backend !== 'webgl') return false;
    this.teardown();
    this.say('A still (more bodies in view than 3D views): click to turn it', false);
    return true;
  }

  private teardown(): void {
    this.clip.dispose();
    this.stopParams?.();
    this.stopParams = null;
    const view = this.view;
    if (!view) return;
    this.pending = view.body.params.getParams();
    const webgl = view.backend === 'webgl';
    if (webgl) {
      // Drawn and copied in one task: the WebGL canvas keeps its picture only until the task ends.
      view.draw();
      this.frame.showStill();
    }
    view.dispose();
    this.view = null;
    // A canvas whose context was given back cannot have a new one: the next view draws on a fresh one.
    if (webgl) this.frame.replaceCanvas();
  }

  private applyView(): void {
    const view = this.view;
    if (!view) return;
    applyViewAttributes(this, view, this.failer);
    this.scheduleDraw();
  }

  /**
   * Applies parameters read from an attribute (`params`, `pose`). Without a view they wait for it: kept
   * as parameters, or, where `needsModel` (a pose preset needs the model's joint names), read again then.
   */
  private applyParams(read: () => BodyParams, announce = true, needsModel = false): void {
    let p: BodyParams;
    try {
      p = read();
    } catch (error) {
      this.fail(message(error), error);
      return;
    }
    if (!this.view) {
      if (needsModel) this.poses.push(read);
      else this.pending = { ...(this.pending ?? {}), ...p };
      this.use();
      return;
    }
    if (this.trySet(p) && announce) this.changed();
  }

  private trySet(p: BodyParams): boolean {
    try {
      this.view?.body.params.setParams(p);
      return true;
    } catch (error) {
      this.fail(`params: ${message(error)}`, error);
      return false;
    }
  }

  private changed(): void {
    this.lastUse = performance.now();
    this.scheduleDraw();
    this.dispatchEvent(new CustomEvent('change', { detail: { parameters: this.getParameters() } }));
  }

  private fit(): void {
    const r = this.getBoundingClientRect();
    this.view?.resize(r.width, r.height, globalThis.devicePixelRatio ?? 1);
    this.scheduleDraw();
  }

  /** Draws on the next animation frame where something changed, and keeps going while auto-rotating. */
  private scheduleDraw(): void {
    if (this.animationFrame || !this.view || !this.visible) return;
    this.animationFrame = requestAnimationFrame(() => {
      this.animationFrame = 0;
      const view = this.view;
      if (!view || !this.visible) return;
      if (view.controls.autoRotate) view.controls.update();
      if (view.needsDraw()) this.draw(view);
      if (view.controls.autoRotate) this.scheduleDraw();
    });
  }

  private draw(view: WidgetView): void {
    view.draw();
    this.frames++;
  }

  private updatePoster(): void {
    this.frame.showPoster(this.getAttribute('poster'), this.view !== null);
  }

  private say(text: string, failed: boolean): void {
    this.frame.say(text, failed);
  }

  private fail(text: string, error: unknown): void {
    this.say(text, true);
    this.dispatchEvent(new CustomEvent<AtlasBodyErrorDetail>('error', { detail: { message: text, error } }));
  }
}
