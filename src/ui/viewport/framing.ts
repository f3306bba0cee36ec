import { type Box3, type PerspectiveCamera, Vector3 } from 'three/webgpu';

/** Room left around a framed body: its box fills 1 / FRAME_MARGIN of the view's height or width. */
export const FRAME_MARGIN = 1.15;
/** A body whose box grew or shrank by more than this factor since it was framed is framed again. */
export const RESIZE_FACTOR = 1.25;
/**
 * How far past the view's edge (in normalised device coordinates, the edge at 1) `Body.boundingBox`
 * may reach before the body counts as out of the frame: the box is generous (the skin's reach at rest
 * around the joints, grown with the scales), so a box just past the edge still has the whole body in
 * view.
 */
export const EDGE_SLACK = 1.08;
/** The lowest the camera goes, metres above the floor (y = 0). */
export const CAMERA_MIN_HEIGHT = 0.05;
/** The lowest the orbit's target goes: the floor. */
export const TARGET_MIN_HEIGHT = 0;

/** Where the orbit looks from, to frame a box: its target and the camera's distance from it. */
export interface FramingGoal {
  /** The orbit's target: the box's centre, metres, world. */
  target: Vector3;
  /** Camera distance from the target, metres. */
  distance: number;
}

/**
 * The distance at which a perspective camera looking at `box`'s centre sees all of it with
 * {@link FRAME_MARGIN} to spare, whatever direction it looks from horizontally: the box's half height
 * against the vertical half-angle and its half horizontal diagonal against the horizontal one, both
 * measured from the nearest the box comes to the camera (half that diagonal in front of the centre).
 * @param fovYDegrees the camera's vertical field of view
 * @param aspect width / height of the view
 */
export function framingDistance(box: Box3, fovYDegrees: number, aspect: number): number {
  const size = box.getSize(new Vector3());
  const tanY = Math.tan((fovYDegrees * Math.PI) / 360);
  const tanX = tanY * aspect;
  // The box's horizontal diagonal: its widest extent seen from any azimuth.
  const across = Math.hypot(size.x, size.z);
  const half = Math.max((size.y / 2) * FRAME_MARGIN * (1 / tanY), (across / 2) * FRAME_MARGIN * (1 / tanX));
  return half + across / 2;
}

/** The target and distance that frame `box` (see {@link framingDistance}). */
export function framingGoal(box: Box3, fovYDegrees: number, aspect: number): FramingGoal {
  return { target: box.getCenter(new Vector3()), distance: framingDistance(box, fovYDegrees, aspect) };
}

/**
 * Whether `box` reaches outside `camera`'s view by more than {@link EDGE_SLACK} (its matrices must be
 * current), or behind it: the body has left the frame. Tested on the box's two vertical mid-planes (the cross through its centre, x = cx
 * and z = cz), which a standing body fills, rather than on its corners: `Body.boundingBox` is a
 * generous box, and its empty front corners would send the camera back for a head still in view.
 */
export function leavesFrame(box: Box3, camera: PerspectiveCamera): boolean {
  const c = box.getCenter(new Vector3());
  const p = new Vector3();
  for (let i = 0; i < 8; i++) {
    const a = i & 1 ? 'max' : 'min';
    const y = i & 2 ? box.max.y : box.min.y;
    // Points 0–3 span x on the plane z = cz, points 4–7 span z on the plane x = cx.
    if (i < 4) p.set(box[a].x, y, c.z);
    else p.set(c.x, y, box[a].z);
    p.applyMatrix4(camera.matrixWorldInverse);
    if (p.z >= -camera.near) return true;
    p.applyMatrix4(camera.projectionMatrix);
    if (Math.abs(p.x) > EDGE_SLACK || Math.abs(p.y) > EDGE_SLACK) return true;
  }
  return false;
}

/**
 * Whether a body whose box changed from `before` to `box` should be framed again, given the height of
 * its box when it was last framed: its height changed by more than {@link RESIZE_FACTOR}, or the
 * change took it out of the frame. A body that was already out of the frame (the user zoomed in on a
 * hand) is left alone unless its size changed that much.
 */
export function needsReframe(before: Box3, box: Box3, framedHeight: number, camera: PerspectiveCamera): boolean {
  if (box.isEmpty()) return false;
  const ratio = (box.max.y - box.min.y) / framedHeight;
  if (!(ratio < RESIZE_FACTOR && ratio > 1 / RESIZE_FACTOR)) return true;
  return !leavesFrame(before, camera) && leavesFrame(box, camera);
}

/**
 * Whether a body bounded by `box` fits a view framed for a body `framedHeight` tall: inside the frame,
 * and its height within {@link RESIZE_FACTOR} of that one (so that going back to that view is right).
 */
export function fitsView(box: Box3, framedHeight: number, camera: PerspectiveCamera): boolean {
  const ratio = (box.max.y - box.min.y) / framedHeight;
  return ratio < RESIZE_FACTOR && ratio > 1 / RESIZE_FACTOR && !leavesFrame(box, camera);
}

/**
 * Keeps an orbiting camera above the floor: the target at or above {@link TARGET_MIN_HEIGHT}, and the
 * camera at or above `minHeight`, keeping its distance from the target and its azimuth (it slides up
 * the sphere about the target). Changes `position` and `target` in place.
 * @returns whether anything moved
 */
export function clampAboveFloor(position: Vector3, target: Vector3, minHeight = CAMERA_MIN_HEIGHT): boolean {
  let moved = false;
  if (target.y < TARGET_MIN_HEIGHT) {
    position.y += TARGET_MIN_HEIGHT - target.y;
    target.y = TARGET_MIN_HEIGHT;
    moved = true;
  }
  if (position.y >= minHeight) return moved;
  const dx = position.x - target.x;
  const dz = position.z - target.z;
  const r = Math.hypot(dx, position.y - target.y, dz);
  const dy = minHeight - target.y;
  // dy ≤ 0 < r here (the target is above minHeight or the camera is not below it), so the circle at
  // height minHeight on the sphere exists.
  const horizontal = Math.sqrt(Math.max(0, r * r - dy * dy));
  const along = Math.hypot(dx, dz);
  const [ux, uz] = along > 1e-9 ? [dx / along, dz / along] : [0, 1];
  position.set(target.x + ux * horizontal, minHeight, target.z + uz * horizontal);
  return true;
}

/**
 * The largest polar angle (from straight above) at which a camera `distance` from a target at height
 * `targetY` stays at or above `minHeight`: OrbitControls' `maxPolarAngle`, so that a drag stops at the
 * floor instead of being pushed back by {@link clampAboveFloor}.
 */
export function floorPolarLimit(targetY: number, distance: number, minHeight = CAMERA_MIN_HEIGHT): number {
  if (distance <= 0) return Math.PI / 2;
  const c = (minHeight - targetY) / distance;
  return Math.acos(Math.min(1, Math.max(-1, c)));
}

/** Smoothstep easing over [0, 1]. */
export function ease(t: number): number {
  const u = Math.min(1, Math.max(0, t));
  return u * u * (3 - 2 * u);
}
