/** The body state file: round trips by name, and a clear error naming the field for each kind of bad file. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BodyParameters } from '../../src/model/BodyParameters';
import type { ModelMeta } from '../../src/model/modelMeta';
import { SNAPSHOT_GROUPS, snapshotSizes, takeSnapshot, zeroSnapshot } from '../../src/model/parameterSnapshot';
import { StateError } from '../../src/model/StateError';
import type { SharedState } from '../../src/model/stateCodec';
import { parseStateJson, type StateModel, toStateJson } from '../../src/model/stateJson';
import { makeRandom } from '../support/syntheticSkin';

const meta = JSON.parse(
  readFileSync(new URL('../../public/models/default/model.json', import.meta.url), 'utf8'),
) as ModelMeta;
const params = new BodyParameters(meta);
const model: StateModel = { name: meta.name, names: params.names };
const sizes = snapshotSizes(params);
const rest: SharedState = { parameters: zeroSnapshot(sizes), level: 'base' };

function randomState(seed: number): SharedState {
  const random = makeRandom(seed);
  const parameters = zeroSnapshot(sizes);
  for (const group of SNAPSHOT_GROUPS) {
    const values = parameters[group];
    for (let i = 0; i < values.length; i++) values[i] = random() < 0.3 ? (random() - 0.5) * 3 : 0;
  }
  return { parameters, level: 'ultra' };
}

const fieldOf = (text: string) => {
  try {
    parseStateJson(text, model, rest);
  } catch (error) {
    if (error instanceof StateError) return error;
    throw error;
  }
  throw new Error('no error was thrown');
};

describe('body state JSON', () => {
  it('round-trips every float32 exactly on 200 seeded states, with the parameters by name', () => {
    for (let seed = 0; seed < 200; seed++) {
      const state = randomState(seed);
      const text = toStateJson(state, model);
      const back = parseStateJson(text, model, rest);
      expect(back.level).toBe('ultra');
      for (const group of SNAPSHOT_GROUPS)
        expect(back.parameters[group], `${group}, seed ${seed}`).toEqual(state.parameters[group]);
    }
    const file = JSON.parse(toStateJson(randomState(1), model));
    expect(Object.keys(file.attributes)).toEqual(meta.skeletalAttributes.map((a) => a.name));
    expect(Object.keys(file.expressions)).toEqual(meta.expressions);
    expect(Object.keys(file.joints)).toEqual(meta.joints.map((j) => j.name));
    expect(file).toMatchObject({ format: 'atlas-web-body', version: 1, model: meta.name, level: 'ultra' });
  });

  it('reads a hand-written file: names left out are zero', () => {
    const text = JSON.stringify({
      format: 'atlas-web-body',
      version: 1,
      model: meta.name,
      level: 'high',
      surface: new Array(sizes.surface).fill(0),
      skeleton: new Array(sizes.skeleton).fill(0),
      attributes: { 'scale.body': 0.2 },
      expressions: { jawOpen: 1 },
      joints: { 'upperarm01.L': [0, 0, 1.2] },
      translation: [0, 0, 0],
    });
    const { parameters, level } = parseStateJson(text, model, rest);
    expect(level).toBe('high');
    params.reset();
    params.setAttributeOffset('scale.body', 0.2);
    params.setExpression('jawOpen', 1);
    params.setJointRotation('upperarm01.L', [0, 0, 1.2]);
    const expected = takeSnapshot(params);
    for (const group of SNAPSHOT_GROUPS) expect(parameters[group], group).toEqual(expected[group]);
  });

  it('names the field of each problem', () => {
    const good = JSON.parse(toStateJson(randomState(3), model));
    const bad = (edit: (f: Record<string, unknown>) => void) => {
      const f = structuredClone(good);
      edit(f);
      return JSON.stringify(f);
    };
    expect(fieldOf('{"format": ').message).toMatch(/^not JSON/);
    expect(fieldOf('[1, 2]').message).toMatch(/expected a JSON object/);
    expect(fieldOf(bad((f) => (f.format = 'gltf'))).field).toBe('format');
    expect(fieldOf(bad((f) => (f.version = 2))).message).toMatch(/version: 2 is unknown/);
    expect(fieldOf(bad((f) => (f.model = 'smplx'))).message).toMatch(/model: the file is for model "smplx"/);
    expect(fieldOf(bad((f) => (f.colour = 'red'))).message).toMatch(/colour: unknown field/);
    expect(fieldOf(bad((f) => delete f.joints)).message).toMatch(/joints: missing/);
    expect(fieldOf(bad((f) => (f.level = 'max'))).field).toBe('level');
    expect(fieldOf(bad((f) => (f.surface = [1, 2]))).message).toMatch(/surface: 2 values, the model has 128/);
    expect(fieldOf(bad((f) => ((f.skeleton as unknown[])[4] = null))).message).toMatch(
      /skeleton\[4\]: null is not a number/,
    );
    expect(fieldOf(bad((f) => ((f.attributes as Record<string, unknown>)['scale.bodyy'] = 1))).field).toBe(
      'attributes["scale.bodyy"]',
    );
    expect(fieldOf(bad((f) => ((f.expressions as Record<string, unknown>).jawOpen = 'wide'))).field).toBe(
      'expressions["jawOpen"]',
    );
    expect(fieldOf(bad((f) => ((f.joints as Record<string, unknown>).head = [0, 1]))).message).toMatch(
      /joints\["head"\]: 2 values, the model has 3/,
    );
    expect(fieldOf(bad((f) => (f.translation = [0, 1e39, 0]))).message).toMatch(
      /translation\[1\]: 1e\+39 is not a finite float32/,
    );
    // JSON has no NaN: JSON.stringify writes null, and a number too large for a double parses as Infinity.
    expect(fieldOf(bad((f) => (f.translation = [0, Number.NaN, 0]))).field).toBe('translation[1]');
    expect(
      fieldOf(JSON.stringify(good).replace(/"translation":\[[^\]]*\]/, '"translation":[0,1e999,0]')).message,
    ).toMatch(/translation\[1\]: Infinity is not a finite float32/);
  });

  it("reads the Fit panel's saved fit as the panel applies it: the current translation and level stay", () => {
    const current = randomState(5);
    const fit = {
      format: 'atlas-web-fit',
      version: 1,
      parameters: {
        surface: [0.5, -0.25],
        expression: [0],
        skeleton: { coefficients: [1, 2, 3], attributeOffsets: new Array(sizes.attributeOffsets).fill(0) },
        pose: { rotations: [0.1, 0.2, 0.3], translation: [0.2, 0.1, -3] },
      },
      camera: { fovYDegrees: 50 },
    };
    const { parameters, level } = parseStateJson(JSON.stringify(fit), model, current);
    expect(level).toBe(current.level);
    expect(Array.from(parameters.translation)).toEqual(Array.from(current.parameters.translation));
    expect(Array.from(parameters.surface.subarray(0, 3))).toEqual([0.5, -0.25, 0]);
    expect(Array.from(parameters.skeleton.subarray(0, 4))).toEqual([1, 2, 3, 0]);
    expect(Array.from(parameters.rotations.subarray(0, 4))).toEqual([0.1, 0.2, 0.3, 0].map(Math.fround));
    fit.parameters.pose.rotations = new Array(sizes.rotations + 3).fill(0);
    expect(() => parseStateJson(JSON.stringify(fit), model, current)).toThrow(
      /parameters.pose.rotations: 240 values, the model has 237/,
    );
  });
});
