/**
 * The share-link codec: bit-exact round trips on seeded random states, rejection of every changed
 * character and every cut, and a clear error for each kind of bad token; CRC-32 against its check value.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BodyParameters, PARAMETER_LIMITS, ParameterError } from '../../src/model/BodyParameters';
import { crc32 } from '../../src/model/crc32';
import { LEVEL_NAMES } from '../../src/model/lod';
import type { ModelMeta } from '../../src/model/modelMeta';
import {
  applySnapshot,
  type ParameterSnapshot,
  SNAPSHOT_GROUPS,
  snapshotSizes,
  snapshotsEqual,
  takeSnapshot,
  zeroSnapshot,
} from '../../src/model/parameterSnapshot';
import { StateError } from '../../src/model/StateError';
import {
  decodeStateToken,
  encodeStateToken,
  fromBase64Url,
  type SharedState,
  toBase64Url,
} from '../../src/model/stateCodec';
import { makeRandom } from '../support/syntheticSkin';

const meta = JSON.parse(
  readFileSync(new URL('../../public/models/default/model.json', import.meta.url), 'utf8'),
) as ModelMeta;
const sizes = snapshotSizes(new BodyParameters(meta));

/**
 * A seeded random state: per group a random share of entries set (none, a few, all), each a random
 * finite float32 bit pattern (so subnormals, huge values and `-0` too) or an ordinary slider value.
 */
function randomState(random: () => number): SharedState {
  const parameters = zeroSnapshot(sizes);
  const word = new Uint32Array(1);
  const asFloat = new Float32Array(word.buffer);
  for (const group of SNAPSHOT_GROUPS) {
    const share = [0, 0.05, 0.5, 1][Math.floor(random() * 4)];
    const values = parameters[group];
    for (let i = 0; i < values.length; i++) {
      if (random() >= share) continue;
      if (random() < 0.5) {
        values[i] = (random() - 0.5) * 6;
        continue;
      }
      do word[0] = Math.floor(random() * 2 ** 32);
      while (!Number.isFinite(asFloat[0]));
      values[i] = asFloat[0];
    }
  }
  return { parameters, level: LEVEL_NAMES[Math.floor(random() * LEVEL_NAMES.length)] };
}

/** Whether every value of `state` lies inside BodyParameters' hard limits (PARAMETER_LIMITS). */
function withinLimits(state: SharedState): boolean {
  const p = state.parameters;
  const L = PARAMETER_LIMITS;
  const all = (a: Float32Array, ok: (v: number, i: number) => boolean) => a.every(ok);
  return (
    all(p.surface, (v) => Math.abs(v) <= L.surface) &&
    all(p.skeleton, (v) => Math.abs(v) <= L.skeleton) &&
    all(p.attributeOffsets, (v, i) => {
      const a = meta.skeletalAttributes[i];
      const w = a.max - a.min;
      return v >= a.min - w && v <= a.max + w;
    }) &&
    all(p.expression, (v) => v >= L.expression[0] && v <= L.expression[1]) &&
    all(p.rotations, (v) => Math.abs(v) <= L.rotation) &&
    all(p.translation, (v) => Math.abs(v) <= L.translation)
  );
}

/** `state` with every value past a hard limit redrawn inside it: in [0, 1) (every group takes it) or an attribute's range. */
function insideLimits(state: SharedState, random: () => number): SharedState {
  const parameters = structuredClone(state.parameters);
  const inside = { parameters, level: state.level };
  for (const group of SNAPSHOT_GROUPS) {
    const values = parameters[group];
    for (let i = 0; i < values.length; i++) {
      const probe = { parameters: zeroSnapshot(sizes), level: state.level };
      probe.parameters[group][i] = values[i];
      if (withinLimits(probe)) continue;
      const a = meta.skeletalAttributes[i];
      values[i] = Math.fround(group === 'attributeOffsets' ? a.min + random() * (a.max - a.min) : random());
    }
  }
  return inside;
}

