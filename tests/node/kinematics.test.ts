import { beforeAll, describe, expect, it } from 'vitest';
import { Kinematics, KinematicsError } from '../../src/kinematics/Kinematics';
import { makeSkinProblem, maxAbsDiff, referenceSkin } from '../support/syntheticSkin';

describe('wasm kinematics in Node', () => {
  let k: Kinematics;
  beforeAll(async () => {
    k = await Kinematics.load();
  });

  it('skins 8 influences as the literal LBS formula does, within 1.5e-6 m', () => {
    const p = makeSkinProblem(1000, 77, 11);
    const b = k.createSkinningBuffers(1000, 77);
    b.rest.view.set(p.rest);
    b.joints.view.set(p.joints);
    b.weights.view.set(p.weights);
    b.transforms.view.set(p.transforms);
    k.skinPositions(b);
    // Measured 1.6e-7 m (f32); 10x margin.
    expect(maxAbsDiff(b.out.view, referenceSkin(p))).toBeLessThan(1.5e-6);
  });

  it('rejects a joint index beyond the joint count with a named error', () => {
    const p = makeSkinProblem(4, 3, 2);
    const b = k.createSkinningBuffers(4, 3);
    b.rest.view.set(p.rest);
    b.weights.view.set(p.weights);
    b.transforms.view.set(p.transforms);
    b.joints.view.set(p.joints);
    b.joints.view[9] = 3;
    expect(() => k.skinPositions(b)).toThrow(KinematicsError);
    expect(() => k.skinPositions(b)).toThrow(/joint that does not exist/);
  });

  it('rejects NaN transforms', () => {
    const p = makeSkinProblem(4, 3, 3);
    const b = k.createSkinningBuffers(4, 3);
    b.joints.view.set(p.joints);
    b.transforms.view.set(p.transforms);
    b.transforms.view[5] = Number.NaN;
    expect(() => k.skinPositions(b)).toThrow(/NaN/);
  });

  it('keeps views valid when wasm memory grows', () => {
    const b = k.allocF32(8);
    b.view[0] = 42;
    k.allocF32(4 * 1024 * 1024);
    expect(b.view[0]).toBe(42);
  });
});
