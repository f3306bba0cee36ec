/** The skeleton overlay follows the joints and colours bones by their length change. */
import { describe, expect, it } from 'vitest';
import { SkeletonOverlay } from '../../src/scene/SkeletonOverlay';

describe('SkeletonOverlay', () => {
  // A chain root → 1 → 2, and a branch root → 3, one metre bones.
  const parents = new Int32Array([-1, 0, 1, 0]);
  const rest = new Float32Array([0, 0, 0, 0, 1, 0, 0, 2, 0, 1, 0, 0]);

  it('draws one line per bone from parent to joint, white at rest', () => {
    const o = new SkeletonOverlay(parents, rest);
    const pos = o.geometry.getAttribute('position').array as Float32Array;
    expect(Array.from(pos.subarray(6, 12))).toEqual([0, 1, 0, 0, 2, 0]);
    for (const j of [1, 2, 3]) {
      const c = o.boneColor(j);
      expect(Math.abs(c.r - c.b)).toBeLessThan(1e-6);
    }
  });

  it('reddens a longer bone, blues a shorter one, and leaves unchanged bones white', () => {
    const o = new SkeletonOverlay(parents, rest);
    // Bone 1 → 2 is 25 % longer, bone root → 3 is 25 % shorter, root → 1 unchanged.
    o.setJointPositions(new Float32Array([0, 0, 0, 0, 1, 0, 0, 2.25, 0, 0.75, 0, 0]));
    const longer = o.boneColor(2);
    const shorter = o.boneColor(3);
    const same = o.boneColor(1);
    expect(longer.r).toBeGreaterThan(0.5);
    expect(longer.b).toBeLessThan(0.5 * longer.r);
    expect(shorter.b).toBeGreaterThan(2 * shorter.r);
    expect(Math.abs(same.r - same.b)).toBeLessThan(1e-6);
    const pos = o.geometry.getAttribute('position').array as Float32Array;
    expect(pos[10]).toBeCloseTo(2.25, 6);
  });
});
