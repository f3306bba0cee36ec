import { describe, expect, it } from 'vitest';
import blendShader from '../../shaders/blend_add.wgsl?raw';
import correctiveShader from '../../shaders/corrective_add.wgsl?raw';
import faceNormalsShader from '../../shaders/face_normals.wgsl?raw';
import normalsShader from '../../shaders/quad_normals.wgsl?raw';
import skinShader from '../../shaders/skin_lbs.wgsl?raw';
import subdivideShader from '../../shaders/subdivide.wgsl?raw';
import {
  BLEND_PARAMS_BYTES,
  CORRECTIVE_PARAMS_BYTES,
  FACE_NORMALS_PARAMS_BYTES,
  NORMALS_PARAMS_BYTES,
  packBlendParams,
  packCorrectiveParams,
  packFaceNormalsParams,
  packNormalsParams,
  packSkinParams,
  packSubdivideParams,
  SKIN_PARAMS_BYTES,
  SUBDIVIDE_PARAMS_BYTES,
} from '../../src/gpu/layouts';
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

  it('SubdivideParams and NormalsParams pack to their WGSL sizes', () => {
    expect(wgslStructSize(subdivideShader, 'SubdivideParams')).toBe(SUBDIVIDE_PARAMS_BYTES);
    expect(new Uint32Array(packSubdivideParams({ rowCount: 53514 }))[0]).toBe(53514);
    expect(packSubdivideParams({ rowCount: 1 }).byteLength).toBe(SUBDIVIDE_PARAMS_BYTES);
    expect(wgslStructSize(normalsShader, 'NormalsParams')).toBe(NORMALS_PARAMS_BYTES);
    expect(new Uint32Array(packNormalsParams({ renderCount: 13380 }))[0]).toBe(13380);
    expect(packNormalsParams({ renderCount: 1 }).byteLength).toBe(NORMALS_PARAMS_BYTES);
  });

  it('CorrectiveParams packs to its WGSL size', () => {
    expect(wgslStructSize(correctiveShader, 'CorrectiveParams')).toBe(CORRECTIVE_PARAMS_BYTES);
    const words = new Uint32Array(packCorrectiveParams({ touchedCount: 9000, paddedWidth: 24 }));
    expect(Array.from(words)).toEqual([9000, 24, 0, 0]);
    expect(() => packCorrectiveParams({ touchedCount: 1, paddedWidth: 6 })).toThrow(/multiple of 4/);
  });

  it('BlendParams packs to its WGSL size', () => {
    expect(wgslStructSize(blendShader, 'BlendParams')).toBe(BLEND_PARAMS_BYTES);
    const bytes = packBlendParams({ rowCount: 13380, coefficientSlots: 128 });
    expect(bytes.byteLength).toBe(BLEND_PARAMS_BYTES);
    expect(Array.from(new Uint32Array(bytes))).toEqual([13380, 128, 0, 0]);
    expect(() => packBlendParams({ rowCount: 1, coefficientSlots: 7 })).toThrow(/multiple of 4/);
  });

  it('FaceNormalsParams packs to its WGSL size', () => {
    expect(wgslStructSize(faceNormalsShader, 'FaceNormalsParams')).toBe(FACE_NORMALS_PARAMS_BYTES);
    expect(new Uint32Array(packFaceNormalsParams({ faceCount: 13518 }))[0]).toBe(13518);
    expect(packFaceNormalsParams({ faceCount: 1 }).byteLength).toBe(FACE_NORMALS_PARAMS_BYTES);
  });
});
