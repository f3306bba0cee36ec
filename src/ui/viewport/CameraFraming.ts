import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Box3, type PerspectiveCamera, Vector3 } from 'three/webgpu';
import { clampAboveFloor, ease, fitsView, floorPolarLimit, framingGoal, needsReframe } from './framing';

/** How long a reframe glides, ms. */
const GLIDE_MS = 450;
/** No reframe starts sooner than this after the user last moved the camera, ms (damping included). */
const HANDS_OFF_MS = 600;

/** A camera placement: where it is and what it looks at, metres, world. */
interface Placement {
  position: Vector3;
  target: Vector3;
}

/**
 * The viewer's orbit camera: OrbitControls with damping, kept above the floor (target at or above it,
 * the camera at least `CAMERA_MIN_HEIGHT` over it), and kept on the body. The placement the user (or
 * {@link CameraFraming.frame}) last chose is the anchor: when a change of the body takes it out of
 * the frame or changes its size a lot, the camera glides to frame it (the direction it looks from
 * stays); when the body fits the anchor's view again (a reset, an undo), it glides back there. Never
 * while the user drags, or just after; a drag makes the camera where it ends the new anchor.
 */
export class CameraFraming {
  /** The orbit controls on the canvas. */
  readonly controls: OrbitControls;
  private readonly camera: PerspectiveCamera;
  private readonly onChange: () => void;
  private dragging = false;
  private held = false;
  private lastUserMove = Number.NEGATIVE_INFINITY;
  private gliding: { from: Placement; to: Placement; start: number } | null = null;
  /** The user's placement and the body's height then; `glidedAway` while a glide left it. */
  private anchor: Placement & { height: number } = { position: new Vector3(), target: new Vector3(), height: 0 };
  private glidedAway = false;
  /** A drag or wheel ended: the camera, once its damping has settled, is the user's anchor. */
  private userMoved = false;
  /** The body's height when it was last framed (by the anchor or a glide). */
  private framedHeight = 0;
  private readonly seen = new Box3();
  /** A placement from a share link holds: no reframe until the user's next input on the page. */
  private pinned = false;
  /** Whether the user (a drag, a wheel) or a link placed the camera, rather than {@link CameraFraming.frame}. */
  private chosen = false;
  private readonly page: Document;
  private readonly onUserMoved: () => void;
  private readonly unpin = () => this.release();

  /**
   * @param camera the camera the controls move
   * @param canvas the element that takes the pointer
   * @param onChange called after every camera move (a drag, damping, a glide): draw then
   * @param onUserMoved called when a camera move of the user's ends (the pointer let go, a wheel step) and
   * again when its damping has come to rest
   */
  constructor(
    camera: PerspectiveCamera,
    canvas: HTMLElement,
    onChange: () => void,
    onUserMoved: () => void = () => {},
  ) {
    this.camera = camera;
    this.onChange = onChange;
    this.onUserMoved = onUserMoved;
    this.page = canvas.ownerDocument;
    this.controls = new OrbitControls(camera, canvas);
    this.controls.enableDamping = true;
    this.controls.addEventListener('start', () => {
      this.dragging = true;
      this.gliding = null;
      this.release();
    });
    this.controls.addEventListener('end', () => {
      this.dragging = false;
      this.lastUserMove = performance.now();
      this.userMoved = true;
      this.chosen = true;
      this.onUserMoved();
    });
    this.controls.addEventListener('change', () => this.changed());
  }

  /**
   * Holds the camera still while something else takes the pointer (a joint drag): the orbit controls
   * ignore it and no reframe starts, as during a drag of the camera; on release the body's new bounds
   * are taken as seen after the same pause as after a camera drag.
   */
  holdStill(hold: boolean): void {
    this.controls.enabled = !hold;
    this.held = hold;
    if (!hold) this.lastUserMove = performance.now();
  }

  /** The orbit's target, metres, world. */
  get target(): Vector3 {
    return this.controls.target;
  }

  /** Whether a reframe is gliding now (the viewer keeps drawing meanwhile). */
  get isGliding(): boolean {
    return this.gliding !== null;
  }

  /** Whether the user or {@link CameraFraming.pin} placed the camera (not the automatic framing). */
  get isChosen(): boolean {
    return this.chosen;
  }

  /**
   * Looks from `position` at `target` and stays there, whatever the body does (a share link's camera:
   * the link's body arrives frames later and must not reframe it), until the user's next pointer or
   * key press on the page, after which the camera follows the body again from there.
   */
  pin(position: Vector3, target: Vector3): void {
    this.lookFrom(position, target);
    this.pinned = true;
    this.chosen = true;
    this.page.addEventListener('pointerdown', this.unpin, true);
    this.page.addEventListener('keydown', this.unpin, true);
  }

  /** Frames `box` at once, from the front (+Z); that placement becomes the anchor. */
  frame(box: Box3): void {
    if (box.isEmpty()) return;
    this.release();
    this.chosen = false;
    const goal = framingGoal(box, this.camera.fov, this.camera.aspect);
    this.seen.copy(box);
    this.place(goal.target.clone().add(new Vector3(0, 0, goal.distance)), goal.target, box.max.y - box.min.y);
  }

