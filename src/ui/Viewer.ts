import {
  Box3,
  CircleGeometry,
  Color,
  DirectRenderPipeline,
  type Material,
  Mesh,
  MeshStandardNodeMaterial,
  type Object3D,
  PerspectiveCamera,
  Scene,
  Vector3,
  WebGPURenderer,
} from 'three/webgpu';
import type { CameraView } from '../model/stateCodec';
import { Body } from '../scene/Body';
import { createStudioLights } from '../scene/studioLights';
import { CameraFraming } from './viewport/CameraFraming';
import { JointDragger } from './viewport/JointDragger';

/** What the viewer has drawn since it was made: for the fps readout, the benchmarks and the tests. */
export interface ViewerStats {
  /** Frames drawn. */
  frames: number;
  /** CPU time spent in those frames' draws (bodies' updates and three.js's render calls), ms. */
  drawMs: number;
  /** `performance.now()` at the end of the last frame drawn; 0 before the first. */
  lastFrameAt: number;
  /** CPU time of the last frame's draw, ms. */
  lastDrawMs: number;
}

/**
 * A three.js scene drawn by `WebGPURenderer` on a device the app already holds, so compute passes
 * and drawing share buffers; or, where WebGPU is missing, by the same renderer's WebGL 2 backend
 * (bodies are then evaluated on the CPU). One per canvas.
 *
 * It draws on demand: a frame when the camera moves (a drag, the orbit's damping, a reframe glide),
 * when the canvas is resized, when a {@link Body} in the scene changes (its `changed` event: its
 * parameters, level, overlay, an asynchronous result), when an object is added or removed, and on
 * {@link Viewer.invalidate}; an idle page draws nothing. Bodies that stand on the floor are placed
 * before each draw, and the camera follows a body that leaves the frame ({@link CameraFraming}).
 */
export class Viewer {
  /** The renderer, bound to the app's device. */
  readonly renderer: WebGPURenderer;
  /** The device both the renderer and the app's compute passes use; `null` on the WebGL backend. */
  readonly device: GPUDevice | null;
  /** The scene bodies are added to. */
  readonly scene = new Scene();
  /** Perspective camera, metres. */
  readonly camera = new PerspectiveCamera(35, 1, 0.01, 100);
  /** What has been drawn so far. */
  readonly stats: ViewerStats = { frames: 0, drawMs: 0, lastFrameAt: 0, lastDrawMs: 0 };
  /** Poses a body by dragging its joints while its skeleton overlay is shown (docs/pose.md). */
  readonly jointDragger: JointDragger;
  private readonly framing: CameraFraming;
  /** Draws on WebGPU with the colour-space conversion in the material shaders; `null` on WebGL. */
  private readonly pipeline: DirectRenderPipeline | null;
  private readonly resizeObserver: ResizeObserver | null;
  private running = false;
  private frameRequested = 0;
  private wireframe = false;
  private readonly frameListeners = new Set<(stats: ViewerStats) => void>();
  private readonly invalidateNow = () => this.invalidate();
  private readonly cameraListeners = new Set<() => void>();

