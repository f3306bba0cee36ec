import type { SubdivisionStencil } from '../../src/model/meshData';
import { makeRandom } from './syntheticSkin';

/** A random sparse stencil of `rows` × `cols` with 1..9 entries per row. */
export function makeRandomStencil(rows: number, cols: number, seed: number): SubdivisionStencil {
  const rnd = makeRandom(seed);
  const rowOffsets = new Uint32Array(rows + 1);
  const c: number[] = [];
  const w: number[] = [];
  for (let r = 0; r < rows; r++) {
    const n = 1 + Math.floor(rnd() * 9);
    for (let k = 0; k < n; k++) {
      c.push(Math.floor(rnd() * cols));
      w.push(rnd());
    }
    rowOffsets[r + 1] = c.length;
  }
  return { rowCount: rows, colCount: cols, rowOffsets, cols: Uint32Array.from(c), weights: Float32Array.from(w) };
}

/** The stencil product taken literally: `[R,3]`. */
export function referenceSubdivide(s: SubdivisionStencil, coarse: Float32Array): Float64Array {
  const out = new Float64Array(s.rowCount * 3);
  for (let r = 0; r < s.rowCount; r++) {
    for (let k = s.rowOffsets[r]; k < s.rowOffsets[r + 1]; k++) {
      for (let a = 0; a < 3; a++) out[r * 3 + a] += s.weights[k] * coarse[s.cols[k] * 3 + a];
    }
  }
  return out;
}

/** An n×n grid of quads over a bumpy height field in the XZ plane, facing +Y. */
export function makeBumpyGrid(n: number, seed: number): { positions: Float32Array; quads: Uint32Array } {
  const rnd = makeRandom(seed);
  const positions = new Float32Array((n + 1) * (n + 1) * 3);
  for (let i = 0; i <= n; i++) {
    for (let j = 0; j <= n; j++) {
      const v = i * (n + 1) + j;
      positions.set([j / n, (0.2 / n) * rnd(), i / n], v * 3);
    }
  }
  const quads = new Uint32Array(n * n * 4);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) {
      const a = i * (n + 1) + j;
      // Counter-clockwise seen from +Y: (j,i) → (j,i+1) → (j+1,i+1) → (j+1,i).
      quads.set([a, a + n + 1, a + n + 2, a + 1], (i * n + j) * 4);
    }
  }
  return { positions, quads };
}

/** Area-weighted normals taken literally: triangulate each quad as (a,b,c) + (a,c,d), sum the face normals × 2·area. */
export function referenceQuadNormals(positions: Float32Array, quads: Uint32Array): Float64Array {
  const out = new Float64Array(positions.length);
  const p = (i: number) => [positions[i * 3], positions[i * 3 + 1], positions[i * 3 + 2]];
  const sub = (x: number[], y: number[]) => [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
  const cross = (x: number[], y: number[]) => [
    x[1] * y[2] - x[2] * y[1],
    x[2] * y[0] - x[0] * y[2],
    x[0] * y[1] - x[1] * y[0],
  ];
  for (let f = 0; f < quads.length / 4; f++) {
    const [a, b, c, d] = quads.subarray(f * 4, f * 4 + 4);
    const n1 = cross(sub(p(b), p(a)), sub(p(c), p(a)));
    const n2 = cross(sub(p(c), p(a)), sub(p(d), p(a)));
    for (const v of [a, b, c, d]) for (let k = 0; k < 3; k++) out[v * 3 + k] += n1[k] + n2[k];
  }
  for (let v = 0; v < out.length / 3; v++) {
    const len = Math.hypot(out[v * 3], out[v * 3 + 1], out[v * 3 + 2]);
    for (let k = 0; k < 3; k++) out[v * 3 + k] /= len;
  }
  return out;
}
