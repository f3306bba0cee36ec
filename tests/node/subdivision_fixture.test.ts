/**
 * The viewer's Catmull-Clark step (`src/model/catmullClark.ts`) and levels (`src/model/lod.ts`) against
 * `tests/fixtures/model/subdivision.json`, which `tools/make_fixtures.py` writes from the Python
 * reference `tools/atlas_ref/subdivision.py`: a cube and an open strip in full (child faces, stencil,
 * subdivided positions), and the template's `high` and `ultra` levels (counts, stencil checksums, the
 * first child faces and corner uvs, sampled stencil rows with their positions and skin weights, among
 * them rows that more than 8 joints reach). Bounds are ~10x the largest difference measured here: the
 * viewer stores weights and uvs as float32, the reference keeps float64.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { catmullClarkStep } from '../../src/model/catmullClark';
import { loadModel } from '../../src/model/loadModel';
import { buildDetailLevels, type DetailLevel } from '../../src/model/lod';
import type { SubdivisionStencil } from '../../src/model/meshData';
import { toMeshSource } from '../../src/model/toModelSource';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';
import { maxDiff } from './kinematicsModel';

interface SmallMesh {
  name: string;
  vertices: number[][];
  faces: number[][];
  children: number[][];
  stencil: { shape: [number, number]; rows: number[]; cols: number[]; weights: number[] };
  subdivided: number[][];
}
interface TemplateRow {
  row: number;
  cols: number[];
  weights: number[];
  position: number[];
  skinIndices: number[];
  skinWeights: number[];
  /** Joints with a non-zero blended weight before the 8 largest are kept. */
  jointsReaching: number;
}
interface TemplateLevel {
  name: 'high' | 'ultra';
  vertices: number;
  faces: number;
  stencilNonZeros: number;
  stencilColumnMoment: number;
  positionSum: number[];
  firstChildren: number[][];
  rows: TemplateRow[];
  firstUvs: number[][];
}
const fixture: { meshes: SmallMesh[]; template: TemplateLevel[] } = JSON.parse(
  readFileSync(new URL('../fixtures/model/subdivision.json', import.meta.url), 'utf8'),
);

/** A level's stencil from the base vertices: the product of its steps, row by row as `col → weight`. */
function compositeRows(levels: DetailLevel[], upTo: number): Map<number, number>[] {
  let rows = Array.from({ length: levels[0].mesh.vertexCount }, (_, v) => new Map([[v, 1]]));
  for (let l = 1; l <= upTo; l++) {
    const s = levels[l].stencil as SubdivisionStencil;
    rows = Array.from({ length: s.rowCount }, (_, r) => {
      const out = new Map<number, number>();
      for (let k = s.rowOffsets[r]; k < s.rowOffsets[r + 1]; k++)
        for (const [c, w] of rows[s.cols[k]]) out.set(c, (out.get(c) ?? 0) + s.weights[k] * w);
      return out;
    });
  }
  return rows;
}

const apply = (row: Map<number, number>, x: ArrayLike<number>) =>
  [0, 1, 2].map((a) => [...row].reduce((acc, [c, w]) => acc + w * x[c * 3 + a], 0));

describe('Catmull-Clark against the Python reference (subdivision.json)', () => {
  for (const mesh of fixture.meshes) {
    it(`${mesh.name}: the same child faces, stencil within 3e-8 and positions within 5e-8`, () => {
      const V = mesh.vertices.length;
      const quads = Uint32Array.from(mesh.faces.flat());
      const { mesh: fine, stencil } = catmullClarkStep({
        vertexCount: V,
        quads,
        uvQuads: quads.slice(),
        uvs: new Float32Array(V * 2),
      });
      expect([stencil.rowCount, stencil.colCount]).toEqual(mesh.stencil.shape);
      expect(fine.vertexCount).toBe(mesh.stencil.shape[0]);
      expect(Array.from(fine.quads)).toEqual(mesh.children.flat());
      const want = new Map(mesh.stencil.rows.map((r, i) => [`${r} ${mesh.stencil.cols[i]}`, mesh.stencil.weights[i]]));
      const got = new Map<string, number>();
      for (let r = 0; r < stencil.rowCount; r++)
        for (let k = stencil.rowOffsets[r]; k < stencil.rowOffsets[r + 1]; k++)
          got.set(`${r} ${stencil.cols[k]}`, stencil.weights[k]);
      expect([...got.keys()].sort()).toEqual([...want.keys()].sort());
      // Measured 9.9e-9 (cube) and 0 (strip): float32 weights such as 5/12.
      expect(
        maxDiff(
          [...got.keys()].map((k) => got.get(k) ?? 0),
          [...got.keys()].map((k) => want.get(k) ?? 0),
        ),
      ).toBeLessThan(3e-8);
      const x = mesh.vertices.flat();
      const positions = Array.from({ length: stencil.rowCount }, (_, r) => {
        const row = new Map<number, number>();
        for (let k = stencil.rowOffsets[r]; k < stencil.rowOffsets[r + 1]; k++)
          row.set(stencil.cols[k], stencil.weights[k]);
        return apply(row, x);
      });
      // Measured 5.4e-9 (cube) and 0 (strip).
      expect(maxDiff(positions.flat(), mesh.subdivided.flat())).toBeLessThan(5e-8);
    });
  }
});

