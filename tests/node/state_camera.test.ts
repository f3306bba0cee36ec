/**
 * The camera in the share link and the body state file: an optional part, bit-exact round trips, old
 * links and files (without it) still read as before, and a clear error for each bad camera.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BodyParameters } from '../../src/model/BodyParameters';
import { crc32 } from '../../src/model/crc32';
import type { ModelMeta } from '../../src/model/modelMeta';
import { snapshotSizes, snapshotsEqual, zeroSnapshot } from '../../src/model/parameterSnapshot';
import { StateError } from '../../src/model/StateError';
import {
  type CameraView,
  decodeStateToken,
  encodeStateToken,
  fromBase64Url,
  type SharedState,
  toBase64Url,
} from '../../src/model/stateCodec';
import { parseStateJson, type StateModel, toStateJson } from '../../src/model/stateJson';
import { makeRandom } from '../support/syntheticSkin';

const meta = JSON.parse(
  readFileSync(new URL('../../public/models/default/model.json', import.meta.url), 'utf8'),
) as ModelMeta;
const params = new BodyParameters(meta);
const sizes = snapshotSizes(params);
const model: StateModel = { name: meta.name, names: params.names };

/** A state with a few parameters set and, if given, a camera. */
function stateWith(camera?: CameraView): SharedState {
  const parameters = zeroSnapshot(sizes);
  parameters.attributeOffsets[0] = 0.2;
  parameters.expression[3] = 0.5;
  return { parameters, level: 'high', ...(camera ? { camera } : {}) };
}

/** A seeded camera: a float32 position on a sphere about a float32 target near the body. */
function randomCamera(random: () => number): CameraView {
  const f = (v: number) => Math.fround(v);
  const target: [number, number, number] = [f(random() - 0.5), f(random() * 1.8), f(random() - 0.5)];
  const [azimuth, elevation, distance] = [random() * 2 * Math.PI, (random() - 0.3) * 1.5, 0.3 + random() * 8];
  const position: [number, number, number] = [
    f(target[0] + distance * Math.cos(elevation) * Math.sin(azimuth)),
    f(target[1] + distance * Math.sin(elevation)),
    f(target[2] + distance * Math.cos(elevation) * Math.cos(azimuth)),
  ];
  return { position, target };
}

/** A version-2 token's bytes edited (before the CRC) and the CRC recomputed: a crafted, undamaged link. */
function craft(token: string, edit: (bytes: Uint8Array) => Uint8Array): string {
  const bytes = edit(fromBase64Url(token.slice(2)).slice(0, -4));
  const whole = new Uint8Array(bytes.length + 4);
  whole.set(bytes);
  new DataView(whole.buffer).setUint32(bytes.length, crc32(bytes), true);
  return `${token[0]}.${toBase64Url(whole)}`;
}

const errorOf = (f: () => unknown): StateError => {
  try {
    f();
  } catch (error) {
    if (error instanceof StateError) return error;
    throw error;
  }
  throw new Error('no error was thrown');
};

