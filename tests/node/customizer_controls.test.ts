/** The customizer's controls: grouping, labels, units, search, left/right linking, reset values. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BodyParameters } from '../../src/model/BodyParameters';
import { parseModelMeta } from '../../src/model/modelMeta';
import {
  buildControls,
  expressionLabel,
  groupControls,
  matchesSearch,
  readControl,
  units,
  writeControl,
} from '../../src/ui/controls/buildControls';
import { describeAttribute, GROUPS } from '../../src/ui/controls/describeAttribute';
import { DEFAULT_MODEL_JSON } from '../support/modelFiles';

const meta = parseModelMeta('model.json', JSON.parse(readFileSync(DEFAULT_MODEL_JSON, 'utf8')));
// Names as the namers give them, kept short here: the grouping does not depend on them.
const names = {
  skeleton: Array.from({ length: meta.skeletonComponents }, (_, i) => `proportion ${i}`),
  surface: Array.from({ length: meta.shapeComponents }, (_, i) => `shape ${i}`),
};
const controls = buildControls(meta, names);
const byName = (name: string) => {
  const c = controls.find((x) => x.modelName === name);
  if (!c) throw new Error(`no control for ${name}`);
  return c;
};

describe('grouping by body part', () => {
  it('puts every parameter of the shipped model in exactly one group, none in "other"', () => {
    const groups = groupControls(controls);
    const seen = groups.flatMap((g) => g.controls.map((c) => c.id));
    expect(seen.length).toBe(
      meta.skeletonComponents + meta.skeletalAttributes.length + meta.shapeComponents + meta.expressions.length,
    );
    expect(new Set(seen).size).toBe(seen.length);
    for (const a of meta.skeletalAttributes) expect(seen.filter((id) => id === `attribute:${a.name}`)).toHaveLength(1);
    expect(groups.find((g) => g.id === 'other')).toBeUndefined();
    // Every group of the issue holds something: whole body, torso and neck, arms, legs, hands, each finger, head.
    expect(groups.map((g) => g.id)).toEqual(GROUPS.map((g) => g.id).filter((id) => id !== 'other'));
  });

  it('gives every control a unique human label: words with a capital, no model names, no "component N"', () => {
    const labels = controls.map((c) => c.label);
    expect(new Set(labels).size).toBe(labels.length);
    for (const c of controls) {
      expect(c.label, c.modelName).toMatch(/^[A-Z][a-z]/);
      expect(c.label, c.modelName).not.toMatch(/[._]|[a-z][A-Z]|component \d/);
    }
  });

  it('labels and places attributes as people say them, in cm for lengths and % for scales', () => {
    expect(describeAttribute('length.upperleg.L', 'boneLength')).toEqual({
      group: 'legs',
      label: 'Left thigh length',
      side: 'left',
      feature: 'thigh length',
    });
    expect(byName('length.lowerleg.R').label).toBe('Right lower leg length');
    expect(byName('length.lowerarm.L')).toMatchObject({ group: 'arms', label: 'Left forearm length', unit: 'cm' });
    expect(byName('scale.body')).toMatchObject({ group: 'body', label: 'Body size', unit: '%' });
    expect(byName('scale.head')).toMatchObject({ group: 'head', label: 'Head size' });
    expect(byName('scale.hand.R')).toMatchObject({ group: 'hands', label: 'Right hand size' });
    expect(byName('length.pinky.middle.L')).toMatchObject({
      group: 'pinky',
      label: 'Left little finger middle segment length',
    });
    expect(byName('length.neck.upper').group).toBe('torso');
    expect(byName('jawOpen')).toMatchObject({ group: 'head', label: 'Jaw open', unit: 'weight' });
    expect(expressionLabel('browDownLeft')).toBe('Left brow down');
    expect(byName('surface.15').extra).toBe(false);
    expect(byName('surface.16').extra).toBe(true);
  });

  it('keeps an attribute it does not know, in "other", named from its model name', () => {
    expect(describeAttribute('length.tail.tip.L', 'boneLength')).toEqual({
      group: 'other',
      label: 'Left length tail tip',
      side: 'left',
      feature: 'length tail tip',
    });
  });

  it('marks a component name that repeats an attribute label with its kind', () => {
    const clash = buildControls(meta, { skeleton: ['head size'], surface: [] });
    expect(clash.find((c) => c.modelName === 'skeleton.0')?.label).toBe('Head size (skeleton)');
  });
});

describe('units', () => {
  it('shows lengths in cm, scales as % of the template, expressions as %, and converts back', () => {
    expect(units.cm.toSlider(0.025)).toBeCloseTo(2.5, 12);
    expect(units.cm.format(2.5)).toBe('+2.5 cm');
    expect(units['%'].toSlider(0.2)).toBeCloseTo(100 * 2 ** 0.2, 12);
    expect(units['%'].toSlider(0)).toBe(100);
    expect(units['%'].fromSlider(units['%'].toSlider(-0.3))).toBeCloseTo(-0.3, 12);
    expect(units.weight.format(units.weight.toSlider(0.5))).toBe('50 %');
  });
});

describe('search', () => {
  it('matches every word against the label and the model name, ignoring case', () => {
    expect(matchesSearch(byName('length.upperleg.L'), 'THIGH left')).toBe(true);
    expect(matchesSearch(byName('length.upperleg.L'), 'upperleg.L')).toBe(true);
    expect(matchesSearch(byName('length.upperleg.L'), 'thigh right')).toBe(false);
    expect(matchesSearch(byName('scale.head'), '')).toBe(true);
    const hits = controls.filter((c) => matchesSearch(c, 'thigh'));
    expect(hits.map((c) => c.modelName)).toEqual(['length.upperleg.L', 'length.upperleg.R']);
  });
});

describe('left/right linking', () => {
  it('moving a left slider with linking on sets its mirror too; with it off only itself', () => {
    const p = new BodyParameters(meta);
    const left = byName('length.upperleg.L');
    const right = byName('length.upperleg.R');
    expect(meta.skeletalAttributes[left.index].mirror).toBe(right.index);
    writeControl(p, left, 0.05, true);
    expect(readControl(p, left)).toBeCloseTo(0.05, 7);
    expect(readControl(p, right)).toBeCloseTo(0.05, 7);
    writeControl(p, left, -0.02, false);
    expect(readControl(p, left)).toBeCloseTo(-0.02, 7);
    expect(readControl(p, right)).toBeCloseTo(0.05, 7);
  });

  it('links expressions by their Left/Right names and leaves midline controls alone', () => {
    const p = new BodyParameters(meta);
    writeControl(p, byName('eyeBlinkLeft'), 0.7, true);
    expect(readControl(p, byName('eyeBlinkRight'))).toBeCloseTo(0.7, 7);
    const before = Array.from(p.attributeOffsets);
    writeControl(p, byName('scale.body'), 0.1, true);
    expect(byName('scale.body').mirror).toBeNull();
    const moved = Array.from(p.attributeOffsets).flatMap((v, i) =>
      v !== before[i] ? [meta.skeletalAttributes[i].name] : [],
    );
    expect(moved).toEqual(['scale.body']);
  });

  it('refuses a value that is not a number and changes nothing', () => {
    const p = new BodyParameters(meta);
    expect(() => writeControl(p, byName('length.upperleg.L'), Number.NaN, true)).toThrow(/not a finite number/);
    expect(Array.from(p.attributeOffsets).every((v) => v === 0)).toBe(true);
  });
});