describe('the template levels against the Python reference (subdivision.json)', () => {
  let levels: DetailLevel[];
  let template: Float32Array;
  beforeAll(async () => {
    const model = await loadModel(DEFAULT_MODEL_JSON, { read: diskReader(), graphs: false });
    const source = toMeshSource(model);
    template = model.template;
    levels = buildDetailLevels(source.baseMesh, source.influences, 'ultra');
  });

  for (const want of fixture.template) {
    const l = want.name === 'high' ? 1 : 2;
    it(`${want.name}: counts, child faces, stencil checksums, sampled rows and positions, corner uvs`, () => {
      const level = levels[l];
      expect(level.name).toBe(want.name);
      expect(level.mesh.vertexCount).toBe(want.vertices);
      expect(level.mesh.quads.length / 4).toBe(want.faces);
      expect(Array.from(level.mesh.quads.subarray(0, 32))).toEqual(want.firstChildren.flat());
      const rows = compositeRows(levels, l);
      let nonZeros = 0;
      let moment = 0;
      const sum = [0, 0, 0];
      for (const row of rows) {
        nonZeros += row.size;
        for (const [c, w] of row) moment += c * w;
        apply(row, template).forEach((p, a) => {
          sum[a] += p;
        });
      }
      expect(nonZeros).toBe(want.stencilNonZeros);
      // Σ weight × column, relative: measured 7.2e-11 (high), 1.2e-10 (ultra).
      expect(Math.abs(moment - want.stencilColumnMoment) / want.stencilColumnMoment).toBeLessThan(1e-9);
      // Σ of every subdivided template position: measured 6.2e-7 m (high), 4.0e-6 m (ultra).
      expect(maxDiff(sum, want.positionSum)).toBeLessThan(want.name === 'high' ? 6e-6 : 4e-5);
      let weights = 0;
      let positions = 0;
      for (const r of want.rows) {
        const row = rows[r.row];
        expect(
          [...row.keys()].sort((a, b) => a - b),
          `row ${r.row}`,
        ).toEqual([...r.cols].sort((a, b) => a - b));
        r.cols.forEach((c, i) => {
          weights = Math.max(weights, Math.abs((row.get(c) ?? 0) - r.weights[i]));
        });
        positions = Math.max(positions, maxDiff(apply(row, template), r.position));
      }
      const corners = Array.from(level.mesh.uvQuads.subarray(0, 8)).flatMap((u) => [
        level.mesh.uvs[u * 2],
        level.mesh.uvs[u * 2 + 1],
      ]);
      // Measured 0 for the sampled rows' weights and positions (their weights are dyadic, exact in
      // float32); a float32 step of a weight ≤ 1 is ≤ 6e-8, of a coordinate ≤ 1 m ≤ 1.2e-7 m.
      expect(weights).toBeLessThan(6e-8);
      expect(positions).toBeLessThan(1.2e-7);
      // Measured 3.0e-8: float32 uvs. (The uv indices differ by design: the viewer shares an edge's
      // midpoint uv between the two faces that share its uvs, the reference appends 4 per face.)
      expect(maxDiff(corners, want.firstUvs.flat())).toBeLessThan(3e-7);
    });
  }

  /** Largest weight difference over the sampled rows; throws where a row keeps other joints. */
  function skinDifference(want: TemplateLevel, level: DetailLevel): number {
    const { joints, weights } = level.influences;
    let worst = 0;
    for (const r of want.rows) {
      expect(Array.from(joints.subarray(r.row * 8, r.row * 8 + 8)), `row ${r.row}`).toEqual(r.skinIndices);
      worst = Math.max(worst, maxDiff(weights.subarray(r.row * 8, r.row * 8 + 8), r.skinWeights));
    }
    return worst;
  }

  it('high: sampled skin weights within 3e-7, the 8 largest kept where more joints reach', () => {
    expect(fixture.template[0].rows.filter((r) => r.jointsReaching > 8).length).toBeGreaterThan(0);
    // Measured 2.9e-8: float32 weights.
    expect(skinDifference(fixture.template[0], levels[1])).toBeLessThan(3e-7);
  });

  it('ultra: sampled skin weights within 3e-7, blended step by step from the kept weights of high', () => {
    // Measured 3.1e-8: float32 weights.
    expect(skinDifference(fixture.template[1], levels[2])).toBeLessThan(3e-7);
  });
});