  /** Looks from `position` at `target` (the orbit then turns about `target`); that becomes the anchor. */
  lookFrom(position: Vector3, target: Vector3): void {
    this.place(position, target, this.seen.isEmpty() ? 0 : this.seen.max.y - this.seen.min.y);
  }

  /**
   * One drawn frame: given the bodies' world box, starts a glide where a change of the body calls
   * for one (away to frame it, or back to the anchor), and moves the camera along a glide or the
   * orbit's damping.
   * @param box the bodies' bounds, world, or an empty box
   * @param now `performance.now()`
   * @returns whether the camera is still moving (draw another frame)
   */
  step(box: Box3, now: number): boolean {
    if (!box.isEmpty() && !box.equals(this.seen)) {
      const handsOff = !this.dragging && !this.held && now - this.lastUserMove > HANDS_OFF_MS;
      if (this.framedHeight === 0) this.framedHeight = box.max.y - box.min.y;
      if (this.anchor.height === 0) this.anchor.height = box.max.y - box.min.y;
      if (this.pinned) {
        // The pinned view is the anchor for the body as it is now.
        this.anchor.height = box.max.y - box.min.y;
        this.framedHeight = this.anchor.height;
      } else if (handsOff) this.reframe(box, now);
      this.seen.copy(box);
    }
    if (this.gliding) {
      const { from, to, start } = this.gliding;
      const t = ease((now - start) / GLIDE_MS);
      this.controls.target.lerpVectors(from.target, to.target, t);
      this.camera.position.lerpVectors(from.position, to.position, t);
      if (t >= 1) this.gliding = null;
      this.update();
      return true;
    }
    // The damping's tail: each update moves the camera less, until it stops ('change' stops too).
    const moving = this.update();
    if (!moving && this.userMoved && !this.dragging) {
      this.userMoved = false;
      this.setAnchor(this.seen.isEmpty() ? 0 : this.seen.max.y - this.seen.min.y);
      this.onUserMoved();
    }
    return moving;
  }

  /** Glides back to the anchor where the body fits its view again, else away where it must. */
  private reframe(box: Box3, now: number): void {
    const from = { position: this.camera.position.clone(), target: this.controls.target.clone() };
    if (this.glidedAway && fitsView(box, this.anchor.height, this.viewFrom(this.anchor))) {
      this.glideTo({ position: this.anchor.position.clone(), target: this.anchor.target.clone() }, now);
      this.glidedAway = false;
      this.framedHeight = this.anchor.height;
      return;
    }
    if (!needsReframe(this.seen, box, this.framedHeight, this.camera)) return;
    const goal = framingGoal(box, this.camera.fov, this.camera.aspect);
    const direction = from.position.clone().sub(from.target).normalize();
    const position = goal.target.clone().addScaledVector(direction, goal.distance);
    this.glideTo({ position, target: goal.target }, now);
    this.glidedAway = true;
    this.framedHeight = box.max.y - box.min.y;
  }

  /**
   * Glides to `to`. A glide under way keeps its start and its clock and only changes where it ends,
   * so that a slider dragged on (a new goal every frame) does not restart it each frame.
   */
  private glideTo(to: Placement, now: number): void {
    const from = this.gliding?.from ?? {
      position: this.camera.position.clone(),
      target: this.controls.target.clone(),
    };
    this.gliding = { from, to, start: this.gliding?.start ?? now };
  }

  /** A camera like the viewer's at `placement`, its matrices current. */
  private viewFrom(placement: Placement): PerspectiveCamera {
    const camera = this.camera.clone();
    camera.position.copy(placement.position);
    camera.lookAt(placement.target);
    camera.updateMatrixWorld();
    return camera;
  }

  /** Puts the camera at `position` looking at `target`, as the new anchor. */
  private place(position: Vector3, target: Vector3, height: number): void {
    this.stopDamping();
    this.gliding = null;
    this.camera.position.copy(position);
    this.controls.target.copy(target);
    this.update();
    this.setAnchor(height);
  }

  private setAnchor(height: number): void {
    this.anchor = { position: this.camera.position.clone(), target: this.controls.target.clone(), height };
    this.glidedAway = false;
    this.framedHeight = height;
  }

  /** Frees the controls' and the page's listeners. */
  dispose(): void {
    this.release();
    this.controls.dispose();
  }

  /** Ends a {@link CameraFraming.pin}. */
  private release(): void {
    this.pinned = false;
    this.page.removeEventListener('pointerdown', this.unpin, true);
    this.page.removeEventListener('keydown', this.unpin, true);
  }

  /** Ends the damping's tail of an earlier drag, so that it does not turn a camera just placed. */
  private stopDamping(): void {
    // Without damping, one update spends what is left of the drag's motion and zeroes it.
    this.controls.enableDamping = false;
    this.controls.update();
    this.controls.enableDamping = true;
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