  private constructor(renderer: WebGPURenderer, canvas: HTMLCanvasElement, device: GPUDevice | null) {
    this.renderer = renderer;
    this.device = device;
    // three.js's default path renders into a half-float target and converts it to the canvas in a
    // full-screen pass each frame; converting in the material shaders instead, as WebGLRenderer does,
    // spares that pass (nothing here samples the framebuffer). On the WebGL backend that path would
    // lose MSAA, so it keeps the default.
    this.pipeline = device ? new DirectRenderPipeline(renderer) : null;
    this.scene.background = new Color(0x1d2026);
    this.scene.add(...createStudioLights());
    // A floor disc at y = 0 gives scale and shows which way is down.
    const floor = new Mesh(
      new CircleGeometry(1.2, 64),
      new MeshStandardNodeMaterial({ color: 0x3a4150, roughness: 0.9 }),
    );
    floor.rotation.x = -Math.PI / 2;
    floor.name = 'floor';
    this.scene.add(floor);
    this.framing = new CameraFraming(this.camera, canvas, this.invalidateNow, () => {
      for (const listener of this.cameraListeners) listener();
    });
    this.framing.lookFrom(new Vector3(0, 1.0, 3.2), new Vector3(0, 0.9, 0));
    this.jointDragger = new JointDragger(canvas, this.camera, {
      bodies: () => this.scene.children.filter((c): c is Body => c instanceof Body),
      holdCamera: (hold) => this.framing.holdStill(hold),
      invalidate: this.invalidateNow,
    });
    this.scene.addEventListener('childadded', ({ child }) => {
      if (child instanceof Body) child.addEventListener('changed', this.invalidateNow);
      if (this.wireframe) setWireframe(child, true);
      this.invalidate();
    });
    this.scene.addEventListener('childremoved', ({ child }) => {
      if (child instanceof Body) child.removeEventListener('changed', this.invalidateNow);
      this.invalidate();
    });
    this.resizeObserver = typeof ResizeObserver === 'undefined' ? null : new ResizeObserver(() => this.resize());
    this.resizeObserver?.observe(canvas);
    this.resize();
  }

  /**
   * Creates a viewer on `canvas`, drawing with `device`.
   * @param canvas the canvas to draw into; its CSS size sets the drawing size
   * @param device the app's WebGPU device, or `null` to draw with WebGL 2
   * @throws Error where the renderer cannot start (no WebGL 2 either)
   */
  static async create(canvas: HTMLCanvasElement, device: GPUDevice | null): Promise<Viewer> {
    const renderer = device
      ? new WebGPURenderer({ canvas, device, antialias: true })
      : new WebGPURenderer({ canvas, antialias: true, forceWebGL: true });
    await renderer.init();
    return new Viewer(renderer, canvas, device);
  }

  /** `webgpu`, or `webgl` where WebGPU is missing. */
  get backend(): 'webgpu' | 'webgl' {
    return this.device ? 'webgpu' : 'webgl';
  }

  /**
   * Points the camera at a box (world; or an object's bounding box) from the front (+Z). The floor
   * stays at y = 0, where bodies that stand on it ({@link Body.setStandsOnFloor}) are placed.
   */
  frameObject(object: Object3D | Box3): void {
    const box = object instanceof Box3 ? object : new Box3().setFromObject(object);
    this.framing.frame(box);
  }

  /** Frames every body in the scene again, from the front. */
  frameBodies(): void {
    this.placeBodies();
    this.framing.frame(this.bodiesBox());
  }

  /** Whether the body's triangles are drawn as lines (every body in the scene, the floor excepted). */
  get wireframeShown(): boolean {
    return this.wireframe;
  }

  /** Draws the bodies as wireframes, or solid again. */
  setWireframe(on: boolean): void {
    this.wireframe = on;
    for (const child of this.scene.children) setWireframe(child, on);
    this.invalidate();
  }

  /**
   * Asks for a frame: drawn at the next animation frame (once, however many ask), while the viewer
   * runs. For anything that changes the picture behind the viewer's back: a clip's playback, a fit.
   */
  invalidate(): void {
    if (!this.running || this.frameRequested) return;
    this.frameRequested = requestAnimationFrame((now) => this.tick(now));
  }

  /**
   * Calls `listener` after every frame drawn, with the totals so far.
   * @returns a function that removes it
   */
  onFrame(listener: (stats: ViewerStats) => void): () => void {
    this.frameListeners.add(listener);
    return () => this.frameListeners.delete(listener);
  }

  /**
   * Looks from `position` at `target` (metres, world) with a vertical field of view of `fovYDegrees`
   * (the orbit controls then turn about `target`); the photo fitter's camera, for one.
   */
  viewFrom(position: Vector3, target: Vector3, fovYDegrees: number): void {
    this.camera.fov = fovYDegrees;
    this.camera.updateProjectionMatrix();
    this.framing.lookFrom(position, target);
  }

