import { type Matrix4, type PerspectiveCamera, Quaternion, Vector3 } from 'three/webgpu';
import type { JointLimits } from '../../model/poses/jointRotations';
import type { Body } from '../../scene/Body';
import {
  type AimStart,
  aimAngles,
  boneEnds,
  clampAngles,
  type EulerAngles,
  jointRotation,
  twistAngles,
} from '../pose/jointAim';
import { nearestJoint, pointOnViewPlane, projectJoints, type ScreenSize } from './screenJoints';

/** A press this near a joint's dot (CSS px) picks it. */
export const PICK_RADIUS_PX = 10;
/**
 * The pointer moves a point on the bone at least this far from the joint on the screen (CSS px; at most
 * {@link MAX_LEVER} bone lengths out), so that a short bone (the elbow's, to the forearm's twist joint
 * halfway down) does not swing a whole bend for a few pixels.
 */
export const LEVER_PX = 80;
/** The farthest along its bone the dragged point lies, in bone lengths (a bone seen end-on stays usable). */
export const MAX_LEVER = 4;
/** The joint marker's radius on the screen, CSS px. */
export const MARKER_PX = 7;
/** A Shift-drag twists the joint about its bone by this much per pixel to the right, radians (180° per 300 px). */
export const TWIST_RADIANS_PER_PX = Math.PI / 300;

/** What the dragger asks of the viewer it works in. */
export interface JointDraggerHooks {
  /** The bodies in the scene. */
  bodies(): readonly Body[];
  /** Turns the orbit controls (and the camera's reframing) off for a joint drag, on again after it. */
  holdCamera(hold: boolean): void;
  /** Asks for a frame (the joint marker moved). */
  invalidate(): void;
}

/** A joint drag under way. */
interface Drag {
  body: Body;
  joint: number;
  pointerId: number;
  /** Shift at the press: twist about the bone instead of aiming it. */
  twist: boolean;
  start: AimStart;
  /** The joint's position at the press, body-local. */
  origin: Vector3;
  /** The point on the bone the pointer moves ({@link LEVER_PX}) at the press, world, and where it was drawn, CSS px. */
  endWorld: Vector3;
  endScreen: { x: number; y: number };
  /** The pointer at the press, CSS px. */
  press: { x: number; y: number };
  /** The body's world matrix's inverse at the press: the drag maps through the body as it was. */
  toLocal: Matrix4;
  limits: JointLimits | null;
}

/**
 * Poses a body by dragging its joints in the viewport, while its skeleton overlay is shown. Hovering a
 * joint's dot marks it; pressing on it and dragging turns that joint so that its bone (towards its
 * children's mean position) follows the pointer: a point on the bone (its end, or farther out along
 * it where the bone is short on the screen, {@link LEVER_PX}) moves with the pointer across the plane
 * through that point that faces the camera. With Shift held at the press, dragging right or left twists
 * the joint about its bone instead. The angles go through `body.params.setJointRotation`, nearest to
 * the joint's previous ones, clamped to the joint's limits as the pose sliders are; only that joint
 * changes (no left/right linking, as with the sliders). The orbit controls do not move during a joint
 * drag; a press away from every joint orbits as before. The document's `pointerup` at the end is the
 * undo history's gesture end, so one drag is one undo step.
 *
 * Picking projects the CPU joint positions the overlay already has: no GPU readback.
 */
export class JointDragger {
  private hovered: { body: Body; joint: number } | null = null;
  private drag: Drag | null = null;
  private readonly detach: () => void;

