/**
 * The viewer's level data (what the GPU kernels read: render vertices, faces around each vertex,
 * skin influences in upload order) against tests/fixtures/model/levels.json, which
 * tools/make_fixtures.py writes from tools/gpu_bench's Python port of the same code. The two agree,
 * so the Python benchmark runs the viewer's kernels on the viewer's data.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { sortInfluences } from '../../src/gpu/SkinningPass';
import { loadModel } from '../../src/model/loadModel';
import { buildDetailLevels } from '../../src/model/lod';
import { toModelSource } from '../../src/model/toModelSource';
import { buildVertexFaces } from '../../src/model/topology';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';

interface LevelFixture {
  name: string;
  vertexCount: number;
  renderCount: number;
  renderVerticesSha256: string;
  faceOffsetsSha256: string;
  vertexFacesSha256: string;
  sortedJointsSha256: string;
  sampleVertices: number[];
  sampleSortedWeights: number[][];
}

const fixture: { levels: LevelFixture[] } = JSON.parse(
  readFileSync(new URL('../fixtures/model/levels.json', import.meta.url), 'utf8'),
);
// Little-endian bytes, as the fixture hashes them (every machine that runs this is little-endian).
const sha = (a: Uint32Array | Uint8Array) =>
  createHash('sha256')
    .update(new Uint8Array(a.buffer, a.byteOffset, a.byteLength))
    .digest('hex');

describe('level data shared with the Python GPU benchmark', () => {
  it('builds the same render vertices, topology and sorted skin weights at base and high', async () => {
    const model = await loadModel(DEFAULT_MODEL_JSON, { read: diskReader(), graphs: false });
    const source = toModelSource(model);
    const levels = buildDetailLevels(source.baseMesh, source.influences, 'high');
    expect(levels.map((l) => l.name)).toEqual(fixture.levels.map((l) => l.name));
    levels.forEach((level, i) => {
      const want = fixture.levels[i];
      expect(level.mesh.vertexCount).toBe(want.vertexCount);
      expect(level.render.renderVertices.length).toBe(want.renderCount);
      expect(sha(level.render.renderVertices)).toBe(want.renderVerticesSha256);
      const { offsets, faces } = buildVertexFaces(level.mesh.quads, level.mesh.vertexCount);
      expect(sha(offsets)).toBe(want.faceOffsetsSha256);
      expect(sha(faces)).toBe(want.vertexFacesSha256);
      const sorted = sortInfluences(level.influences);
      expect(sha(sorted.joints)).toBe(want.sortedJointsSha256);
      let worst = 0;
      want.sampleVertices.forEach((v, s) => {
        for (let k = 0; k < 8; k++)
          worst = Math.max(worst, Math.abs(sorted.weights[v * 8 + k] - want.sampleSortedWeights[s][k]));
      });
      // Both blend in float64 and store float32: measured 0 at both levels; one float32 step of a
      // weight ≤ 1 (1.2e-7) allows a sum in another order to round to the neighbouring value.
      expect(worst).toBeLessThan(1.2e-7);
    });
  });
});