/** The token's bytes with a correct CRC-32 recomputed after `edit`: a crafted, undamaged link. */
function craft(token: string, edit: (bytes: Uint8Array) => Uint8Array): string {
  const bytes = edit(fromBase64Url(token.slice(2)).slice(0, -4));
  const whole = new Uint8Array(bytes.length + 4);
  whole.set(bytes);
  new DataView(whole.buffer).setUint32(bytes.length, crc32(bytes), true);
  return `1.${toBase64Url(whole)}`;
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

describe('share-link codec', () => {
  it('CRC-32 gives the standard check value and base64url round-trips every length', () => {
    // The check value of CRC-32/ISO-HDLC (zlib, PNG) for the ASCII digits 1-9.
    expect(crc32(new TextEncoder().encode('123456789'))).toBe(0xcbf43926);
    const random = makeRandom(7);
    for (let n = 0; n < 40; n++) {
      const bytes = Uint8Array.from({ length: n }, () => Math.floor(random() * 256));
      const text = toBase64Url(bytes);
      expect(text).toBe(Buffer.from(bytes).toString('base64url'));
      expect(fromBase64Url(text)).toEqual(bytes);
    }
  });

  it('writes the bytes docs/sharing.md spells out, by hand: a sparse list and a dense bitmask', () => {
    const state: SharedState = { parameters: zeroSnapshot(sizes), level: 'high' };
    state.parameters.attributeOffsets[0] = 0.2; // scale.body
    state.parameters.attributeOffsets[9] = -1;
    state.parameters.translation.set([1, 2, 0]);
    // biome-ignore format: one line per field, as the doc's table lists them
    const body = [
      0x01, // level 1: high
      0x80, 0x01, 0x10, 0x4c, 0x34, 0xed, 0x01, 0x03, // sizes 128, 16, 76, 52, 237, 3 as LEB128
      0x00, 0x00, // surface, skeleton: no entries
      0x04, 0x00, 0x08, 0xcd, 0xcc, 0x4c, 0x3e, 0x00, 0x00, 0x80, 0xbf, // 2 listed: 0, then 9 (gap 8); 0.2f, -1f
      0x00, 0x00, // expression, rotations
      0x05, 0x03, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40, // 2 by mask 0b011 (1 byte for 3 entries): 1f, 2f
    ];
    const bytes = Uint8Array.from(body);
    const crc = crc32(bytes);
    const expected = Uint8Array.of(...body, crc & 0xff, (crc >>> 8) & 0xff, (crc >>> 16) & 0xff, crc >>> 24);
    expect(fromBase64Url(encodeStateToken(state).slice(2))).toEqual(expected);
    // The doc's example link.
    const one: SharedState = { parameters: zeroSnapshot(sizes), level: 'base' };
    one.parameters.attributeOffsets[0] = 0.2;
    expect(encodeStateToken(one)).toBe('1.AIABEEw07QEDAAACAM3MTD4AAAD8pP3Y');
  });

  it('round-trips 2,000 seeded random states bit for bit, through the token and through BodyParameters', () => {
    const random = makeRandom(14);
    const params = new BodyParameters(meta);
    let applied = 0;
    let refused = 0;
    for (let n = 0; n < 2000; n++) {
      const state = randomState(random);
      const token = encodeStateToken(state);
      const back = decodeStateToken(token, sizes);
      expect(back.level).toBe(state.level);
      expect(snapshotsEqual(back.parameters, state.parameters), `case ${n}: ${token}`).toBe(true);
      // Random bit patterns pass the link (it carries any float32) but not BodyParameters' hard limits:
      // such a state is refused whole and the parameters stay as they were; the same state with its
      // out-of-limit values redrawn inside them goes through bit for bit.
      const before = takeSnapshot(params);
      if (withinLimits(state)) {
        applySnapshot(params, back.parameters);
        expect(snapshotsEqual(takeSnapshot(params), state.parameters), `case ${n} in BodyParameters`).toBe(true);
        applied++;
        continue;
      }
      expect(() => applySnapshot(params, back.parameters), `case ${n}`).toThrow(ParameterError);
      expect(snapshotsEqual(takeSnapshot(params), before), `case ${n} changed the body`).toBe(true);
      refused++;
      const inside = insideLimits(state, random);
      applySnapshot(params, decodeStateToken(encodeStateToken(inside), sizes).parameters);
      expect(snapshotsEqual(takeSnapshot(params), inside.parameters), `case ${n} inside the limits`).toBe(true);
      applied++;
    }
    // Both paths ran many times (most random states hold some value past a limit).
    expect(applied).toBeGreaterThan(1000);
    expect(refused).toBeGreaterThan(500);
  });

  it('keeps -0 apart from 0 and zero groups cost one byte', () => {
    const state: SharedState = { parameters: zeroSnapshot(sizes), level: 'base' };
    const empty = encodeStateToken(state);
    // 1 level byte, 6 size varints (128, 237 take two bytes each: 8 bytes), 6 one-byte group headers, 4 CRC bytes.
    expect(fromBase64Url(empty.slice(2)).length).toBe(1 + 8 + 6 + 4);
    state.parameters.surface[5] = -0;
    const back = decodeStateToken(encodeStateToken(state), sizes).parameters.surface;
    expect(Object.is(back[5], -0)).toBe(true);
  });

  it('rejects every changed character and every cut of a link, and says which', () => {
    const random = makeRandom(99);
    for (let n = 0; n < 6; n++) {
      const token = encodeStateToken(randomState(random));
      const data = token.slice(2);
      for (let i = 0; i < data.length; i++) {
        const alphabet = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
        const other = alphabet[(alphabet.indexOf(data[i]) + 1 + Math.floor(random() * 63)) % 64];
        const changed = `1.${data.slice(0, i)}${other}${data.slice(i + 1)}`;
        expect(() => decodeStateToken(changed, sizes), `character ${i} of ${token}`).toThrow(StateError);
      }
      for (let cut = 0; cut < data.length; cut++) {
        const error = errorOf(() => decodeStateToken(`1.${data.slice(0, cut)}`, sizes));
        expect(error.message).toMatch(/cut short|no whole number of bytes|damaged/);
      }
    }
    const token = encodeStateToken(randomState(random));
    const flipped = `1.${token[2] === 'A' ? 'B' : 'A'}${token.slice(3)}`;
    expect(errorOf(() => decodeStateToken(flipped, sizes)).message).toMatch(/damaged/);
    expect(errorOf(() => decodeStateToken(token.slice(0, 40), sizes)).message).toMatch(/cut short/);
  });

  it('names the problem: version, not base64url, other model, index out of range, NaN, trailing bytes', () => {
    const state: SharedState = { parameters: zeroSnapshot(sizes), level: 'high' };
    state.parameters.expression[3] = 0.5;
    const token = encodeStateToken(state);
    expect(errorOf(() => decodeStateToken('hello', sizes)).message).toMatch(/not a body state/);
    expect(errorOf(() => decodeStateToken(`3.${token.slice(2)}`, sizes)).message).toMatch(
      /state version "3" is unknown; this app reads versions 1 and 2/,
    );
    expect(errorOf(() => decodeStateToken(`1.${token.slice(2, 10)}*${token.slice(11)}`, sizes)).message).toMatch(
      /character "\*" at 8 is not base64url/,
    );
    const other = { ...sizes, expression: 51 };
    expect(errorOf(() => decodeStateToken(token, other)).message).toMatch(/another model/);
    // The expression group's header sits after the level, the sizes and three empty groups.
    const at = 1 + 8 + 3;
    const header = fromBase64Url(token.slice(2))[at];
    expect(header).toBe(2); // one entry, index list
    const outOfRange = craft(token, (b) => {
      const c = Uint8Array.from(b);
      c[at + 1] = 60; // index gap 60: past the 52 expressions
      return c;
    });
    expect(errorOf(() => decodeStateToken(outOfRange, sizes)).message).toMatch(/index 60 is out of range/);
    const nan = craft(token, (b) => {
      const c = Uint8Array.from(b);
      new DataView(c.buffer).setUint32(at + 2, 0x7fc00000, true);
      return c;
    });
    const nanError = errorOf(() => decodeStateToken(nan, sizes));
    expect(nanError.field).toBe('expression[3]');
    expect(nanError.message).toMatch(/NaN is not a finite number/);
    const level = craft(token, (b) => Uint8Array.of(7, ...b.subarray(1)));
    expect(errorOf(() => decodeStateToken(level, sizes)).message).toMatch(/level 7 is unknown/);
    const longer = craft(token, (b) => Uint8Array.of(...b, 0));
    expect(errorOf(() => decodeStateToken(longer, sizes)).message).toMatch(/1 bytes too many/);
  });

  it('applying a snapshot of the wrong size changes nothing', () => {
    const params = new BodyParameters(meta);
    params.setSurface(0, 1);
    const before = takeSnapshot(params);
    const bad: ParameterSnapshot = { ...zeroSnapshot(sizes), rotations: new Float32Array(3) };
    expect(() => applySnapshot(params, bad)).toThrow(/rotations: 3 values, the model has 237/);
    const nan = zeroSnapshot(sizes);
    nan.skeleton[2] = Number.NaN;
    expect(() => applySnapshot(params, nan)).toThrow(/not a finite number/);
    expect(snapshotsEqual(takeSnapshot(params), before)).toBe(true);
  });
});

describe('share-link length (the figures in docs/sharing.md)', () => {
  const hashLength = (parameters: ParameterSnapshot) => `#s=${encodeStateToken({ parameters, level: 'base' })}`.length;

  it('10 sliders moved, a body from the priors (as a fit gives), every value non-zero', () => {
    const ten = zeroSnapshot(sizes);
    const names = new BodyParameters(meta).names;
    for (const [k, name] of ['scale.body', 'scale.head', 'length.upperleg.L', 'length.upperleg.R'].entries()) {
      ten.attributeOffsets[names.attribute.indexOf(name)] = [0.2, -0.1, 0.03, 0.03][k];
    }
    ten.surface.set([1.25, -0.5, 0.75]);
    ten.skeleton.set([0.8, -1.1]);
    ten.expression[names.expression.indexOf('jawOpen')] = 0.35;
    const prior = JSON.parse(
      readFileSync(new URL('../fixtures/fit-renders/render-900.json', import.meta.url), 'utf8'),
    ).parameters;
    const sampled = zeroSnapshot(sizes);
    sampled.surface.set(prior.surface);
    sampled.skeleton.set(prior.skeleton.coefficients);
    sampled.expression.set(prior.expression);
    sampled.rotations.set(prior.pose.rotations);
    sampled.translation.set(prior.pose.translation);
    const full = zeroSnapshot(sizes);
    for (const group of SNAPSHOT_GROUPS) full[group].fill(0.5);
    const lengths = [hashLength(zeroSnapshot(sizes)), hashLength(ten), hashLength(sampled), hashLength(full)];
    // Characters of `#s=1.…` (the rest body's link is never written: the hash is then empty). Exact: the
    // encoding is deterministic, and docs/sharing.md quotes these.
    expect(lengths).toEqual([31, 97, 1511, 2853]);
  });
});
