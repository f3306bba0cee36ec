import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import {
  Box3,
  CircleGeometry,
  Color,
  DirectionalLight,
  DirectRenderPipeline,
  HemisphereLight,
  Mesh,
  MeshStandardNodeMaterial,
  type Object3D,
  PerspectiveCamera,
  Scene,
  Vector3,
  WebGPURenderer,
} from 'three/webgpu';

/**
 * A three.js scene drawn by `WebGPURenderer` on a device the app already holds, so compute passes
 * and drawing share buffers; or, where WebGPU is missing, by the same renderer's WebGL 2 backend
 * (bodies are then evaluated on the CPU). One per canvas.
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
  private readonly controls: OrbitControls;
  /** Draws on WebGPU with the colour-space conversion in the material shaders; `null` on WebGL. */
  private readonly pipeline: DirectRenderPipeline | null;
  private readonly floor: Mesh;
  private readonly resizeObserver: ResizeObserver | null;

  private constructor(renderer: WebGPURenderer, canvas: HTMLCanvasElement, device: GPUDevice | null) {
    this.renderer = renderer;
    this.device = device;
    // three.js's default path renders into a half-float target and converts it to the canvas in a
    // full-screen pass each frame; converting in the material shaders instead, as WebGLRenderer does,
    // spares that pass (nothing here samples the framebuffer). On the WebGL backend that path would
    // lose MSAA, so it keeps the default.
    this.pipeline = device ? new DirectRenderPipeline(renderer) : null;
    this.scene.background = new Color(0x1d2026);
    this.scene.add(new HemisphereLight(0xf4f0ea, 0x3a3430, 1.4));
    const key = new DirectionalLight(0xffffff, 2.2);
    key.position.set(1.5, 3, 2.5);
    this.scene.add(key);
    const rim = new DirectionalLight(0x9fb7ff, 0.8);
    rim.position.set(-2, 1.5, -2);
    this.scene.add(rim);
    // A floor disc at y = 0 gives scale and shows which way is down.
    const floor = new Mesh(
      new CircleGeometry(1.2, 64),
      new MeshStandardNodeMaterial({ color: 0x3a4150, roughness: 0.9 }),
    );
    floor.rotation.x = -Math.PI / 2;
    floor.name = 'floor';
    this.floor = floor;
    this.scene.add(floor);
    this.camera.position.set(0, 1.0, 3.2);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 0.9, 0);
    this.controls.update();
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
   * Points the camera at a box (or an object's bounding box) from the front (+Z) and puts the floor
   * under it.
   */
  frameObject(object: Object3D | Box3): void {
    const box = object instanceof Box3 ? object : new Box3().setFromObject(object);
    if (box.isEmpty()) return;
    this.floor.position.y = box.min.y;
    const center = box.getCenter(new Vector3());
    const size = box.getSize(new Vector3());
    const distance = (Math.max(size.y, size.x) * 0.5) / Math.tan((this.camera.fov * Math.PI) / 360) + size.z;
    this.camera.position.set(center.x, center.y, center.z + distance * 1.15);
    this.controls.target.copy(center);
    this.controls.update();
  }

  /**
   * Looks from `position` at `target` (metres, world) with a vertical field of view of `fovYDegrees`
   * (the orbit controls then turn about `target`); the photo fitter's camera, for one.
   */
  viewFrom(position: Vector3, target: Vector3, fovYDegrees: number): void {
    this.camera.fov = fovYDegrees;
    this.camera.updateProjectionMatrix();
    this.camera.position.copy(position);
    this.controls.target.copy(target);
    this.controls.update();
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
  }

  /** Starts redrawing every animation frame. */
  start(): void {
    this.renderer.setAnimationLoop(() => this.draw());
  }

  /** Draws one frame now and waits until the GPU has finished it. */
  async renderFrame(): Promise<void> {
    this.draw();
    if (this.device) await this.device.queue.onSubmittedWorkDone();
  }

  /** Draws the scene once, on the WebGPU backend without three.js's output pass. */
  draw(): void {
    if (this.pipeline) this.pipeline.render(this.scene, this.camera);
    else this.renderer.render(this.scene, this.camera);
  }

  /** Stops drawing and frees the renderer. */
  dispose(): void {
    this.renderer.setAnimationLoop(null);
    this.resizeObserver?.disconnect();
    this.controls.dispose();
    this.pipeline?.dispose();
    this.renderer.dispose();
  }
}
