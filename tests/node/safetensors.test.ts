import { describe, expect, it } from 'vitest';
import { halfToFloat, ModelFormatError, parseSafetensors, tensorValues } from '../../src/model/safetensors';
import { writeSafetensors } from '../support/writeSafetensors';

const file = () =>
  writeSafetensors({
    a: { dtype: 'F32', shape: [2, 3], data: new Float32Array([1, 2, 3, 4, 5, 6]) },
    h: { dtype: 'F16', shape: [3], data: new Uint16Array([0x3c00, 0xc000, 0x3555]) },
    i: { dtype: 'U8', shape: [5], data: new Uint8Array([1, 2, 3, 4, 5]) },
  });

describe('safetensors reader', () => {
  it('reads tensors with their dtypes and shapes', () => {
    const t = parseSafetensors('x.safetensors', file());
    expect([...t.keys()]).toEqual(['a', 'h', 'i']);
    const a = t.get('a');
    if (!a) throw new Error('missing a');
    expect(a.shape).toEqual([2, 3]);
    expect(Array.from(tensorValues('x', 'a', a))).toEqual([1, 2, 3, 4, 5, 6]);
    const h = t.get('h');
    if (!h) throw new Error('missing h');
    const hv = tensorValues('x', 'h', h);
    expect(hv[0]).toBe(1);
    expect(hv[1]).toBe(-2);
    // 0x3555 is 1365/4096, the half float nearest 1/3.
    expect(hv[2]).toBe(1365 / 4096);
  });

  it('converts half floats including subnormals and infinities', () => {
    expect(halfToFloat(0x0001)).toBe(2 ** -24);
    expect(halfToFloat(0x7c00)).toBe(Number.POSITIVE_INFINITY);
    expect(halfToFloat(0x7e00)).toBeNaN();
    expect(halfToFloat(0x8000)).toBe(-0);
  });

  it('names the file and field of a truncated file', () => {
    const whole = file();
    const cut = whole.slice(0, whole.byteLength - 3);
    expect(() => parseSafetensors('base.safetensors', cut)).toThrow(ModelFormatError);
    expect(() => parseSafetensors('base.safetensors', cut)).toThrow(/base\.safetensors: i: .*truncated/);
    expect(() => parseSafetensors('base.safetensors', whole.slice(0, 20))).toThrow(
      /base\.safetensors: header: .*truncated/,
    );
    expect(() => parseSafetensors('base.safetensors', new ArrayBuffer(3))).toThrow(/too short/);
  });

  it('rejects a corrupt header, a wrong byte count and an unknown dtype', () => {
    const bytes = new Uint8Array(file());
    const bad = bytes.slice();
    bad[9] = '!'.charCodeAt(0);
    expect(() => parseSafetensors('m.safetensors', bad.buffer)).toThrow(/header: is not valid JSON/);
    const wrongSize = writeSafetensors({ a: { dtype: 'F32', shape: [4], data: new Float32Array(3) } });
    expect(() => parseSafetensors('m.safetensors', wrongSize)).toThrow(/a: holds 12 bytes but F32\[4\] needs 16/);
    const weird = writeSafetensors({ a: { dtype: 'C64', shape: [1], data: new Float32Array(2) } });
    expect(() => parseSafetensors('m.safetensors', weird)).toThrow(/a: unsupported dtype "C64"/);
  });
});
