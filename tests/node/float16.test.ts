import { readFileSync } from 'node:fs';
import { gunzipSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { decodeHalf, halfToFloat, parseSafetensors, tensorValues } from '../../src/model/safetensors';
import { writeSafetensors } from '../support/writeSafetensors';

// numpy's float16 -> float32 of every bit pattern 0x0000..0xffff (tools/make_float16_fixture.py).
const numpyValues = () => {
  const bytes = gunzipSync(readFileSync(new URL('../fixtures/float16/halves.f32.gz', import.meta.url)));
  return new Float32Array(bytes.buffer, bytes.byteOffset, bytes.byteLength / 4);
};

const allPatterns = () => Uint16Array.from({ length: 65536 }, (_, h) => h);

/** Object.is-equality, except that any NaN matches any NaN (payloads are not kept). */
function mismatches(got: Float32Array, want: Float32Array): number[] {
  const bad: number[] = [];
  for (let i = 0; i < want.length; i++) {
    const same = Number.isNaN(want[i]) ? Number.isNaN(got[i]) : Object.is(got[i], want[i]);
    if (!same) bad.push(i);
  }
  return bad;
}

describe('float16 decoding', () => {
  it('matches numpy on all 65,536 bit patterns (subnormals, ±0, ±inf, NaN included)', () => {
    const want = numpyValues();
    expect(want.length).toBe(65536);
    const got = decodeHalf(allPatterns());
    expect(mismatches(got, want)).toEqual([]);
    // The per-value function agrees with the table it fills.
    expect(mismatches(Float32Array.from(allPatterns(), halfToFloat), want)).toEqual([]);
    // The special classes are all there, so the comparison above covers them.
    expect(Object.is(got[0x8000], -0)).toBe(true);
    expect(got[0x0001]).toBe(2 ** -24);
    expect(got[0x03ff]).toBe(1023 * 2 ** -24);
    expect(got[0x7bff]).toBe(65504);
    expect(got[0xfc00]).toBe(Number.NEGATIVE_INFINITY);
    expect(Number.isNaN(got[0x7c01]) && Number.isNaN(got[0xfe00])).toBe(true);
  });

  it('round-trips a F16 tensor through a safetensors file to the float32 values', () => {
    const want = numpyValues();
    // Every 7th pattern, finite ones only: what a basis tensor can hold.
    const bits = allPatterns().filter((h, i) => i % 7 === 0 && Number.isFinite(want[h]));
    const file = writeSafetensors({ basis: { dtype: 'F16', shape: [bits.length], data: bits } });
    const t = parseSafetensors('bases.safetensors', file).get('basis');
    if (!t) throw new Error('missing basis');
    const values = tensorValues('bases.safetensors', 'basis', t);
    expect(values).toBeInstanceOf(Float32Array);
    expect(
      mismatches(
        values as Float32Array,
        Float32Array.from(bits, (h) => want[h]),
      ),
    ).toEqual([]);
  });

  it('reads F16 data at an odd 2-byte offset (copies rather than misaligned views)', () => {
    const file = writeSafetensors({
      a: { dtype: 'U16', shape: [1], data: new Uint16Array([7]) },
      h: { dtype: 'F16', shape: [2], data: new Uint16Array([0x3c00, 0xbc00]) },
    });
    const t = parseSafetensors('x.safetensors', file).get('h');
    if (!t) throw new Error('missing h');
    expect(Array.from(tensorValues('x', 'h', t))).toEqual([1, -1]);
  });
});
