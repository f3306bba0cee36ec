/** The viewer's framing math: distances that fit a box, leaving the frame, the floor clamp. */
import { Box3, PerspectiveCamera, Vector3 } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { FrameRate } from '../../src/ui/viewport/FrameRate';
import {
  CAMERA_MIN_HEIGHT,
  clampAboveFloor,
  ease,
  FRAME_MARGIN,
  fitsView,
  floorPolarLimit,
  framingGoal,
  leavesFrame,
  needsReframe,
} from '../../src/ui/viewport/framing';

/** A body-sized box standing on the floor: 0.6 m wide, 1.75 m tall, 0.3 m deep. */
const body = () => new Box3(new Vector3(-0.3, 0, -0.15), new Vector3(0.3, 1.75, 0.15));

/** A camera of `fov` and `aspect` at `distance` from `target`, looking from azimuth `azimuth` (radians). */
function cameraAt(target: Vector3, distance: number, azimuth = 0, fov = 35, aspect = 4 / 3) {
  const camera = new PerspectiveCamera(fov, aspect, 0.01, 100);
  camera.position.set(target.x + distance * Math.sin(azimuth), target.y, target.z + distance * Math.cos(azimuth));
  camera.lookAt(target);
  camera.updateMatrixWorld();
  return camera;
}

/** The largest |NDC| coordinate of the box's corners seen by `camera`. */
function extent(box: Box3, camera: PerspectiveCamera): number {
  let m = 0;
  for (let i = 0; i < 8; i++) {
    const p = new Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z);
    p.project(camera);
    m = Math.max(m, Math.abs(p.x), Math.abs(p.y));
  }
  return m;
}

describe('framing', () => {
  it('fits the box inside the view with the margin to spare, from the front and from any side', () => {
    for (const aspect of [4 / 3, 0.6, 2.5]) {
      const goal = framingGoal(body(), 35, aspect);
      expect(goal.target.toArray()).toEqual([0, 0.875, 0]);
      for (const azimuth of [0, Math.PI / 4, Math.PI / 2]) {
        const camera = cameraAt(goal.target, goal.distance, azimuth, 35, aspect);
        const e = extent(body(), camera);
        // Inside the view, and not lost in it: at most the margin's share, at least 60 % of it.
        expect(e, `aspect ${aspect}, azimuth ${azimuth}`).toBeLessThan(1 / FRAME_MARGIN + 1e-6);
        expect(e).toBeGreaterThan(0.6 / FRAME_MARGIN);
      }
    }
  });

  it('a body that grows or leaves the frame is framed again; one already out of it is left alone', () => {
    const before = body();
    const goal = framingGoal(before, 35, 4 / 3);
    const camera = cameraAt(goal.target, goal.distance);
    const height = 1.75;
    expect(leavesFrame(before, camera)).toBe(false);
    expect(needsReframe(before, before.clone(), height, camera)).toBe(false);
    // 10 % taller from the floor up: still inside.
    const taller = before.clone();
    taller.max.y = 1.75 * 1.1;
    expect(needsReframe(before, taller, height, camera)).toBe(false);
    // 30 % taller: a size change past RESIZE_FACTOR (1.25).
    taller.max.y = 1.75 * 1.3;
    expect(needsReframe(before, taller, height, camera)).toBe(true);
    // 30 % shorter too.
    const shorter = before.clone();
    shorter.max.y = 1.75 * 0.7;
    expect(needsReframe(before, shorter, height, camera)).toBe(true);
    // Moved 2 m aside: out of the frame.
    const aside = before.clone().translate(new Vector3(2, 0, 0));
    expect(leavesFrame(aside, camera)).toBe(true);
    expect(needsReframe(before, aside, height, camera)).toBe(true);
    // The user zoomed in on the head: the body was already out; a small change does not pull back.
    const close = cameraAt(new Vector3(0, 1.6, 0), 0.6);
    const slightly = before.clone();
    slightly.max.y = 1.8;
    expect(leavesFrame(before, close)).toBe(true);
    expect(needsReframe(before, slightly, height, close)).toBe(false);
    // Back to where it was: it fits the view framed for it; the 30 % taller one does not.
    expect(fitsView(before, height, camera)).toBe(true);
    expect(fitsView(taller, height, camera)).toBe(false);
    expect(fitsView(aside, height, camera)).toBe(false);
    // A box behind the camera is out of the frame.
    expect(leavesFrame(before.clone().translate(new Vector3(0, 0, goal.distance + 1)), camera)).toBe(true);
  });

  it('keeps the camera above the floor, its distance and azimuth unchanged, and the target on or above it', () => {
    const target = new Vector3(0.2, 0.9, -0.1);
    const position = new Vector3(0.2 + 1.5, -0.8, -0.1 + 2);
    const r = position.distanceTo(target);
    expect(clampAboveFloor(position, target)).toBe(true);
    expect(position.y).toBeCloseTo(CAMERA_MIN_HEIGHT, 12);
    expect(position.distanceTo(target)).toBeCloseTo(r, 12);
    // Same azimuth: the horizontal offset keeps its direction (1.5, 2).
    expect((position.x - target.x) / (position.z - target.z)).toBeCloseTo(0.75, 12);
    // Nothing to do above the floor.
    const above = new Vector3(0, 1, 3);
    expect(clampAboveFloor(above, new Vector3(0, 0.9, 0))).toBe(false);
    expect(above.toArray()).toEqual([0, 1, 3]);
    // A target panned under the floor comes back to it, the camera with it.
    const t = new Vector3(0, -0.5, 0);
    const p = new Vector3(0, 0.5, 3);
    expect(clampAboveFloor(p, t)).toBe(true);
    expect(t.y).toBe(0);
    expect(p.toArray()).toEqual([0, 1, 3]);
  });

  it('gives the polar angle at which the camera is exactly at the lowest height', () => {
    for (const [targetY, distance] of [
      [0.9, 3.2],
      [0.2, 5],
      [1.5, 0.4],
    ]) {
      const phi = floorPolarLimit(targetY, distance);
      const y = targetY + distance * Math.cos(phi);
      // A close camera over a high target can look straight up at it (π): then it is higher anyway.
      expect(phi === Math.PI ? y >= CAMERA_MIN_HEIGHT : Math.abs(y - CAMERA_MIN_HEIGHT) < 1e-12).toBe(true);
    }
    expect(ease(0)).toBe(0);
    expect(ease(0.5)).toBe(0.5);
    expect(ease(2)).toBe(1);
  });
});

describe('FrameRate', () => {
  it('counts the frames of the last second and averages their draw times; 0 when idle', () => {
    const rate = new FrameRate();
    for (let i = 0; i < 30; i++) rate.add(1000 + i * 20, i % 2 ? 3 : 1);
    // Frames at 1000 … 1580 ms; at 1600 ms all of them ended within the last second.
    expect(rate.read(1600)).toEqual({ fps: 30, drawMs: 2 });
    // At 2300 ms only those after 1300 ms remain: 1320 … 1580, 14 frames.
    expect(rate.read(2300).fps).toBe(14);
    expect(rate.read(5000)).toEqual({ fps: 0, drawMs: 0 });
  });
});
