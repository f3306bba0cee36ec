/** PCA components named by what they do: the pure namers on synthetic bases, and the shipped model. */
import { describe, expect, it } from 'vitest';
import { loadModel } from '../../src/model/loadModel';
import { joinNames, numberRepeats } from '../../src/ui/controls/componentNames';
import { componentNamesOf } from '../../src/ui/controls/modelComponentNames';
import { nameSkeletonComponents } from '../../src/ui/controls/nameSkeletonComponents';
import { nameSurfaceComponents, type SurfaceRegions } from '../../src/ui/controls/nameSurfaceComponents';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

describe('joining and numbering names', () => {
  it('says a shared last word once and numbers repeats', () => {
    expect(joinNames('thigh length', 'upper-arm length', '&')).toBe('thigh & upper-arm length');
    expect(joinNames('belly', 'chest', 'vs')).toBe('belly vs chest');
    expect(joinNames('overall size', 'torso length', '&')).toBe('overall size & torso length');
    expect(numberRepeats(['belly', 'chest', 'belly', 'belly'])).toEqual(['belly', 'chest', 'belly (2)', 'belly (3)']);
  });
});

describe('nameSkeletonComponents', () => {
  // Attributes: a body scale, thighs and lower legs (L, R), upper arms and forearms (L, R), shoulders (L, R).
  const features = [
    'overall size',
    'thigh length',
    'thigh length',
    'lower-leg length',
    'lower-leg length',
    'upper-arm length',
    'upper-arm length',
    'forearm length',
    'forearm length',
    'shoulder width',
    'shoulder width',
  ];
  const A = features.length;
  const row = (entries: Record<number, number>) => Array.from({ length: A }, (_, a) => entries[a] ?? 0);
  // The body scale moves the body 0.6 m per log2 unit; every bone length 1 m per metre.
  const effect = new Float32Array(row({ 0: 0.6 }).map((v) => v || 1));

  it('names each component by the feature it loads most, weighed by how far it moves the body', () => {
    const basis = new Float32Array(
      [
        row({ 0: 0.1, 1: 0.01, 2: 0.01 }), // 0.06 m of size against 0.01 m per thigh
        row({ 1: 0.03, 2: 0.03, 3: 0.028, 4: 0.028 }), // thighs and lower legs together
        row({ 5: -0.01, 6: -0.01, 7: 0.01, 8: 0.01 }), // upper arms shorter as forearms lengthen
        row({ 9: 0.004, 10: 0.004, 0: 0.001 }),
        row({ 1: 0.02, 2: 0.02 }),
        row({ 1: -0.02, 2: -0.02, 9: 0.001 }),
        row({ 5: 0.01, 6: 0.01, 1: 0.008, 2: 0.008 }), // second feature within half: both named
      ].flat(),
    );
    expect(nameSkeletonComponents(basis, features, effect)).toEqual([
      'overall size',
      'leg length',
      'upper-arm vs forearm length',
      'shoulder width',
      'thigh length',
      'thigh length (2)',
      'upper-arm & thigh length',
    ]);
  });

  it('lets a small part of a large scale lose to a bone length that moves the body more', () => {
    const basis = new Float32Array(row({ 0: 0.02, 1: 0.03, 2: 0.03 }));
    expect(nameSkeletonComponents(basis, features, effect)).toEqual(['thigh length']);
    expect(nameSkeletonComponents(basis, features, new Float32Array(A).fill(1).fill(10, 0, 1))).toEqual([
      'overall size',
    ]);
  });

  it('refuses a basis that is not [K,A]', () => {
    expect(() => nameSkeletonComponents(new Float32Array(A + 1), features, effect)).toThrow(/not \[K,11\]/);
  });
});

describe('nameSurfaceComponents', () => {
  // Six vertices in three regions, two each, normals along ±X and ±Z; the thighs hold 60 % of the area.
  const regions: SurfaceRegions = {
    names: ['belly', 'chest', 'thighs'],
    vertexRegion: new Uint8Array([0, 0, 1, 1, 2, 2]),
    vertexArea: new Float32Array([0.01, 0.01, 0.01, 0.01, 0.03, 0.03]),
    vertexNormal: new Float32Array([0, 0, 1, 1, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, -1, 1, 0, 0]),
  };
  const normal = (v: number) => Array.from(regions.vertexNormal.subarray(v * 3, v * 3 + 3));
  const field = (per: (v: number) => number[]) => Array.from({ length: 6 }, (_, v) => per(v)).flat();
  const scaled = (v: number, s: number) => normal(v).map((x) => x * s);

  it('names a field by where and how it moves the mesh', () => {
    const basis = new Float32Array(
      [
        field((v) => scaled(v, 0.01)), // everything outward: girth
        field((v) => (regions.vertexRegion[v] === 0 ? [0, 0.01, 0] : [0, 0, 0])), // belly, sideways
        field((v) => scaled(v, [0.01, 0.01, -0.01, -0.01, 0, 0][v])), // belly out, chest in
        field((v) => scaled(v, [0.01, 0.01, 0.009, 0.009, 0, 0][v])), // belly and chest out (40 % of the area), thighs still
        field((v) => scaled(v, [0.002, 0.002, 0.01, 0.01, 0, 0][v])), // mostly chest
        field((v) => [0, [0.003, 0.003, 0, 0, 0, 0][v], 0]), // belly again
      ].flat(),
    );
    expect(nameSurfaceComponents(basis, regions)).toEqual([
      'overall girth',
      'belly',
      'belly vs chest',
      'belly & chest',
      'chest',
      'belly (2)',
    ]);
  });

  it('refuses a basis that is not [C,V,3]', () => {
    expect(() => nameSurfaceComponents(new Float32Array(17), regions)).toThrow(/not \[C,6,3\]/);
  });
});

describe('the shipped model', () => {
  it('gets a unique name for each of its components', async () => {
    const model = await loadModel(DEFAULT_MODEL_JSON, { read: diskReader(), verifyHashes: false, graphs: false });
    const names = componentNamesOf(model);
    expect(names.skeleton).toHaveLength(model.meta.skeletonComponents);
    expect(names.surface).toHaveLength(model.meta.shapeComponents);
    for (const list of [names.skeleton, names.surface]) {
      expect(new Set(list).size).toBe(list.length);
      expect(list).not.toContain('no effect');
    }
    // Measured (docs/customizer.md): its first skeleton component loads scale.body most, its first
    // surface component swells the whole body.
    expect(names.skeleton[0]).toBe('overall size');
    expect(names.surface[0]).toBe('overall girth');
  }, 60_000);
});