  /**
   * @param canvas the viewer's canvas (its listeners run before the orbit controls')
   * @param camera the viewer's camera
   * @param hooks what the dragger needs of the viewer
   */
  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly camera: PerspectiveCamera,
    private readonly hooks: JointDraggerHooks,
  ) {
    const down = (e: PointerEvent) => this.pressed(e);
    const move = (e: PointerEvent) => this.moved(e);
    const up = (e: PointerEvent) => this.released(e);
    const leave = () => {
      if (!this.drag) this.setHover(null);
    };
    // Capture: before the orbit controls' own pointerdown on the same canvas.
    canvas.addEventListener('pointerdown', down, { capture: true });
    canvas.addEventListener('pointermove', move);
    canvas.addEventListener('pointerup', up);
    canvas.addEventListener('pointercancel', up);
    canvas.addEventListener('pointerleave', leave);
    this.detach = () => {
      canvas.removeEventListener('pointerdown', down, { capture: true });
      canvas.removeEventListener('pointermove', move);
      canvas.removeEventListener('pointerup', up);
      canvas.removeEventListener('pointercancel', up);
      canvas.removeEventListener('pointerleave', leave);
    };
  }

  /** The joint being dragged and its body, or `null`. */
  get dragging(): { body: Body; joint: number } | null {
    return this.drag ? { body: this.drag.body, joint: this.drag.joint } : null;
  }

  /**
   * Where joint `joint` of `body` is drawn now, CSS px from the canvas's top-left corner; `null` where
   * it is behind the camera. For tests and tools that drag a joint.
   */
  screenPosition(body: Body, joint: number): { x: number; y: number } | null {
    body.updateMatrixWorld();
    this.camera.updateMatrixWorld();
    const p = projectJoints(
      body.jointPositions.subarray(joint * 3, joint * 3 + 3),
      body.matrixWorld,
      this.camera,
      this.size(),
    );
    return Number.isNaN(p[0]) ? null : { x: p[0], y: p[1] };
  }

  /** Ends a drag under way and stops listening. */
  dispose(): void {
    if (this.drag) this.finish();
    this.detach();
  }

  /** Metres that {@link MARKER_PX} pixels span at joint `joint`'s distance from the camera. */
  private markerRadius(body: Body, joint: number): number {
    const at = new Vector3().fromArray(body.jointPositions, joint * 3).applyMatrix4(body.matrixWorld);
    const distance = at.distanceTo(new Vector3().setFromMatrixPosition(this.camera.matrixWorld));
    const metresPerPixel = (2 * distance * Math.tan((this.camera.fov * Math.PI) / 360)) / this.size().height;
    return MARKER_PX * metresPerPixel;
  }

  private size(): ScreenSize {
    return { width: Math.max(1, this.canvas.clientWidth), height: Math.max(1, this.canvas.clientHeight) };
  }

  private local(e: PointerEvent): { x: number; y: number } {
    const rect = this.canvas.getBoundingClientRect();
    return { x: e.clientX - rect.left, y: e.clientY - rect.top };
  }

  /** The joint under `(x, y)` of a body whose skeleton is shown, or `null`. */
  private pick(x: number, y: number): { body: Body; joint: number } | null {
    this.camera.updateMatrixWorld();
    let best: { body: Body; joint: number; distance: number } | null = null;
    for (const body of this.hooks.bodies()) {
      if (!body.visible || !body.skeleton.visible || body.skeleton.highlighting) continue;
      body.updateMatrixWorld();
      const screen = projectJoints(body.jointPositions, body.matrixWorld, this.camera, this.size());
      const ends = boneEnds(body.skeleton.parents, body.jointPositions);
      const joint = nearestJoint(screen, x, y, PICK_RADIUS_PX, (j) => aimable(ends, body.jointPositions, j));
      if (joint < 0) continue;
      const distance = Math.hypot(screen[joint * 2] - x, screen[joint * 2 + 1] - y);
      if (!best || distance < best.distance) best = { body, joint, distance };
    }
    return best && { body: best.body, joint: best.joint };
  }

  private setHover(next: { body: Body; joint: number } | null): void {
    const was = this.hovered;
    if (was?.body === next?.body && was?.joint === next?.joint) return;
    if (was && was.body !== next?.body) was.body.skeleton.markJoint(-1);
    if (next) next.body.skeleton.markJoint(next.joint, 'hover', this.markerRadius(next.body, next.joint));
    this.hovered = next;
    this.hooks.invalidate();
  }

  private pressed(e: PointerEvent): void {
    if (this.drag || e.button !== 0) return;
    const at = this.local(e);
    const hit = this.pick(at.x, at.y);
    if (!hit) return;
    // Not the camera's: the orbit controls' listener on this canvas does not see the press.
    e.stopImmediatePropagation();
    e.preventDefault();
    const { body, joint } = hit;
    const joints = body.jointPositions;
    const ends = boneEnds(body.skeleton.parents, joints);
    const parent = body.skeleton.parents[joint];
    const origin = new Vector3().fromArray(joints, joint * 3);
    const end = new Vector3(ends[joint * 3], ends[joint * 3 + 1], ends[joint * 3 + 2]);
    body.updateMatrixWorld();
    const seen = projectJoints([...origin.toArray(), ...end.toArray()], body.matrixWorld, this.camera, this.size());
    const along = Math.hypot(seen[2] - seen[0], seen[3] - seen[1]);
    const lever = along > 0 ? Math.min(MAX_LEVER, Math.max(1, LEVER_PX / along)) : MAX_LEVER;
    const handle = origin.clone().lerp(end, lever);
    const endWorld = handle.clone().applyMatrix4(body.matrixWorld);
    const endScreen = projectJoints(handle.toArray(), body.matrixWorld, this.camera, this.size());
    const angles = clampAngles(body.params.rotations.subarray(joint * 3, joint * 3 + 3), joint, jointLimits(body));
    this.drag = {
      body,
      joint,
      pointerId: e.pointerId,
      twist: e.shiftKey,
      start: {
        parentRotation: parent >= 0 ? jointRotation(body.worldTransforms, parent) : new Quaternion(),
        angles,
        bone: end.clone().sub(origin),
      },
      origin,
      endWorld,
      endScreen: { x: endScreen[0], y: endScreen[1] },
      press: at,
      toLocal: body.matrixWorld.clone().invert(),
      limits: jointLimits(body),
    };
    this.canvas.setPointerCapture?.(e.pointerId);
    this.hooks.holdCamera(true);
    this.hovered = hit;
    body.skeleton.markJoint(joint, 'drag', this.markerRadius(body, joint));
    body.dispatchEvent({ type: 'jointDrag', joint, active: true });
    this.hooks.invalidate();
  }

  private moved(e: PointerEvent): void {
    const drag = this.drag;
    const at = this.local(e);
    if (!drag) {
      // A press elsewhere is the camera's drag: no hover marks meanwhile.
      if (e.buttons === 0) this.setHover(this.pick(at.x, at.y));
      return;
    }
    if (e.pointerId !== drag.pointerId) return;
    const angles = this.anglesAt(drag, at);
    // None where the pointer's ray misses the plane or the joint lies behind the camera: the pose stays.
    if (!angles?.every(Number.isFinite)) return;
    const set = clampAngles(angles, drag.joint, drag.limits);
    const now = drag.body.params.rotations.subarray(drag.joint * 3, drag.joint * 3 + 3);
    if (set.every((v, k) => Math.fround(v) === now[k])) return;
    drag.body.params.setJointRotation(drag.joint, set);
  }

  /** The joint's angles with the pointer at `at` (before clamping), or `null` where there are none. */
  private anglesAt(drag: Drag, at: { x: number; y: number }): EulerAngles | null {
    if (drag.twist) return twistAngles(drag.start, (at.x - drag.press.x) * TWIST_RADIANS_PER_PX);
    const x = drag.endScreen.x + at.x - drag.press.x;
    const y = drag.endScreen.y + at.y - drag.press.y;
    const target = pointOnViewPlane(this.camera, this.size(), x, y, drag.endWorld);
    if (!target) return null;
    return aimAngles(drag.start, target.applyMatrix4(drag.toLocal).sub(drag.origin));
  }

  private released(e: PointerEvent): void {
    if (!this.drag || e.pointerId !== this.drag.pointerId) return;
    this.finish();
  }

  private finish(): void {
    const drag = this.drag;
    if (!drag) return;
    this.drag = null;
    if (this.canvas.hasPointerCapture?.(drag.pointerId)) this.canvas.releasePointerCapture(drag.pointerId);
    this.hooks.holdCamera(false);
    drag.body.skeleton.markJoint(drag.joint, 'hover', this.markerRadius(drag.body, drag.joint));
    drag.body.dispatchEvent({ type: 'jointDrag', joint: drag.joint, active: false });
    this.hooks.invalidate();
  }
}

/** Whether joint `j` has a bone to aim: children whose mean lies at least 1 mm from it. */
function aimable(ends: Float64Array, joints: ArrayLike<number>, j: number): boolean {
  const d = Math.hypot(
    ends[j * 3] - joints[j * 3],
    ends[j * 3 + 1] - joints[j * 3 + 1],
    ends[j * 3 + 2] - joints[j * 3 + 2],
  );
  return d >= 1e-3;
}

/** The body's joint limits (the model's `learned.jointLimits`), or `null` where the model has none. */
function jointLimits(body: Body): JointLimits | null {
  const limits = body.model.meta.learned.jointLimits;
  return limits ? { lower: body.model.f32(limits.lower), upper: body.model.f32(limits.upper) } : null;
}
