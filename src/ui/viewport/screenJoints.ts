/**
 * Joints on the screen: projecting a body's CPU joint positions into the canvas, picking the nearest
 * to the pointer, and the pointer's ray back into the scene. No GPU readback: the joints are the ones
 * the rig computed on the CPU for the skeleton overlay.
 */
import { type Matrix4, type PerspectiveCamera, Plane, Ray, Vector2, Vector3 } from 'three/webgpu';

/** A canvas's drawing area in CSS pixels. */
export interface ScreenSize {
  /** Width, CSS px. */
  width: number;
  /** Height, CSS px. */
  height: number;
}

/**
 * Projects joints into the canvas.
 * @param jointPositions `[J,3]` joint positions, metres, in the frame `toWorld` maps from (body-local)
 * @param toWorld the body's world matrix
 * @param camera the camera (its matrices current)
 * @param size the canvas, CSS px
 * @returns `[J,2]` CSS px from the canvas's top-left corner (x right, y down); NaN for a joint behind the camera
 */
export function projectJoints(
  jointPositions: ArrayLike<number>,
  toWorld: Matrix4,
  camera: PerspectiveCamera,
  size: ScreenSize,
): Float64Array {
  const joints = Math.floor(jointPositions.length / 3);
  const out = new Float64Array(joints * 2);
  const p = new Vector3();
  const toView = camera.matrixWorldInverse;
  for (let j = 0; j < joints; j++) {
    p.fromArray(jointPositions, j * 3)
      .applyMatrix4(toWorld)
      .applyMatrix4(toView);
    if (p.z >= -camera.near) {
      out[j * 2] = Number.NaN;
      out[j * 2 + 1] = Number.NaN;
      continue;
    }
    p.applyMatrix4(camera.projectionMatrix);
    out[j * 2] = ((p.x + 1) / 2) * size.width;
    out[j * 2 + 1] = ((1 - p.y) / 2) * size.height;
  }
  return out;
}

/**
 * The joint drawn nearest to `(x, y)` within `radius` px, among those `pickable` accepts (the first
 * in the model's order where two are as near); −1 where none is that near.
 * @param screen `[J,2]` CSS px, as {@link projectJoints} gives them
 */
export function nearestJoint(
  screen: ArrayLike<number>,
  x: number,
  y: number,
  radius: number,
  pickable: (joint: number) => boolean,
): number {
  let best = -1;
  let bestSq = radius * radius;
  for (let j = 0; j * 2 < screen.length; j++) {
    const d = (screen[j * 2] - x) ** 2 + (screen[j * 2 + 1] - y) ** 2;
    if (d <= bestSq && (best < 0 || d < bestSq) && pickable(j)) {
      best = j;
      bestSq = d;
    }
  }
  return best;
}

/**
 * Where the ray through canvas point `(x, y)` meets the plane through `through` that faces the camera
 * (normal along the camera's view direction), world metres.
 * @returns `null` where the ray misses that plane (it lies behind the camera)
 */
export function pointOnViewPlane(
  camera: PerspectiveCamera,
  size: ScreenSize,
  x: number,
  y: number,
  through: Vector3,
): Vector3 | null {
  const ndc = new Vector2((x / size.width) * 2 - 1, 1 - (y / size.height) * 2);
  const origin = new Vector3().setFromMatrixPosition(camera.matrixWorld);
  const direction = new Vector3(ndc.x, ndc.y, 0.5).unproject(camera).sub(origin).normalize();
  const forward = camera.getWorldDirection(new Vector3());
  const plane = new Plane().setFromNormalAndCoplanarPoint(forward, through);
  return new Ray(origin, direction).intersectPlane(plane, new Vector3());
}
