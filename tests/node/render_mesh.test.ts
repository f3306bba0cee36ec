import { describe, expect, it } from 'vitest';
import { buildRenderMesh } from '../../src/model/renderMesh';

describe('render mesh', () => {
  it('splits a vertex where its faces give it different uvs, and only there', () => {
    // Two quads sharing edge 1-4; the shared vertices 1 and 4 have a uv seam in face 2.
    const quads = new Uint32Array([0, 1, 4, 3, 1, 2, 5, 4]);
    const uvQuads = new Uint32Array([0, 1, 4, 3, 6, 2, 5, 7]);
    const uvs = new Float32Array([0, 0, 0.5, 0, 1, 0, 0, 1, 0.5, 1, 1, 1, 0.6, 0, 0.6, 1]);
    const r = buildRenderMesh({ vertexCount: 6, quads, uvQuads, uvs });
    expect(Array.from(r.renderVertices)).toEqual([0, 1, 4, 3, 1, 2, 5, 4]);
    expect(Array.from(r.uvs.subarray(8, 10))).toEqual([0.6000000238418579, 0]);
    expect(Array.from(r.index)).toEqual([0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7]);
    const joined = buildRenderMesh({ vertexCount: 6, quads, uvQuads: quads.slice(), uvs: new Float32Array(12) });
    expect(joined.renderVertices.length).toBe(6);
  });
});
