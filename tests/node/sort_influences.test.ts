import { describe, expect, it } from 'vitest';
import { sortInfluences } from '../../src/gpu/SkinningPass';
import { makeSkinProblem } from '../support/syntheticSkin';

describe('skin influences as the kernel reads them', () => {
  it('puts each vertex’s weights largest first and zeros last, joints moving with their weights', () => {
    const p = makeSkinProblem(500, 77, 3);
    const s = sortInfluences(p);
    for (let v = 0; v < 500; v++) {
      const pairs = (j: Uint8Array, w: Float32Array) =>
        Array.from({ length: 8 }, (_, k) => `${j[v * 8 + k]}:${w[v * 8 + k]}`).sort();
      expect(pairs(s.joints, s.weights)).toEqual(pairs(p.joints, p.weights));
      for (let k = 1; k < 8; k++)
        expect(Math.abs(s.weights[v * 8 + k])).toBeLessThanOrEqual(Math.abs(s.weights[v * 8 + k - 1]));
    }
    expect(p.weights.some((w, i) => w === 0 && i % 8 < 7 && p.weights[i + 1] !== 0)).toBe(true);
  });

  it('keeps a negative weight ahead of the zeros', () => {
    const joints = Uint8Array.from([1, 2, 3, 4, 5, 6, 7, 8]);
    const weights = Float32Array.from([0, 0.7, 0, -0.2, 0, 0.5, 0, 0]);
    const s = sortInfluences({ joints, weights, jointCount: 9 });
    expect(Array.from(s.weights.subarray(0, 3))).toEqual([0.7, 0.5, -0.2].map(Math.fround));
    expect(Array.from(s.joints.subarray(0, 3))).toEqual([2, 6, 4]);
    expect(Array.from(s.weights.subarray(3))).toEqual([0, 0, 0, 0, 0]);
  });
});
