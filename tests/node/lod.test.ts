import { describe, expect, it } from 'vitest';
import { catmullClarkStep } from '../../src/model/catmullClark';
import { buildDetailLevels, subdivideInfluences } from '../../src/model/lod';

function strip(n: number) {
  // A closed tube of n rings × 4 around the Y axis, vertex ring i bound to joint i.
  const positions: number[] = [];
  const quads: number[] = [];
  for (let i = 0; i < n; i++)
    for (let k = 0; k < 4; k++) positions.push(Math.cos((k * Math.PI) / 2), i, Math.sin((k * Math.PI) / 2));
  for (let i = 0; i < n - 1; i++) {
    for (let k = 0; k < 4; k++) {
      const a = i * 4 + k;
      const b = i * 4 + ((k + 1) % 4);
      quads.push(a, b, b + 4, a + 4);
    }
  }
  const V = n * 4;
  const joints = new Uint8Array(V * 8);
  const weights = new Float32Array(V * 8);
  for (let v = 0; v < V; v++) {
    joints[v * 8] = Math.floor(v / 4);
    weights[v * 8] = 1;
  }
  const q = Uint32Array.from(quads);
  return {
    mesh: { vertexCount: V, quads: q, uvQuads: q.slice(), uvs: new Float32Array(V * 2) },
    influences: { joints, weights, jointCount: n },
  };
}

describe('levels of detail', () => {
  it('blends skin weights through the stencil and keeps them normalised', () => {
    const { mesh, influences } = strip(5);
    const { stencil } = catmullClarkStep(mesh);
    const fine = subdivideInfluences(stencil, influences);
    for (let r = 0; r < stencil.rowCount; r++) {
      let s = 0;
      for (let i = 0; i < 8; i++) s += fine.weights[r * 8 + i];
      expect(s).toBeCloseTo(1, 6);
    }
    // An edge point between rings 1 and 2 (interior) takes half of each.
    const V = mesh.vertexCount;
    const F = mesh.quads.length / 4;
    const midEdge = Array.from({ length: stencil.rowCount }, (_, r) => r).find((r) => {
      if (r < V || r >= V + stencil.rowCount - V - F) return false;
      const w = Array.from(fine.weights.subarray(r * 8, r * 8 + 2));
      return Math.abs(w[0] - 0.5) < 1e-6 && Math.abs(w[1] - 0.5) < 1e-6;
    });
    expect(midEdge).toBeDefined();
  });

  it('keeps the 8 largest weights where more joints contribute', () => {
    const { stencil } = catmullClarkStep(strip(3).mesh);
    // Every coarse vertex gets 8 distinct joints; fine vertices then see up to 24 and keep 8.
    const V = stencil.colCount;
    const joints = new Uint8Array(V * 8);
    const weights = new Float32Array(V * 8);
    for (let v = 0; v < V; v++) {
      for (let i = 0; i < 8; i++) {
        joints[v * 8 + i] = (v * 8 + i) % 30;
        weights[v * 8 + i] = (i + 1) / 36;
      }
    }
    const fine = subdivideInfluences(stencil, { joints, weights, jointCount: 30 });
    for (let r = 0; r < stencil.rowCount; r++) {
      const w = Array.from(fine.weights.subarray(r * 8, r * 8 + 8));
      expect(w.every((x, i) => i === 0 || x <= w[i - 1])).toBe(true);
    }
  });

  it('builds base, high and ultra with their own meshes and weights', () => {
    const { mesh, influences } = strip(4);
    const levels = buildDetailLevels(mesh, influences, 'ultra');
    expect(levels.map((l) => l.name)).toEqual(['base', 'high', 'ultra']);
    expect(levels[2].influences.joints.length).toBe(levels[2].mesh.vertexCount * 8);
    expect(levels[2].stencil?.colCount).toBe(levels[1].mesh.vertexCount);
    expect(levels[1].render.index.length).toBe((levels[1].mesh.quads.length / 4) * 6);
  });
});
