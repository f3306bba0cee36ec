/** The skeleton overlay follows the joints and colours bones by their length change. */
import { Color } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { SkeletonOverlay } from '../../src/scene/SkeletonOverlay';

// The overlay's colours as its doc gives them: white (#f2f2f2) unchanged, red (#e0352b) at +25 % and
// beyond, blue (#2b6de0) at −25 % and beyond.
const WHITE = 0xf2f2f2;
const RED = 0xe0352b;
const BLUE = 0x2b6de0;
// Bones a dragged slider does not move (#646a78).
const UNMOVED = 0x646a78;

describe('SkeletonOverlay', () => {
  // A chain root → 1 → 2, and a branch root → 3, one metre bones.
  const parents = new Int32Array([-1, 0, 1, 0]);
  const rest = new Float32Array([0, 0, 0, 0, 1, 0, 0, 2, 0, 1, 0, 0]);

  it('draws one line per bone from parent to joint, white (#f2f2f2) at rest', () => {
    const o = new SkeletonOverlay(parents, rest);
    const pos = o.geometry.getAttribute('position').array as Float32Array;
    expect(Array.from(pos.subarray(6, 12))).toEqual([0, 1, 0, 0, 2, 0]);
    for (const j of [1, 2, 3]) expect(o.boneColor(j).getHex(), `bone ${j}`).toBe(WHITE);
  });

  it('colours ±25 % fully red or blue, ±12.5 % halfway from white, and unchanged bones white', () => {
    const o = new SkeletonOverlay(parents, rest);
    // Bone 1 → 2 is 25 % longer, bone root → 3 is 25 % shorter, root → 1 unchanged.
    o.setJointPositions(new Float32Array([0, 0, 0, 0, 1, 0, 0, 2.25, 0, 0.75, 0, 0]));
    expect(o.boneColor(2).getHex()).toBe(RED);
    expect(o.boneColor(3).getHex()).toBe(BLUE);
    expect(o.boneColor(1).getHex()).toBe(WHITE);
    const pos = o.geometry.getAttribute('position').array as Float32Array;
    expect(pos[10]).toBe(2.25);
    o.setJointPositions(new Float32Array([0, 0, 0, 0, 1, 0, 0, 2.125, 0, 0.875, 0, 0]));
    // Halfway in three.js's working (linear) colour space, as Color.lerp blends.
    expect(o.boneColor(2).getHex()).toBe(new Color(WHITE).lerp(new Color(RED), 0.5).getHex());
    expect(o.boneColor(3).getHex()).toBe(new Color(WHITE).lerp(new Color(BLUE), 0.5).getHex());
  });

  it('while highlighting, colours bones by their change since the drag began and dims the others; shown even if hidden', () => {
    const o = new SkeletonOverlay(parents, rest);
    // Already 25 % longer before the drag: red against the template.
    const before = new Float32Array([0, 0, 0, 0, 1, 0, 0, 2.25, 0, 1, 0, 0]);
    o.setJointPositions(before);
    expect(o.boneColor(2).getHex()).toBe(RED);
    o.visible = false;
    o.beginHighlight();
    expect(o.visible).toBe(true);
    expect(o.highlighting).toBe(true);
    // Nothing moved yet: every bone dimmed.
    for (const j of [1, 2, 3]) expect(o.boneColor(j).getHex(), `bone ${j}`).toBe(UNMOVED);
    // Bone 1 → 2 shrinks by 5 % of its 1.25 m, bone root → 3 grows by 1 %, root → 1 stays.
    o.setJointPositions(new Float32Array([0, 0, 0, 0, 1, 0, 0, 2.1875, 0, 1.01, 0, 0]));
    expect(o.boneColor(1).getHex()).toBe(UNMOVED);
    expect(o.boneColor(2).getHex()).toBe(BLUE);
    // 1 % of the 5 % full change: 0.5 + 0.5 · 0.2 = 60 % of the way from white to red.
    expect(o.boneColor(3).getHex()).toBe(new Color(WHITE).lerp(new Color(RED), 0.6).getHex());
    o.endHighlight();
    expect(o.visible).toBe(false);
    expect(o.highlighting).toBe(false);
    // Back to the change against the template: bone 1 → 2 is 18.75 % longer.
    expect(o.boneColor(2).getHex()).toBe(new Color(WHITE).lerp(new Color(RED), 0.75).getHex());
  });
});
