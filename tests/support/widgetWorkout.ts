/**
 * Drives `<atlas-body>` widgets on the current page for the widget memory test
 * (tests/browser/memory_widget.test.ts) and the `widget` bench suite (bench/widgetPage.ts): mounts and
 * removes widgets, updates them until drawn, times frames, and reads what the page's shared device
 * holds (a {@link BufferLedger} on it) and the wasm module's memory.
 */
import type { BodyParams } from '../../src/model/BodyParameters';
import { type AtlasBodyElement, defineAtlasBody } from '../../src/widget/index';
import { WidgetRuntime } from '../../src/widget/WidgetRuntime';
import { BufferLedger } from './bufferLedger';

/** What the page's widgets hold on the device and in wasm at one moment. */
export interface WidgetResources {
  /** Live GPU buffers created since the ledger started. */
  buffers: number;
  /** Their bytes. */
  bufferBytes: number;
  /** Live GPU textures (the canvas targets' colour and depth targets, materials' maps). */
  textures: number;
  /** Their bytes (every mip and sample). */
  textureBytes: number;
  /** The wasm module's linear memory, bytes. */
  wasmBytes: number;
}

const frame = () => new Promise<void>((resolve) => requestAnimationFrame(() => resolve()));

/** A page's widgets under measurement. */
export class WidgetWorkout {
  private constructor(
    private readonly device: GPUDevice,
    private readonly ledger: BufferLedger,
  ) {}

  /**
   * Starts the page's shared device and renderer (as the first widget would) and counts from then on.
   * @throws Error where the browser has no WebGPU (the figures are the shared device's)
   */
  static async start(): Promise<WidgetWorkout> {
    defineAtlasBody();
    const gpu = await WidgetRuntime.shared().gpu();
    if (!gpu) throw new Error('widgetWorkout: no WebGPU device (the figures are of the shared device)');
    return new WidgetWorkout(gpu.device, new BufferLedger(gpu.device));
  }

  /** Live buffers, textures and wasm memory now, after the device has finished its work. */
  async snapshot(): Promise<WidgetResources> {
    await this.device.queue.onSubmittedWorkDone();
    const kinematics = await WidgetRuntime.shared().kinematics();
    return {
      buffers: this.ledger.count,
      bufferBytes: this.ledger.bytes,
      textures: this.ledger.textureCount,
      textureBytes: this.ledger.textureBytes,
      wasmBytes: kinematics.memoryBytes,
    };
  }

  /**
   * Adds `n` widgets (eager, `width`×`height` CSS px each, in a wrapping row) and waits for each `load`.
   * @returns the widgets, in page order
   */
  async mount(n: number, width = 160, height = 200): Promise<AtlasBodyElement[]> {
    const made: AtlasBodyElement[] = [];
    const loads: Promise<unknown>[] = [];
    for (let i = 0; i < n; i++) {
      const el = document.createElement('atlas-body') as AtlasBodyElement;
      el.setAttribute('loading', 'eager');
      el.style.cssText = `display: inline-block; width: ${width}px; height: ${height}px`;
      loads.push(
        new Promise((resolve, reject) => {
          el.addEventListener('load', resolve, { once: true });
          el.addEventListener('error', (e) =>
            reject(new Error((e as unknown as CustomEvent<{ message: string }>).detail.message)),
          );
        }),
      );
      document.body.append(el);
      made.push(el);
    }
    await Promise.all(loads);
    return made;
  }

  /** Removes `widgets` from the page (each frees its body and canvas target) and waits for the device. */
  async unmount(widgets: AtlasBodyElement[]): Promise<void> {
    for (const el of widgets) el.remove();
    await frame();
    await this.device.queue.onSubmittedWorkDone();
  }

  /**
   * Update number `i` of `el`, alternately through `setParameters` and the `params` attribute (surface,
   * skeleton, expression and pose in turn), and waits until it is drawn.
   * @param value the number to set, e.g. from a seeded random source in [0, 1)
   */
  async update(el: AtlasBodyElement, i: number, value: number): Promise<void> {
    const drawn = el.framesDrawn;
    const k = i % 4;
    const p: BodyParams =
      k === 0
        ? { surface: [value * 2 - 1] }
        : k === 1
          ? { skeleton: { coefficients: [value - 0.5] } }
          : k === 2
            ? { expression: [value] }
            : { pose: { translation: [0, 0, value * 0.1] } };
    if (i % 2) el.setAttribute('params', JSON.stringify(p));
    else el.setParameters(p);
    while (el.framesDrawn === drawn) await frame();
  }

  /**
   * Milliseconds from a change of `changed` (an expression value) to the end of the frame that shows it:
   * each widget changed has drawn and the device's queue is idle.
   */
  async timeChange(changed: AtlasBodyElement[], value: number): Promise<number> {
    await this.device.queue.onSubmittedWorkDone();
    const drawn = changed.map((el) => el.framesDrawn);
    const started = performance.now();
    for (const el of changed) el.setParameters({ expression: [value] });
    while (changed.some((el, i) => el.framesDrawn === drawn[i])) await frame();
    await this.device.queue.onSubmittedWorkDone();
    return performance.now() - started;
  }

  /** Stops counting. */
  stop(): void {
    this.ledger.stop();
  }
}