  /** The camera's placement, or `null` while it is where the automatic framing put it (a share link leaves that out). */
  cameraView(): CameraView | null {
    if (!this.framing.isChosen) return null;
    const [p, t] = [this.camera.position, this.framing.target];
    return { position: [p.x, p.y, p.z], target: [t.x, t.y, t.z] };
  }

  /** Puts the camera at `view` and keeps it there until the user's next input ({@link CameraFraming.pin}). */
  setCameraView(view: CameraView): void {
    this.framing.pin(new Vector3(...view.position), new Vector3(...view.target));
    this.invalidate();
  }

  /** Calls `listener` when a camera move of the user's ends and when it has come to rest; returns the unsubscribe. */
  onCameraMoved(listener: () => void): () => void {
    this.cameraListeners.add(listener);
    return () => this.cameraListeners.delete(listener);
  }

  /** Matches the drawing buffer to the canvas's CSS size. */
  resize(): void {
    const canvas = this.renderer.domElement;
    const width = Math.max(1, canvas.clientWidth);
    const height = Math.max(1, canvas.clientHeight);
    this.renderer.setPixelRatio(globalThis.devicePixelRatio ?? 1);
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.invalidate();
  }

  /** Starts drawing on demand (see the class's doc), with a first frame now. */
  start(): void {
    this.running = true;
    this.invalidate();
  }

  /** Draws one frame now and waits until the GPU has finished it. */
  async renderFrame(): Promise<void> {
    this.draw();
    if (this.device) await this.device.queue.onSubmittedWorkDone();
  }

  /**
   * Draws the scene once, on the WebGPU backend without three.js's output pass: the bodies evaluate
   * their changes and stand on the floor first, so that the frame places them where they now are.
   */
  draw(): void {
    const started = performance.now();
    this.placeBodies();
    if (this.pipeline) this.pipeline.render(this.scene, this.camera);
    else this.renderer.render(this.scene, this.camera);
    const ended = performance.now();
    this.stats.frames++;
    this.stats.drawMs += ended - started;
    this.stats.lastFrameAt = ended;
    this.stats.lastDrawMs = ended - started;
    for (const listener of this.frameListeners) listener(this.stats);
  }

  /** Stops drawing and frees the renderer. */
  dispose(): void {
    this.running = false;
    if (this.frameRequested) cancelAnimationFrame(this.frameRequested);
    this.resizeObserver?.disconnect();
    this.jointDragger.dispose();
    this.framing.dispose();
    this.pipeline?.dispose();
    this.renderer.dispose();
  }

  private tick(now: number): void {
    this.frameRequested = 0;
    this.placeBodies();
    // The camera first (a glide towards the bodies' new bounds, the damping), then the frame.
    const moving = this.framing.step(this.bodiesBox(), now);
    this.draw();
    if (moving) this.invalidate();
  }

  /** Evaluates the bodies' changes (which places those that stand on the floor). */
  private placeBodies(): void {
    for (const child of this.scene.children) if (child instanceof Body) child.update();
  }

  /** The union of the bodies' bounds, world (empty without bodies). */
  private bodiesBox(): Box3 {
    const box = new Box3();
    for (const child of this.scene.children) {
      if (!(child instanceof Body) || !child.visible) continue;
      child.updateMatrixWorld();
      box.union(child.boundingBox.clone().applyMatrix4(child.matrixWorld));
    }
    return box;
  }
}

/** Sets `wireframe` on the materials of every mesh under `object` but the floor. */
function setWireframe(object: Object3D, on: boolean): void {
  object.traverse((o) => {
    if (!(o instanceof Mesh) || o.name === 'floor') return;
    const materials: Material[] = Array.isArray(o.material) ? o.material : [o.material];
    for (const m of materials) {
      if (!('wireframe' in m) || m.wireframe === on) continue;
      m.wireframe = on;
      m.needsUpdate = true;
    }
  });
}
