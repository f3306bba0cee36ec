import { describe, expect, it } from 'vitest';
import skinShader from '../../shaders/skin_lbs.wgsl?raw';
import { packSkinParams, SKIN_PARAMS_BYTES } from '../../src/gpu/layouts';
import { wgslStructSize } from '../support/wgslLayout';

describe('WGSL struct layouts', () => {
  it('the layout rules give the WGSL spec sizes', () => {
    const src =
      'struct A { a: f32, b: vec3<f32> } struct B { m: mat4x4<f32>, x: u32, y: vec2<f32> } struct C { a: A, n: array<vec3f, 2> }';
    expect(wgslStructSize(src, 'A')).toBe(32);
    expect(wgslStructSize(src, 'B')).toBe(80);
    expect(wgslStructSize(src, 'C')).toBe(64);
  });

  it('SkinParams packs to the size skin_lbs.wgsl declares', () => {
    expect(wgslStructSize(skinShader, 'SkinParams')).toBe(SKIN_PARAMS_BYTES);
    const bytes = packSkinParams({ vertexCount: 13380, jointCount: 77 });
    expect(bytes.byteLength).toBe(SKIN_PARAMS_BYTES);
    expect(Array.from(new Uint32Array(bytes))).toEqual([13380, 77, 0, 0]);
  });
});
