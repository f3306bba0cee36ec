/**
 * The math of dragging a joint in the viewport (`src/ui/pose/jointAim.ts`, `src/ui/viewport/screenJoints.ts`)
 * against plain references: Euler angles against the product Rx·Ry·Rz written out, the aimed and twisted
 * joint against the wasm rig's forward kinematics (the bone points at the target, nothing above the joint
 * moves), the clamp against the limits, and the projection and the pointer's ray against a pinhole camera
 * written out.
 */

import { Matrix4, PerspectiveCamera, Vector3 } from 'three/webgpu';
import { beforeAll, describe, expect, it } from 'vitest';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { Rig } from '../../src/kinematics/Rig';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { presetRotations } from '../../src/model/poses/jointRotations';
import { PRESETS } from '../../src/model/poses/presetData';
import { SeededRandom } from '../../src/model/poses/SeededRandom';
import { toModelSource } from '../../src/model/toModelSource';
import {
  type AimStart,
  aimAngles,
  boneEnds,
  clampAngles,
  eulerNear,
  eulerToQuaternion,
  jointRotation,
  twistAngles,
} from '../../src/ui/pose/jointAim';
import { nearestJoint, pointOnViewPlane, projectJoints } from '../../src/ui/viewport/screenJoints';
import { loadDefaultModel } from './kinematicsModel';

type M3 = number[][];
const mul = (a: M3, b: M3): M3 =>
  a.map((row) => [0, 1, 2].map((c) => row[0] * b[0][c] + row[1] * b[1][c] + row[2] * b[2][c]));
/** R(θ) = Rx(θx)·Ry(θy)·Rz(θz), written out (docs/kinematics.md, "Conventions"). */
function plainEuler(angles: ArrayLike<number>): M3 {
  const [x, y, z] = [angles[0], angles[1], angles[2]];
  const rx = [
    [1, 0, 0],
    [0, Math.cos(x), -Math.sin(x)],
    [0, Math.sin(x), Math.cos(x)],
  ];
  const ry = [
    [Math.cos(y), 0, Math.sin(y)],
    [0, 1, 0],
    [-Math.sin(y), 0, Math.cos(y)],
  ];
  const rz = [
    [Math.cos(z), -Math.sin(z), 0],
    [Math.sin(z), Math.cos(z), 0],
    [0, 0, 1],
  ];
  return mul(mul(rx, ry), rz);
}
/** The rotation matrix of a unit quaternion (x, y, z, w), written out. */
function plainQuaternion({ x, y, z, w }: { x: number; y: number; z: number; w: number }): M3 {
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}
const matrixDiff = (a: M3, b: M3) => Math.max(...a.flatMap((row, r) => row.map((v, c) => Math.abs(v - b[r][c]))));
const angleBetween = (a: Vector3, b: Vector3) =>
  Math.acos(Math.min(1, a.clone().normalize().dot(b.clone().normalize())));

