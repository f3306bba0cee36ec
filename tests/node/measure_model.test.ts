/**
 * The measurements of the default model's bodies against tools/atlas_measure, a numpy implementation of
 * the same definitions (its own forward model, section walk, plane-by-plane scans and Qhull hulls),
 * through the fixture it writes (`tools/.venv/bin/python -m tools.atlas_measure`); and "Set … to" on
 * the skeleton alone.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { BodyMeasurer, type Measurements } from '../../src/measure/BodyMeasurer';
import { SOLVE_GROUPS, solveLength } from '../../src/measure/solveLength';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { BodyParameters } from '../../src/model/BodyParameters';
import { loadDefaultModel } from './kinematicsModel';

interface FixtureBody {
  name: string;
  surface: number[];
  skeleton: number[];
  attributeOffsets: number[];
  measurements: Record<Exclude<keyof Measurements, 'levels'>, number> & {
    heights: Record<'chest' | 'waist' | 'hip', number>;
  };
}
const fixture = JSON.parse(readFileSync(new URL('../fixtures/model/measurements.json', import.meta.url), 'utf8')) as {
  model: string;
  landmarks: { acromion: number[]; fingertips: number[]; midlineCount: number };
  bodies: FixtureBody[];
};
const KEYS = ['stature', 'shoulderWidth', 'armSpan', 'inseam', 'chestGirth', 'waistGirth', 'hipGirth'] as const;

describe('measurements of the default model', () => {
  let model: AtlasModel;
  let measurer: BodyMeasurer;
  beforeAll(async () => {
    model = await loadDefaultModel();
    measurer = BodyMeasurer.create(await Kinematics.load(), model);
  });

  it('is checked against a fixture of this model', () => {
    // A rebuilt model needs `python -m tools.atlas_measure` rerun: the figures below are its.
    expect(fixture.model).toBe(model.meta.files['model.safetensors'].sha256);
  });

  it('picks the landmarks the reference picks', () => {
    expect(measurer.landmarks.acromion).toEqual(fixture.landmarks.acromion);
    expect(measurer.landmarks.fingertips).toEqual(fixture.landmarks.fingertips);
    expect(measurer.landmarks.midline.length).toBe(fixture.landmarks.midlineCount);
  });

  for (const body of fixture.bodies) {
    it(`measures the ${body.name} body as the numpy reference does`, () => {
      const got = measurer.measure(body);
      const want = body.measurements;
      for (const key of KEYS) {
        // Measured at most 8.7e-8 m over the five bodies (float32 vertices against float64); 10x margin.
        expect(Math.abs((got[key] ?? Number.NaN) - want[key]), key).toBeLessThan(1e-6);
      }
      for (const key of ['chest', 'waist', 'hip'] as const) {
        // The same plane of the 2 mm grid: measured at most 1.0e-7 m apart.
        expect(Math.abs((got.levels[key] ?? Number.NaN) - want.heights[key]), `${key} level`).toBeLessThan(1e-6);
      }
    });
  }

  it('measures in the rest pose: the pose, translation and expression change nothing', () => {
    const p = new BodyParameters(model.meta);
    const before = measurer.measure(p);
    p.setJointRotation('upperleg01.L', [-1.2, 0, 0.3]);
    p.setTranslation([0.3, 1, -2]);
    p.setExpression('jawOpen', 1);
    expect(measurer.measure(p)).toEqual(before);
  });

  it('finds every girth, each plane in its band, on bodies across the sliders’ ranges', () => {
    let seed = 3;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return (seed / 2147483647) * 2 - 1;
    };
    for (let b = 0; b < 12; b++) {
      const p = new BodyParameters(model.meta);
      // The customizer's PCA sliders span ±3.
      const draw = () => Array.from({ length: 16 }, () => 3 * random());
      p.setParams({ surface: draw(), skeleton: { coefficients: draw() } });
      const m = measurer.measure(p);
      const { chest, waist, hip } = m.levels;
      expect([m.chestGirth, m.waistGirth, m.hipGirth, chest, waist, hip], `body ${b}`).not.toContain(null);
      expect(hip as number).toBeGreaterThan(m.inseam);
      expect(waist as number).toBeGreaterThan(hip as number);
      expect(chest as number).toBeGreaterThan(waist as number);
      expect(m.stature).toBeGreaterThan(chest as number);
    }
  });

  it('moves the surface, not the lengths, with the surface coefficients', () => {
    const [template, surface] = ['template', 'surface'].map((n) => fixture.bodies.find((b) => b.name === n));
    const a = measurer.measure(template as FixtureBody);
    const b = measurer.measure(surface as FixtureBody);
    for (const key of ['stature', 'shoulderWidth', 'armSpan', 'inseam'] as const) expect(b[key]).toBe(a[key]);
    expect(Math.abs((b.hipGirth ?? 0) - (a.hipGirth ?? 0))).toBeGreaterThan(0.1);
  });
});

describe('"Set … to" on the skeleton alone', () => {
  let model: AtlasModel;
  let measurer: BodyMeasurer;
  let names: string[];
  beforeAll(async () => {
    model = await loadDefaultModel();
    measurer = BodyMeasurer.create(await Kinematics.load(), model);
    names = model.meta.skeletalAttributes.map((a) => a.name);
  });

  const body = () => {
    const p = new BodyParameters(model.meta);
    p.setParams({ surface: [1.5, -1, 0.5, 2], skeleton: { coefficients: [0.4, -0.3] } });
    return p;
  };

  for (const [measure, target] of [
    ['stature', 1.6],
    ['stature', 1.9],
    ['inseam', 0.85],
    ['armSpan', 1.8],
  ] as const) {
    it(`sets ${measure} to ${target} m without touching the surface or the skeleton coefficients`, () => {
      const p = body();
      const surface = new Uint8Array(p.surface.slice().buffer);
      const coefficients = new Uint8Array(p.skeleton.slice().buffer);
      const solution = solveLength(measurer, p, names, measure, target);
      expect(solution.reached).toBe(true);
      p.setParams({ skeleton: { attributeOffsets: solution.attributeOffsets } });
      const check = measurer.measure(p);
      // Within 1 mm is the goal; measured at most 2.7e-7 m (one Gauss–Newton step each); 10x margin.
      expect(Math.abs(check[measure] - target)).toBeLessThan(3e-6);
      expect(new Uint8Array(p.surface.buffer)).toEqual(surface);
      expect(new Uint8Array(p.skeleton.buffer)).toEqual(coefficients);
      // Only the groups' attributes moved.
      const moved = new Set(SOLVE_GROUPS[measure].flat());
      solution.attributeOffsets.forEach((v, i) => {
        if (!moved.has(names[i])) expect(v).toBe(0);
      });
    });
  }

  it('keeps the shoulder width and the hip girth where the stature changes', () => {
    const p = body();
    const before = measurer.measure(p);
    p.setParams({ skeleton: { attributeOffsets: solveLength(measurer, p, names, 'stature', 1.9).attributeOffsets } });
    const after = measurer.measure(p);
    expect(after.shoulderWidth).toBe(before.shoulderWidth);
    // Measured 0.6 mm (the hip's plane moves along the longer spine) while the stature went to 1.90 m.
    expect(Math.abs((after.hipGirth ?? 0) - (before.hipGirth ?? 0))).toBeLessThan(0.006);
  });

  it('says when a target is out of reach of the attribute ranges, and stops at the nearest', () => {
    const p = body();
    const solution = solveLength(measurer, p, names, 'stature', 2.5);
    expect(solution.reached).toBe(false);
    const limits = measurer.attributeRange;
    const base = measurer.baseAttributes(p.skeleton);
    // Every moved attribute ends at its upper limit (the crate would clamp anything beyond).
    for (const i of SOLVE_GROUPS.stature.flat().map((n) => names.indexOf(n))) {
      expect(base[i] + solution.attributeOffsets[i]).toBeCloseTo(limits.max[i], 5);
    }
    expect(solution.value).toBeLessThan(2.5);
    expect(solveLength(measurer, p, names, 'stature', 1.0).reached).toBe(false);
  });

  it('refuses a target that is not a positive length', () => {
    const p = body();
    for (const bad of [Number.NaN, -1, 0, Number.POSITIVE_INFINITY]) {
      expect(() => solveLength(measurer, p, names, 'inseam', bad)).toThrow(/not a positive length/);
    }
  });
});
