import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CanvasTarget, Color, PerspectiveCamera, Scene, Vector3, WebGPURenderer } from 'three/webgpu';
import { BodyExporter, type SkinnedExportOptions } from '../export/BodyExporter';
import type { Kinematics } from '../kinematics/Kinematics';
import type { LevelName } from '../model/lod';
import { Body } from '../scene/Body';
import { createStudioLights } from '../scene/studioLights';
import { type CameraOrbit, orbitPosition } from './cameraOrbit';
import type { WebglSlotHolder } from './WebglSlots';
import type { SharedGpu, SharedModel, WidgetRuntime } from './WidgetRuntime';

/** Where a view draws: the page's shared WebGPU renderer through a canvas target, or its own WebGL one. */
type Output =
  | { kind: 'webgpu'; gpu: SharedGpu; target: CanvasTarget }
  | { kind: 'webgl'; renderer: WebGPURenderer; release: () => void };

/**
 * One widget's scene: a body of a shared model, lights, a camera with orbit controls on the widget's
 * canvas. It draws only when asked ({@link WidgetView.draw}); {@link WidgetView.needsDraw} says whether
 * anything changed since the last frame.
 */
export class WidgetView {
  /** The scene the body stands in. */
  readonly scene = new Scene();
  /** Perspective camera, metres. */
  readonly camera = new PerspectiveCamera(30, 1, 0.01, 100);
  /** Orbit controls on the widget's canvas (enabled by the `controls` attribute). */
  readonly controls: OrbitControls;
  /** The body drawn. */
  readonly body: Body;
  private readonly output: Output;
  private moved = true;
  private drawnRevisions = '';

  private constructor(canvas: HTMLCanvasElement, output: Output, body: Body) {
    this.output = output;
    this.body = body;
    this.scene.add(...createStudioLights(), body);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => {
      this.moved = true;
    });
  }

  /**
   * A view of `shared` on `canvas`: drawn by the shared WebGPU renderer where the page has one, else by a
   * WebGL renderer of its own (one of the runtime's slots, asked for on `holder`'s behalf).
   */
  static async create(
    canvas: HTMLCanvasElement,
    runtime: WidgetRuntime,
    url: URL,
    shared: SharedModel,
    level: LevelName,
    holder: WebglSlotHolder,
  ): Promise<WidgetView> {
    const [gpu, kinematics] = await Promise.all([runtime.gpu(), runtime.kinematics()]);
    const { model, source, materials } = shared;
    if (gpu) {
      const gpuModel = runtime.gpuModel(url, shared, gpu);
      const body = Body.createGpu({ model, gpuModel, renderer: gpu.renderer, kinematics, material: materials, level });
      return new WidgetView(canvas, { kind: 'webgpu', gpu, target: new CanvasTarget(canvas) }, body);
    }
    const release = await runtime.acquireWebglSlot(holder);
    try {
      const renderer = new WebGPURenderer({ canvas, antialias: true, alpha: true, forceWebGL: true });
      await renderer.init();
      const body = Body.createCpu({ model, source, kinematics, material: materials, level });
      return new WidgetView(canvas, { kind: 'webgl', renderer, release }, body);
    } catch (error) {
      release();
      throw error;
    }
  }

  /** `webgpu` or `webgl`. */
  get backend(): 'webgpu' | 'webgl' {
    return this.output.kind;
  }

  /** The device generation this view was built on (0 on WebGL): a newer one means rebuild. */
  get generation(): number {
    return this.output.kind === 'webgpu' ? this.output.gpu.generation : 0;
  }

  /** Sets the background: a CSS colour, or `null` for transparent. */
  setBackground(color: string | null): void {
    this.scene.background = color ? new Color(color) : null;
    this.moved = true;
  }

  /** Puts the camera on `orbit` around the body's centre (the radius framing the body where `null`). */
  setOrbit(orbit: CameraOrbit): void {
    const box = this.body.boundingBox;
    const center = box.getCenter(new Vector3());
    const size = box.getSize(new Vector3());
    const fit = (Math.max(size.y, size.x / this.camera.aspect) * 0.55) / Math.tan((this.camera.fov * Math.PI) / 360);
    const radius = orbit.radius ?? fit + size.z;
    this.camera.position.set(...orbitPosition(orbit, [center.x, center.y, center.z], radius));
    this.controls.target.copy(center);
    this.controls.update();
    this.moved = true;
  }

  /** Matches the drawing size to the canvas's CSS size (pixels) and the device pixel ratio. */
  resize(width: number, height: number, pixelRatio: number): void {
    const w = Math.max(1, Math.round(width));
    const h = Math.max(1, Math.round(height));
    if (this.output.kind === 'webgpu') {
      this.output.target.setPixelRatio(pixelRatio);
      this.output.target.setSize(w, h, false);
    } else {
      this.output.renderer.setPixelRatio(pixelRatio);
      this.output.renderer.setSize(w, h, false);
    }
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.moved = true;
  }

  /** Whether the camera moved or the body's parameters changed since the last {@link WidgetView.draw}. */
  needsDraw(): boolean {
    return this.moved || this.revisionKey() !== this.drawnRevisions;
  }

  /** Draws one frame into the widget's canvas (the body's evaluation first, in three's `onBeforeRender`). */
  draw(): void {
    this.moved = false;
    this.drawnRevisions = this.revisionKey();
    if (this.output.kind === 'webgpu') {
      const { renderer } = this.output.gpu;
      renderer.setCanvasTarget(this.output.target);
      renderer.setClearColor(0x000000, 0);
      renderer.render(this.scene, this.camera);
    } else {
      this.output.renderer.setClearColor(0x000000, 0);
      this.output.renderer.render(this.scene, this.camera);
    }
  }

  /** The body as it is now as a binary glTF (docs/export.md), evaluated once on the CPU. */
  exportGlb(kinematics: Kinematics, options: SkinnedExportOptions): Blob {
    const glb = new BodyExporter(kinematics, this.body.model).toGlb(this.body.params.getParams(), options);
    return new Blob([glb as Uint8Array<ArrayBuffer>], { type: 'model/gltf-binary' });
  }

  /** Frees the body, the controls and this view's renderer or canvas target (not the shared ones). */
  dispose(): void {
    this.controls.dispose();
    this.scene.remove(this.body);
    this.body.dispose();
    if (this.output.kind === 'webgpu') {
      // three frees the target's textures on its dispose event (listened to since setCanvasTarget).
      this.output.target.dispose();
    } else {
      // A page keeps about 16 WebGL contexts and drops the oldest: give this one back now, not at GC.
      const gl = (this.output.renderer.backend as unknown as { gl?: WebGL2RenderingContext }).gl;
      this.output.renderer.dispose();
      gl?.getExtension('WEBGL_lose_context')?.loseContext();
      this.output.release();
    }
  }

  private revisionKey(): string {
    const r = this.body.params.revisions;
    return `${r.surface} ${r.expression} ${r.skeleton} ${r.pose} ${r.translation} ${this.body.level}`;
  }
}