describe('joint drag math', () => {
  let model: AtlasModel;
  let kinematics: Kinematics;
  let names: readonly string[];
  let parents: Int32Array;
  beforeAll(async () => {
    model = await loadDefaultModel();
    kinematics = await Kinematics.load();
    names = model.meta.joints.map((j) => j.name);
    parents = model.tensor('skeleton.parents') as Int32Array;
  });

  it('turns Euler angles into Rx·Ry·Rz and back, on the branch nearest the angles it had', () => {
    const random = new SeededRandom(7);
    let worstMatrix = 0;
    let worstAngle = 0;
    for (let i = 0; i < 200; i++) {
      // Wide enough for both branches: |θy| past 90° comes back only through the second decomposition.
      const angles = [random.normal() * 1.5, random.normal() * 1.5, random.normal() * 1.5];
      const q = eulerToQuaternion(angles);
      worstMatrix = Math.max(worstMatrix, matrixDiff(plainQuaternion(q), plainEuler(angles)));
      const back = eulerNear(q, angles);
      worstAngle = Math.max(worstAngle, ...back.map((v, k) => Math.abs(v - angles[k])));
      // Near other angles, it is still the same rotation.
      const other = eulerNear(q, [angles[0] + 3, -angles[1], 0]);
      worstMatrix = Math.max(worstMatrix, matrixDiff(plainEuler(other), plainEuler(angles)));
    }
    // Measured 1.6e-14 and 2.8e-14 (float64 rounding; angles near the gimbal lock are the worst).
    expect(worstMatrix).toBeLessThan(2e-13);
    expect(worstAngle).toBeLessThan(3e-13);
  });

  /** A rig in the walking preset, without limits (the math is checked unclamped). */
  function walkingRig(): { rig: Rig; pose: Float32Array } {
    const rig = kinematics.createRig(toModelSource(model).skeleton);
    const walking = PRESETS.find((p) => p.id === 'walking');
    if (!walking) throw new Error('no walking preset');
    const pose = presetRotations(walking, names);
    rig.rotations.set(pose);
    rig.update();
    return { rig, pose };
  }

  function startOf(rig: Rig, j: number): AimStart {
    const ends = boneEnds(parents, rig.jointPositions);
    const p = parents[j];
    return {
      parentRotation: p >= 0 ? jointRotation(rig.worldTransforms, p) : eulerToQuaternion([0, 0, 0]),
      angles: [rig.rotations[j * 3], rig.rotations[j * 3 + 1], rig.rotations[j * 3 + 2]],
      bone: new Vector3(ends[j * 3], ends[j * 3 + 1], ends[j * 3 + 2]).sub(
        new Vector3().fromArray(rig.jointPositions, j * 3),
      ),
    };
  }

  it('aims a joint so that the rig puts its bone along the target, nothing above it moving', () => {
    const { rig, pose } = walkingRig();
    const random = new SeededRandom(11);
    let worstAngle = 0;
    let worstStill = 0;
    for (const name of [
      'lowerarm01.L',
      'upperarm01.R',
      'upperleg01.L',
      'lowerleg01.R',
      'spine03',
      'head',
      'wrist.L',
      'spine05',
    ]) {
      const j = names.indexOf(name);
      for (let trial = 0; trial < 5; trial++) {
        rig.rotations.set(pose);
        rig.update();
        const before = Float32Array.from(rig.jointPositions);
        const start = startOf(rig, j);
        // A target within 60° of the bone, as a drag makes them.
        const target = start.bone
          .clone()
          .normalize()
          .add(new Vector3(random.normal(), random.normal(), random.normal()).multiplyScalar(0.4));
        const angles = aimAngles(start, target);
        if (!angles) throw new Error(`no angles for ${name}`);
        rig.rotations.set(angles, j * 3);
        rig.update();
        const ends = boneEnds(parents, rig.jointPositions);
        const bone = new Vector3(ends[j * 3], ends[j * 3 + 1], ends[j * 3 + 2]).sub(
          new Vector3().fromArray(rig.jointPositions, j * 3),
        );
        worstAngle = Math.max(worstAngle, angleBetween(bone, target));
        // The joint itself and every joint outside its subtree stay where they were.
        for (let k = 0; k < names.length; k++) {
          let a = k;
          while (a >= 0 && a !== j) a = parents[a];
          if (a === j && k !== j) continue;
          for (let c = 0; c < 3; c++)
            worstStill = Math.max(worstStill, Math.abs(rig.jointPositions[k * 3 + c] - before[k * 3 + c]));
        }
      }
    }
    // Measured 2.4e-7 rad (the rig's float32) and 0 m (the same float32 sums).
    expect(worstAngle).toBeLessThan(3e-6);
    expect(worstStill).toBeLessThan(1e-9);
    rig.dispose();
  });

  it('twists a joint about its bone by the angle asked, the bone staying put', () => {
    const { rig, pose } = walkingRig();
    let worstBone = 0;
    let worstTwist = 0;
    for (const name of ['lowerarm01.L', 'upperarm01.L', 'upperleg01.R', 'spine02']) {
      const j = names.indexOf(name);
      for (const twist of [-1.2, -0.3, 0.4, 1.5]) {
        rig.rotations.set(pose);
        rig.update();
        const start = startOf(rig, j);
        const before = jointRotation(rig.worldTransforms, j);
        const angles = twistAngles(start, twist);
        if (!angles) throw new Error(`no angles for ${name}`);
        rig.rotations.set(angles, j * 3);
        rig.update();
        const ends = boneEnds(parents, rig.jointPositions);
        const bone = new Vector3(ends[j * 3], ends[j * 3 + 1], ends[j * 3 + 2]).sub(
          new Vector3().fromArray(rig.jointPositions, j * 3),
        );
        worstBone = Math.max(worstBone, angleBetween(bone, start.bone));
        // The joint's frame turned by `twist` about the bone (world = body-local here): a plain Rodrigues rotation.
        const turned = plainQuaternion(jointRotation(rig.worldTransforms, j).multiply(before.clone().invert()));
        const u = start.bone.clone().normalize();
        const [c, s] = [Math.cos(twist), Math.sin(twist)];
        const rodrigues = [
          [c + u.x * u.x * (1 - c), u.x * u.y * (1 - c) - u.z * s, u.x * u.z * (1 - c) + u.y * s],
          [u.y * u.x * (1 - c) + u.z * s, c + u.y * u.y * (1 - c), u.y * u.z * (1 - c) - u.x * s],
          [u.z * u.x * (1 - c) - u.y * s, u.z * u.y * (1 - c) + u.x * s, c + u.z * u.z * (1 - c)],
        ];
        worstTwist = Math.max(worstTwist, matrixDiff(turned, rodrigues));
      }
    }
    // Measured 2.3e-7 rad and 4.9e-8: the rig's float32.
    expect(worstBone).toBeLessThan(3e-6);
    expect(worstTwist).toBeLessThan(5e-7);
    rig.dispose();
  });

  it('clamps each angle into the joint limits, to the float32 limit exactly, and into ±2π', () => {
    const lower = model.f32('jointLimits.lower');
    const upper = model.f32('jointLimits.upper');
    const j = names.indexOf('lowerarm01.L');
    const out = clampAngles([upper[j * 3] + 1, lower[j * 3 + 1] - 1, (lower[j * 3 + 2] + upper[j * 3 + 2]) / 2], j, {
      lower,
      upper,
    });
    expect(Math.fround(out[0])).toBe(upper[j * 3]);
    expect(Math.fround(out[1])).toBe(lower[j * 3 + 1]);
    expect(out[2]).toBe((lower[j * 3 + 2] + upper[j * 3 + 2]) / 2);
    expect(clampAngles([10, -10, 1], 0, null)).toEqual([2 * Math.PI, -2 * Math.PI, 1]);
  });

  it('finds where each bone ends: its children’s mean, NaN for a leaf', () => {
    const positions = Float32Array.from([0, 0, 0, 1, 0, 0, 0, 2, 0, 1, 1, 0]);
    const ends = boneEnds(Int32Array.from([-1, 0, 0, 1]), positions);
    expect(Array.from(ends.subarray(0, 6))).toEqual([0.5, 1, 0, 1, 1, 0]);
    expect(Number.isNaN(ends[6]) && Number.isNaN(ends[9])).toBe(true);
  });

  it('projects joints and the pointer’s ray as a pinhole camera written out does', () => {
    const size = { width: 640, height: 480 };
    const camera = new PerspectiveCamera(35, size.width / size.height, 0.01, 100);
    camera.position.set(0.3, 1.1, 3);
    camera.lookAt(0, 0.9, 0);
    camera.updateMatrixWorld();
    const points = [0, 1, 0, 0.2, 0.5, 0.1, -0.3, 1.6, -0.2, 0, 0, 4];
    const screen = projectJoints(points, new Matrix4(), camera, size);
    // The pinhole: camera axes from the look-at, focal length from the field of view.
    const back = new Vector3(0.3, 0.2, 3).normalize();
    const right = new Vector3(0, 1, 0).cross(back).normalize();
    const up = back.clone().cross(right);
    const f = size.height / 2 / Math.tan((35 * Math.PI) / 360);
    let worst = 0;
    for (let j = 0; j < 3; j++) {
      const d = new Vector3().fromArray(points, j * 3).sub(camera.position);
      const depth = -d.dot(back);
      const x = size.width / 2 + (f * d.dot(right)) / depth;
      const y = size.height / 2 - (f * d.dot(up)) / depth;
      worst = Math.max(worst, Math.abs(screen[j * 2] - x), Math.abs(screen[j * 2 + 1] - y));
      // And back: the pointer at that pixel meets the plane through the point facing the camera at the point.
      const hit = pointOnViewPlane(camera, size, x, y, new Vector3().fromArray(points, j * 3));
      if (!hit) throw new Error('the ray missed');
      worst = Math.max(worst, hit.distanceTo(new Vector3().fromArray(points, j * 3)) * 1000);
    }
    // Measured 5.6e-12 (px, and mm for the ray).
    expect(worst).toBeLessThan(6e-11);
    // Behind the camera: not drawn.
    expect(Number.isNaN(screen[6])).toBe(true);
    expect(pointOnViewPlane(camera, size, 320, 240, new Vector3(0, 0, 5))).toBeNull();
  });

  it('picks the nearest pickable joint within the radius, none past it', () => {
    const screen = [100, 100, 104, 100, 100, 103, 300, 300];
    expect(nearestJoint(screen, 103, 100, 10, () => true)).toBe(1);
    expect(nearestJoint(screen, 100, 101, 10, () => true)).toBe(0);
    expect(nearestJoint(screen, 100, 101, 10, (j) => j !== 0)).toBe(2);
    expect(nearestJoint(screen, 200, 200, 10, () => true)).toBe(-1);
    expect(nearestJoint(screen, 309, 300, 10, () => true)).toBe(3);
    expect(nearestJoint(screen, 311, 300, 10, () => true)).toBe(-1);
  });
});
