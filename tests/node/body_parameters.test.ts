/** Parameters by name: lookups, validation before any change, revisions per stage, whole groups. */
import { describe, expect, it } from 'vitest';
import { BodyParameters, ParameterError } from '../../src/model/BodyParameters';
import type { ModelMeta } from '../../src/model/modelMeta';
import { loadDefaultModel } from './kinematicsModel';

describe('BodyParameters', async () => {
  const meta: ModelMeta = (await loadDefaultModel()).meta;

  it('names every parameter of the model, in its order', () => {
    const p = new BodyParameters(meta);
    expect(p.names.attribute).toEqual(meta.skeletalAttributes.map((a) => a.name));
    expect(p.names.expression).toEqual(meta.expressions);
    expect(p.names.joint).toEqual(meta.joints.map((j) => j.name));
    expect(p.surface.length).toBe(meta.shapeComponents);
    expect(p.skeleton.length).toBe(meta.skeletonComponents);
    expect(p.rotations.length).toBe(meta.joints.length * 3);
  });

  it('sets by name or index and bumps only the stage the change reaches', () => {
    const p = new BodyParameters(meta);
    const a = meta.skeletalAttributes[20];
    p.setAttributeOffset(a.name, 0.01);
    expect(p.attributeOffsets[20]).toBe(Math.fround(0.01));
    expect(p.revisions).toEqual({ surface: 0, expression: 0, skeleton: 1, pose: 0, translation: 0 });
    p.setExpression('jawOpen', 0.5);
    expect(p.expression[meta.expressions.indexOf('jawOpen')]).toBe(0.5);
    p.setSurface(3, -1);
    p.setSurface('surface.4', 2);
    expect(Array.from(p.surface.subarray(3, 5))).toEqual([-1, 2]);
    p.setJointRotation('lowerarm01.L', [0, 0, 1]);
    const j = meta.joints.findIndex((x) => x.name === 'lowerarm01.L');
    expect(Array.from(p.rotations.subarray(j * 3, j * 3 + 3))).toEqual([0, 0, 1]);
    p.setTranslation([0, 0.1, 0]);
    expect(p.revisions).toEqual({ surface: 2, expression: 1, skeleton: 1, pose: 1, translation: 1 });
  });

  it('rejects NaN, infinities, unknown names and wrong lengths, and changes nothing', () => {
    const p = new BodyParameters(meta);
    p.setSkeleton(0, 1.5);
    const before = JSON.stringify(p.getParams());
    const revisions = { ...p.revisions };
    expect(() => p.setSkeleton(0, Number.NaN)).toThrow(ParameterError);
    expect(() => p.setAttributeOffset('no.such.attribute', 0)).toThrow(/no such attribute/);
    expect(() => p.setExpression(52, 0)).toThrow(/no such expression/);
    expect(() => p.setJointRotation('head', [0, 1])).toThrow(/needs 3 angles/);
    expect(() => p.setTranslation([0, Number.POSITIVE_INFINITY, 0])).toThrow(/not a finite number/);
    // A bad value in the last group given must not let the earlier groups through.
    expect(() => p.setParams({ surface: [1, 2], expression: [0, Number.NaN] })).toThrow(/expression coefficients\[1\]/);
    expect(() => p.setParams({ skeleton: { coefficients: new Array(17).fill(0) } })).toThrow(/17 values/);
    expect(JSON.stringify(p.getParams())).toBe(before);
    expect(p.revisions).toEqual(revisions);
  });

  it('takes whole groups (shorter arrays zero the rest) and gives them back; reset returns to the template', () => {
    const p = new BodyParameters(meta);
    p.setSurface(10, 3);
    p.setParams({ surface: [0.5, -0.5], pose: { translation: [0, 0.1, 0] } });
    expect(p.surface[0]).toBe(0.5);
    expect(p.surface[10]).toBe(0);
    const copy = new BodyParameters(meta);
    copy.setParams(p.getParams());
    expect(copy.getParams()).toEqual(p.getParams());
    p.reset();
    expect(p.surface.every((v) => v === 0) && p.translation.every((v) => v === 0)).toBe(true);
  });
});

describe('BodyParameters hard limits and keys', async () => {
  const meta: ModelMeta = (await loadDefaultModel()).meta;

  it('refuses values past the hard limits of each group, naming the parameter, and changes nothing', () => {
    const p = new BodyParameters(meta);
    const before = JSON.stringify(p.getParams());
    const a = meta.skeletalAttributes[5];
    const w = a.max - a.min;
    // The cases: surface 1e308, translation 1e30, expression −3; and one past each limit.
    expect(() => p.setSurface(0, 1e308)).toThrow(/surface component surface\.0: 1e\+308 is outside its hard limits/);
    expect(() => p.setTranslation([0, 1e30, 0])).toThrow(/translation\[1\]: 1e\+30 is outside/);
    expect(() => p.setExpression('jawOpen', -3)).toThrow(/expression jawOpen: -3 is outside its hard limits \[0, 1\]/);
    expect(() => p.setSurface(1, -10.001)).toThrow(ParameterError);
    expect(() => p.setSkeleton(0, 10.5)).toThrow(/skeleton component skeleton\.0/);
    expect(() => p.setAttributeOffset(a.name, a.max + w * 1.01)).toThrow(
      new RegExp(`attribute ${a.name.replace('.', '\\.')}`),
    );
    expect(() => p.setAttributeOffset(a.name, a.min - w * 1.01)).toThrow(ParameterError);
    expect(() => p.setExpression(0, 1.0001)).toThrow(ParameterError);
    expect(() => p.setJointRotation('head', [0, 7, 0])).toThrow(/rotation of joint head: 7 is outside/);
    expect(() => p.setParams({ surface: [0, 0, 11] })).toThrow(/surface coefficients\[2\]: 11 is outside/);
    expect(() => p.setParams({ pose: { rotations: [0, 0, -7] } })).toThrow(/rotations\[2\]/);
    expect(JSON.stringify(p.getParams())).toBe(before);
    // At the limits themselves: accepted.
    p.setSurface(0, 10);
    p.setSkeleton(0, -10);
    p.setAttributeOffset(a.name, a.max + w);
    p.setExpression(0, 1);
    p.setTranslation([1000, -1000, 0]);
    expect(p.surface[0]).toBe(10);
  });

  it('refuses unknown keys (typos) and non-arrays in setParams, naming them', () => {
    const p = new BodyParameters(meta);
    const before = JSON.stringify(p.getParams());
    const typo = { surfce: [1] } as unknown as Parameters<BodyParameters['setParams']>[0];
    expect(() => p.setParams(typo)).toThrow(/"surfce": unknown key \(expected surface, skeleton, pose, expression\)/);
    const nested = { skeleton: { coefficient: [1] } } as unknown as Parameters<BodyParameters['setParams']>[0];
    expect(() => p.setParams(nested)).toThrow(/skeleton\."coefficient": unknown key/);
    const pose = { pose: { rotation: [1] } } as unknown as Parameters<BodyParameters['setParams']>[0];
    expect(() => p.setParams(pose)).toThrow(/pose\."rotation": unknown key/);
    const notArray = { surface: 3 } as unknown as Parameters<BodyParameters['setParams']>[0];
    expect(() => p.setParams(notArray)).toThrow(/surface coefficients: must be an array of numbers/);
    expect(() => p.setParams(null as unknown as Parameters<BodyParameters['setParams']>[0])).toThrow(
      /must be an object/,
    );
    expect(JSON.stringify(p.getParams())).toBe(before);
  });
});
