import { describe, expect, it } from 'vitest';
import { catmullClarkStep, type QuadMesh } from '../../src/model/catmullClark';
import { referenceSubdivide } from '../support/meshFixtures';

/** A cube of side 2 centred at the origin, quads counter-clockwise seen from outside. */
function cube(): { mesh: QuadMesh; positions: Float32Array } {
  const positions = new Float32Array([
    -1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1,
  ]);
  const quads = new Uint32Array([0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 2, 3, 7, 6, 1, 2, 6, 5, 0, 4, 7, 3]);
  const uvs = new Float32Array(8 * 2);
  return { mesh: { vertexCount: 8, quads, uvQuads: quads.slice(), uvs }, positions };
}

/** An open n×n grid in the XY plane (a mesh with a boundary). */
function grid(n: number): { mesh: QuadMesh; positions: Float32Array } {
  const positions = new Float32Array((n + 1) ** 2 * 3);
  const uvs = new Float32Array((n + 1) ** 2 * 2);
  for (let i = 0; i <= n; i++) {
    for (let j = 0; j <= n; j++) {
      positions.set([j, i, 0], (i * (n + 1) + j) * 3);
      uvs.set([j / n, i / n], (i * (n + 1) + j) * 2);
    }
  }
  const quads = new Uint32Array(n * n * 4);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const a = i * (n + 1) + j;
      quads.set([a, a + 1, a + n + 2, a + n + 1], (i * n + j) * 4);
    }
  }
  return { mesh: { vertexCount: (n + 1) ** 2, quads, uvQuads: quads.slice(), uvs }, positions };
}

describe('Catmull-Clark stencils', () => {
  it('counts V + E + F vertices and 4F quads', () => {
    const { mesh } = cube();
    const step = catmullClarkStep(mesh);
    expect(step.mesh.vertexCount).toBe(8 + 6 + 12);
    expect(step.mesh.quads.length).toBe(6 * 4 * 4);
    const again = catmullClarkStep(step.mesh);
    expect(again.mesh.vertexCount).toBe(26 + 24 + 48);
  });

  it('moves a cube corner to 5/9 and keeps every row an affine combination', () => {
    const { mesh, positions } = cube();
    const { stencil } = catmullClarkStep(mesh);
    const fine = referenceSubdivide(stencil, positions);
    // Measured 5.2e-9 (the stencil's weights are f32); 10x margin.
    for (let a = 0; a < 3; a++) expect(Math.abs(fine[6 * 3 + a] - 5 / 9)).toBeLessThan(5e-8);
    // Face point of face 1 (z = +1), after the 12 edge points, is its centre.
    expect(Array.from(fine.subarray((8 + 12 + 1) * 3, (8 + 12 + 1) * 3 + 3))).toEqual([0, 0, 1]);
    for (let r = 0; r < stencil.rowCount; r++) {
      let sum = 0;
      for (let k = stencil.rowOffsets[r]; k < stencil.rowOffsets[r + 1]; k++) sum += stencil.weights[k];
      // Measured 5.6e-9 at worst (f32 weights); 10x margin.
      expect(Math.abs(sum - 1)).toBeLessThan(5e-8);
    }
  });

  it('gives each child face its corner, edge points and the parent face centre', () => {
    const { mesh, positions } = cube();
    const step = catmullClarkStep(mesh);
    const fine = referenceSubdivide(step.stencil, positions);
    const p = (i: number) => [fine[i * 3], fine[i * 3 + 1], fine[i * 3 + 2]];
    for (let f = 0; f < 6; f++) {
      const centre = [0, 1, 2].map(
        (a) => [0, 1, 2, 3].reduce((s, k) => s + positions[mesh.quads[f * 4 + k] * 3 + a], 0) / 4,
      );
      for (let c = 0; c < 4; c++) {
        const child = step.mesh.quads.subarray((f * 4 + c) * 4, (f * 4 + c) * 4 + 4);
        expect(child[0]).toBe(mesh.quads[f * 4 + c]);
        const got = p(child[2]);
        // Exact: the face point's weights are 1/4 and the corners whole numbers.
        for (let a = 0; a < 3; a++) expect(got[a]).toBe(centre[a]);
        // The edge points lie on the cube's edge midplane: |coordinate| = 3/4 on two axes for an edge
        // point, exactly (dyadic weights).
        for (const e of [child[1], child[3]]) expect(p(e).filter((x) => Math.abs(x) === 0.75).length).toBe(2);
      }
    }
  });

  it('reproduces a flat grid with its boundary and keeps the boundary on the boundary', () => {
    const { mesh, positions } = grid(4);
    const step = catmullClarkStep(mesh);
    const fine = referenceSubdivide(step.stencil, positions);
    for (let v = 0; v < step.mesh.vertexCount; v++) {
      expect(fine[v * 3 + 2]).toBe(0);
      expect(fine[v * 3]).toBeGreaterThanOrEqual(0);
      expect(fine[v * 3]).toBeLessThanOrEqual(4);
    }
    // A corner has two boundary neighbours: (v_prev + 6v + v_next)/8 pulls it inwards.
    expect(fine[0]).toBe(0.125);
    expect(fine[1]).toBe(0.125);
    // Shared edges share their midpoint uv: (4+1)^2 corners + 16 centres + 40 edge midpoints.
    expect(step.mesh.uvs.length / 2).toBe(25 + 16 + 40);
  });

  it('refuses a non-manifold edge', () => {
    const quads = new Uint32Array([0, 1, 2, 3, 1, 0, 4, 5, 0, 1, 6, 7]);
    const mesh = { vertexCount: 8, quads, uvQuads: quads.slice(), uvs: new Float32Array(16) };
    expect(() => catmullClarkStep(mesh)).toThrow(/non-manifold/);
  });
});