describe('the camera in the share link', () => {
  it('round-trips 500 seeded cameras bit for bit; the body comes back as it was', () => {
    const random = makeRandom(14);
    for (let n = 0; n < 500; n++) {
      const camera = randomCamera(random);
      const state = stateWith(camera);
      const token = encodeStateToken(state);
      expect(token.startsWith('2.')).toBe(true);
      const back = decodeStateToken(token, sizes);
      expect(back.camera).toEqual(camera);
      expect(snapshotsEqual(back.parameters, state.parameters)).toBe(true);
      expect(back.level).toBe('high');
    }
  });

  it('a state without a camera is written as version 1, as before; old links still load', () => {
    const token = encodeStateToken(stateWith());
    expect(token.startsWith('1.')).toBe(true);
    expect(decodeStateToken(token, sizes).camera).toBeUndefined();
    // docs/sharing.md's example link, written before the camera existed: scale.body 0.2 at base.
    const old = decodeStateToken('1.AIABEEw07QEDAAACAM3MTD4AAAD8pP3Y', sizes);
    expect(old.camera).toBeUndefined();
    expect(old.parameters.attributeOffsets[0]).toBe(Math.fround(0.2));
    // The camera costs 25 bytes (a flags byte, six float32s): 33 or 34 more characters.
    const camera: CameraView = { position: [0.5, 1.2, 2.8], target: [0, 0.9, 0] };
    const longer = encodeStateToken(stateWith(camera)).length - token.length;
    console.log(`the camera adds ${longer} characters to the link`);
    expect(longer).toBeGreaterThanOrEqual(33);
    expect(longer).toBeLessThanOrEqual(34);
  });

  it('names each bad camera: NaN, out of range, looking at itself, unknown parts, cut short, trailing bytes', () => {
    const token = encodeStateToken(stateWith({ position: [0, 1, 3], target: [0, 1, 0] }));
    const tail = fromBase64Url(token.slice(2)).length - 4;
    const setFloat = (index: number, value: number) =>
      craft(token, (b) => {
        const out = b.slice();
        new DataView(out.buffer).setFloat32(tail - 24 + index * 4, value, true);
        return out;
      });
    expect(errorOf(() => decodeStateToken(setFloat(1, Number.NaN), sizes)).message).toMatch(
      /^camera\.position\[1\]: NaN is not a coordinate within ±1000 m/,
    );
    expect(errorOf(() => decodeStateToken(setFloat(5, 1e6), sizes)).message).toMatch(/^camera\.target\[2\]: 1000000/);
    expect(errorOf(() => decodeStateToken(setFloat(2, 0), sizes)).message).toMatch(
      /^camera: the camera is where it looks/,
    );
    const flags = craft(token, (b) => {
      const out = b.slice();
      out[tail - 25] = 3;
      return out;
    });
    expect(errorOf(() => decodeStateToken(flags, sizes)).message).toMatch(/optional parts 3 are unknown/);
    const cut = craft(token, (b) => b.slice(0, -8));
    expect(errorOf(() => decodeStateToken(cut, sizes)).message).toMatch(/cut short/);
    const extra = craft(token, (b) => Uint8Array.of(...b, 0));
    expect(errorOf(() => decodeStateToken(extra, sizes)).message).toMatch(/1 bytes too many/);
    // A version-1 token carries no optional part: a camera's bytes there are bytes too many.
    expect(errorOf(() => decodeStateToken(`1.${token.slice(2)}`, sizes)).message).toMatch(/too many|damaged/);
  });
});

describe('the camera in the body state file', () => {
  it('round-trips bit for bit; a file without it (as older ones are) loads without one', () => {
    const random = makeRandom(15);
    for (let n = 0; n < 100; n++) {
      const camera = randomCamera(random);
      const back = parseStateJson(toStateJson(stateWith(camera), model), model, stateWith());
      expect(back.camera).toEqual(camera);
    }
    const text = toStateJson(stateWith(), model);
    expect(JSON.parse(text).camera).toBeUndefined();
    expect(parseStateJson(text, model, stateWith()).camera).toBeUndefined();
  });

  it('names the field of a bad camera and loads nothing', () => {
    const file = JSON.parse(toStateJson(stateWith({ position: [0, 1, 3], target: [0, 1, 0] }), model));
    const bad = (camera: unknown) => {
      const text = JSON.stringify({ ...file, camera });
      try {
        parseStateJson(text, model, stateWith());
      } catch (error) {
        if (error instanceof StateError) return error.message;
        throw error;
      }
      return 'loaded';
    };
    expect(bad([1, 2, 3])).toMatch(/^camera: must be an object with position and target/);
    expect(bad({ position: [0, 1, 3] })).toMatch(/^camera\.target: must be an array of numbers/);
    expect(bad({ position: [0, 1], target: [0, 1, 0] })).toMatch(/^camera\.position: 2 values, the model has 3/);
    expect(bad({ position: [0, 'up', 3], target: [0, 1, 0] })).toMatch(/^camera\.position\[1\]: "up" is not a number/);
    expect(bad({ position: [0, 1, 3], target: [0, 1, 0], fov: 35 })).toMatch(/^camera\.fov: unknown field/);
    expect(bad({ position: [0, 1, 0], target: [0, 1, 0] })).toMatch(/^camera: the camera is where it looks/);
    expect(bad({ position: [0, 1, 3e4], target: [0, 1, 0] })).toMatch(
      /^camera\.position\[2\]: 30000 is not a coordinate/,
    );
  });
});
