import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Box3, type PerspectiveCamera, Vector3 } from 'three/webgpu';
import { clampAboveFloor, ease, type FramingGoal, floorPolarLimit, framingGoal, needsReframe } from './framing';

/** How long a reframe glides, ms. */
const GLIDE_MS = 450;
/** No reframe starts sooner than this after the user last moved the camera, ms (damping included). */
const HANDS_OFF_MS = 600;

/**
 * The viewer's orbit camera: OrbitControls with damping, kept above the floor (target at or above it,
 * the camera at least `CAMERA_MIN_HEIGHT` over it), and kept on the body: when a change of the
 * body takes it out of the frame or changes its size a lot, the target and distance glide to frame it
 * again (the direction the user looks from stays). Never while the user drags, or just after.
 */
export class CameraFraming {
  /** The orbit controls on the canvas. */
  readonly controls: OrbitControls;
  private readonly camera: PerspectiveCamera;
  private readonly onChange: () => void;
  private dragging = false;
  private lastUserMove = Number.NEGATIVE_INFINITY;
  private gliding: { from: FramingGoal; to: FramingGoal; start: number } | null = null;
  private framedHeight = 0;
  private readonly seen = new Box3();

  /**
   * @param camera the camera the controls move
   * @param canvas the element that takes the pointer
   * @param onChange called after every camera move (a drag, damping, a glide): draw then
   */
  constructor(camera: PerspectiveCamera, canvas: HTMLElement, onChange: () => void) {
    this.camera = camera;
    this.onChange = onChange;
    this.controls = new OrbitControls(camera, canvas);
    this.controls.enableDamping = true;
    this.controls.addEventListener('start', () => {
      this.dragging = true;
      this.gliding = null;
    });
    this.controls.addEventListener('end', () => {
      this.dragging = false;
      this.lastUserMove = performance.now();
    });
    this.controls.addEventListener('change', () => this.changed());
  }

  /** The orbit's target, metres, world. */
  get target(): Vector3 {
    return this.controls.target;
  }

  /** Whether a reframe is gliding now (the viewer keeps drawing meanwhile). */
  get isGliding(): boolean {
    return this.gliding !== null;
  }

  /** Frames `box` at once, from the front (+Z). */
  frame(box: Box3): void {
    if (box.isEmpty()) return;
    const goal = framingGoal(box, this.camera.fov, this.camera.aspect);
    this.gliding = null;
    this.framedHeight = box.max.y - box.min.y;
    this.seen.copy(box);
    this.controls.target.copy(goal.target);
    this.camera.position.copy(goal.target).add(new Vector3(0, 0, goal.distance));
    this.update();
  }

  /** Looks from `position` at `target` (the orbit then turns about `target`). */
  lookFrom(position: Vector3, target: Vector3): void {
    this.gliding = null;
    this.camera.position.copy(position);
    this.controls.target.copy(target);
    this.update();
  }

  /**
   * One drawn frame: given the bodies' world box, starts a glide where a change of the body calls
   * for one (`needsReframe`), and moves the camera along a glide or the orbit's damping.
   * @param box the bodies' bounds, world, or an empty box
   * @param now `performance.now()`
   * @returns whether the camera is still moving (draw another frame)
   */
  step(box: Box3, now: number): boolean {
    if (!box.isEmpty() && !box.equals(this.seen)) {
      const handsOff = !this.dragging && now - this.lastUserMove > HANDS_OFF_MS;
      if (handsOff && this.framedHeight > 0 && needsReframe(this.seen, box, this.framedHeight, this.camera)) {
        this.gliding = {
          from: {
            target: this.controls.target.clone(),
            distance: this.camera.position.distanceTo(this.controls.target),
          },
          to: framingGoal(box, this.camera.fov, this.camera.aspect),
          start: now,
        };
        this.framedHeight = box.max.y - box.min.y;
      }
      if (this.framedHeight === 0) this.framedHeight = box.max.y - box.min.y;
      this.seen.copy(box);
    }
    if (this.gliding) {
      const { from, to, start } = this.gliding;
      const t = ease((now - start) / GLIDE_MS);
      const direction = this.camera.position.clone().sub(this.controls.target).normalize();
      this.controls.target.lerpVectors(from.target, to.target, t);
      const distance = from.distance + (to.distance - from.distance) * t;
      this.camera.position.copy(this.controls.target).addScaledVector(direction, distance);
      if (t >= 1) this.gliding = null;
      this.update();
      return true;
    }
    // The damping's tail: each update moves the camera less, until it stops ('change' stops too).
    return this.update();
  }

  /** Frees the controls' listeners. */
  dispose(): void {
    this.controls.dispose();
  }

  private update(): boolean {
    return this.controls.update();
  }

  private changed(): void {
    // A drag, a wheel step or the damping after them: the user's move, which no glide may fight.
    if (!this.gliding) this.lastUserMove = performance.now();
    const c = this.controls;
    if (clampAboveFloor(this.camera.position, c.target)) this.camera.lookAt(c.target);
    // Where the next drag stops, so that the clamp above rarely has to push back.
    c.maxPolarAngle = floorPolarLimit(c.target.y, this.camera.position.distanceTo(c.target));
    this.onChange();
  }
}
