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
      // Measured 0 (the stencil's weights are dyadic); one f32 step at 1 allowed.
      expect(Math.abs(s - 1)).toBeLessThan(1.2e-7);
    }
    // An edge point between rings 1 and 2 (interior) takes half of each.
    const V = mesh.vertexCount;
    const F = mesh.quads.length / 4;
    const midEdge = Array.from({ length: stencil.rowCount }, (_, r) => r).find((r) => {
      if (r < V || r >= V + stencil.rowCount - V - F) return false;
      const w = Array.from(fine.weights.subarray(r * 8, r * 8 + 2));
      // Exactly half: the stencil's edge weights are dyadic.
      return w[0] === 0.5 && w[1] === 0.5;
    });
    expect(midEdge).toBeDefined();
  });

  it('keeps the 8 joints of largest blended weight, renormalised, where more joints contribute', () => {
    const { stencil } = catmullClarkStep(strip(3).mesh);
    // Every coarse vertex gets 8 distinct joints of distinct weights; fine vertices then see up to 24.
    const V = stencil.colCount;
    const joints = new Uint8Array(V * 8);
    const weights = new Float32Array(V * 8);
    for (let v = 0; v < V; v++) {
      for (let i = 0; i < 8; i++) {
        joints[v * 8 + i] = (v * 7 + i * 3) % 30;
        weights[v * 8 + i] = (i + 1 + v / V) / 40;
      }
    }
    const fine = subdivideInfluences(stencil, { joints, weights, jointCount: 30 });
    let crowded = 0;
    let worst = 0;
    for (let r = 0; r < stencil.rowCount; r++) {
      // The blend, computed here on its own: Σ over the row's coarse vertices of stencil × weight.
      const blended = new Map<number, number>();
      for (let k = stencil.rowOffsets[r]; k < stencil.rowOffsets[r + 1]; k++) {
        const c = stencil.cols[k];
        for (let i = 0; i < 8; i++) {
          const j = joints[c * 8 + i];
          blended.set(j, (blended.get(j) ?? 0) + stencil.weights[k] * weights[c * 8 + i]);
        }
      }
      const ranked = [...blended.entries()].filter(([, w]) => w !== 0).sort((a, b) => b[1] - a[1]);
      if (ranked.length > 8) crowded++;
      const want = ranked.slice(0, 8);
      const total = want.reduce((acc, [, w]) => acc + w, 0);
      const kept = Array.from(fine.joints.subarray(r * 8, r * 8 + want.length));
      expect(new Set(kept), `row ${r}`).toEqual(new Set(want.map(([j]) => j)));
      for (let i = 0; i < want.length; i++) {
        worst = Math.max(worst, Math.abs(fine.weights[r * 8 + i] - (blended.get(kept[i]) ?? 0) / total));
      }
    }
    expect(crowded, 'rows with more than 8 joints').toBeGreaterThan(stencil.rowCount / 2);
    // Measured 7.4e-9 (f32 rounding of the renormalised weights); 10x margin.
    expect(worst).toBeLessThan(7e-8);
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
