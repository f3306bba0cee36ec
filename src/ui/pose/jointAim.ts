/**
 * The rotation math of dragging a joint in the viewport: turn a joint so that its bone points at a
 * target, or twist it about its bone, and write the result back as the joint's XYZ Euler angles nearest
 * to the ones it had, clamped to its limits as the pose sliders are.
 *
 * The rig's convention (docs/kinematics.md, "Conventions"): a joint's local transform is
 * `2^σ R(θ) R(θ̄)` with `R(θ) = Rx(θx)·Ry(θy)·Rz(θz)` applied in its parent's frame after its rest
 * rotation, so a bone's direction in the parent's frame is `R(θ)·u` for a fixed `u`, and turning it by
 * `Q` in that frame is the pose `Q·R(θ)`.
 */
import { Euler, Matrix4, Quaternion, Vector3 } from 'three/webgpu';
import { PARAMETER_LIMITS } from '../../model/BodyParameters';
import type { JointLimits } from '../../model/poses/jointRotations';

/** XYZ Euler angles of one joint, radians: `[θx, θy, θz]`. */
export type EulerAngles = [number, number, number];

/** A joint as it was when the drag began, in the body's own frame. */
export interface AimStart {
  /** The rotation of the joint's parent frame, body-local (identity for the root). */
  parentRotation: Quaternion;
  /** The joint's angles then, radians. */
  angles: EulerAngles;
  /** From the joint to the end of its bone (its children's mean position), body-local, metres. */
  bone: Vector3;
}

const TAU = 2 * Math.PI;

/** `R(θ) = Rx·Ry·Rz` as a quaternion (three.js's `'XYZ'` order is the same product). */
export function eulerToQuaternion(angles: ArrayLike<number>): Quaternion {
  return new Quaternion().setFromEuler(new Euler(angles[0], angles[1], angles[2], 'XYZ'));
}

/**
 * The XYZ Euler angles of `rotation` nearest to `near`: of the two decompositions of a rotation, each
 * angle moved by whole turns to lie within π of `near`'s, the one closer to `near` (so that a drag never
 * jumps by a turn or flips to the other branch).
 */
export function eulerNear(rotation: Quaternion, near: ArrayLike<number>): EulerAngles {
  const e = new Euler().setFromQuaternion(rotation, 'XYZ');
  const unwrap = (v: number, k: number) => v + TAU * Math.round((near[k] - v) / TAU);
  const a: EulerAngles = [unwrap(e.x, 0), unwrap(e.y, 1), unwrap(e.z, 2)];
  const b: EulerAngles = [unwrap(e.x + Math.PI, 0), unwrap(Math.PI - e.y, 1), unwrap(e.z + Math.PI, 2)];
  const distance = (c: EulerAngles) => (c[0] - near[0]) ** 2 + (c[1] - near[1]) ** 2 + (c[2] - near[2]) ** 2;
  return distance(b) < distance(a) ? b : a;
}

/**
 * The angles that turn the joint from `start` so that its bone points along `direction` (body-local;
 * any length but 0): the shortest turn from the bone's direction then, before any clamping.
 * @returns `null` where `direction` or the bone has no length
 */
export function aimAngles(start: AimStart, direction: Vector3): EulerAngles | null {
  if (direction.lengthSq() < 1e-18 || start.bone.lengthSq() < 1e-18) return null;
  const toParent = start.parentRotation.clone().invert();
  const from = start.bone.clone().applyQuaternion(toParent).normalize();
  const to = direction.clone().applyQuaternion(toParent).normalize();
  const turn = new Quaternion().setFromUnitVectors(from, to);
  return eulerNear(turn.multiply(eulerToQuaternion(start.angles)), start.angles);
}

/** The angles that twist the joint from `start` by `radians` about its bone (right-handed), before any clamping. */
export function twistAngles(start: AimStart, radians: number): EulerAngles | null {
  if (start.bone.lengthSq() < 1e-18) return null;
  const axis = start.bone.clone().applyQuaternion(start.parentRotation.clone().invert()).normalize();
  const turn = new Quaternion().setFromAxisAngle(axis, radians);
  return eulerNear(turn.multiply(eulerToQuaternion(start.angles)), start.angles);
}

/**
 * `angles` of joint `joint` clamped into its limits (`[J,3]` radians; each axis on its own, as the
 * pose sliders span them) and into the parameters' hard limit ±2π.
 */
export function clampAngles(angles: ArrayLike<number>, joint: number, limits: JointLimits | null): EulerAngles {
  const hard = PARAMETER_LIMITS.rotation;
  const out: EulerAngles = [0, 0, 0];
  for (let k = 0; k < 3; k++) {
    const lower = Math.max(-hard, limits ? limits.lower[joint * 3 + k] : -hard);
    const upper = Math.min(hard, limits ? limits.upper[joint * 3 + k] : hard);
    out[k] = Math.min(upper, Math.max(lower, angles[k]));
  }
  return out;
}

/**
 * The rotation of joint `joint`'s frame, from the rig's world transforms `[J,4,4]` (column-major,
 * body-local), without its scale.
 */
export function jointRotation(worldTransforms: ArrayLike<number>, joint: number): Quaternion {
  const m = new Matrix4().fromArray(worldTransforms, joint * 16);
  const position = new Vector3();
  const rotation = new Quaternion();
  m.decompose(position, rotation, new Vector3());
  return rotation;
}

/**
 * Where each joint's bone ends: the mean position of its children, `[J,3]` body-local metres, and
 * NaN for a joint without children (a finger tip, an eye: nothing to aim).
 * @param parents `[J]` parent per joint, −1 for the root
 * @param jointPositions `[J,3]` joint positions, metres
 */
export function boneEnds(parents: ArrayLike<number>, jointPositions: ArrayLike<number>): Float64Array {
  const sums = new Float64Array(parents.length * 3);
  const counts = new Uint32Array(parents.length);
  for (let j = 0; j < parents.length; j++) {
    const p = parents[j];
    if (p < 0) continue;
    counts[p]++;
    for (let k = 0; k < 3; k++) sums[p * 3 + k] += jointPositions[j * 3 + k];
  }
  for (let j = 0; j < parents.length; j++) {
    for (let k = 0; k < 3; k++) sums[j * 3 + k] = counts[j] ? sums[j * 3 + k] / counts[j] : Number.NaN;
  }
  return sums;
}
