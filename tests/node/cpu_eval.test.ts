/**
 * The CPU reference evaluator on the default model at every level of detail, against independent
 * TypeScript implementations of its stages: subdivision by the level's stencil, 8-influence LBS with
 * the rig's transforms, and area-weighted quad normals; plus the decoupling of surface and skeleton.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { LEVEL_NAMES } from '../../src/model/lod';
import type { ModelSource } from '../../src/model/ModelSource';
import { toModelSource } from '../../src/model/toModelSource';
import { loadDefaultModel, maxDiff } from './kinematicsModel';

function lbs(rest: Float32Array, joints: Uint8Array, weights: Float32Array, g: Float32Array): Float64Array {
  const out = new Float64Array(rest.length);
  for (let v = 0; v < rest.length / 3; v++) {
    for (let k = 0; k < 8; k++) {
      const w = weights[v * 8 + k];
      const m = joints[v * 8 + k] * 16;
      for (let r = 0; r < 3; r++) {
        out[v * 3 + r] +=
          w *
          (g[m + r] * rest[v * 3] + g[m + 4 + r] * rest[v * 3 + 1] + g[m + 8 + r] * rest[v * 3 + 2] + g[m + 12 + r]);
      }
    }
  }
  return out;
}

function quadNormals(p: ArrayLike<number>, quads: Uint32Array): Float64Array {
  const n = new Float64Array(p.length);
  for (let f = 0; f < quads.length; f += 4) {
    const [a, b, c, d] = [quads[f], quads[f + 1], quads[f + 2], quads[f + 3]];
    const u = [0, 1, 2].map((i) => p[c * 3 + i] - p[a * 3 + i]);
    const w = [0, 1, 2].map((i) => p[d * 3 + i] - p[b * 3 + i]);
    const x = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    for (const v of [a, b, c, d]) for (let i = 0; i < 3; i++) n[v * 3 + i] += x[i];
  }
  for (let v = 0; v < n.length; v += 3) {
    const len = Math.hypot(n[v], n[v + 1], n[v + 2]);
    if (len > 0) for (let i = 0; i < 3; i++) n[v + i] /= len;
    else n.set([0, 1, 0], v);
  }
  return n;
}

describe('CPU reference evaluator on the default model', () => {
  let k: Kinematics;
  let source: ModelSource;
  beforeAll(async () => {
    k = await Kinematics.load();
    // The stage checks use angles beyond the model's joint limits (tested in learned_correctives.test.ts).
    source = { ...toModelSource(await loadDefaultModel()), rotationMin: undefined, rotationMax: undefined };
  });

  it('gives the template at zero parameters', () => {
    const e = CpuEvaluator.create(k, source, 'base');
    // Measured 6.0e-8 m (f32); 10x margin.
    expect(maxDiff(e.positions, source.template)).toBeLessThan(6e-7);
    e.dispose();
  });

  for (const level of LEVEL_NAMES.slice(0, 2)) {
    it(`subdivides, skins and shades the "${level}" level as its stages say`, () => {
      const e = CpuEvaluator.create(k, source, level);
      const rotations = Float32Array.from({ length: 79 * 3 }, (_, i) => 0.4 * Math.sin(i * 1.7));
      e.setParams({
        surface: [2, -1, 0.5, 0.25],
        skeleton: { coefficients: [1, -0.5], attributeOffsets: [0.1] },
        pose: { rotations, translation: [0.1, 0.2, -0.1] },
        expression: Float32Array.from({ length: 52 }, (_, i) => (i % 3) * 0.3),
      });
      expect(e.evaluate()).toBe(0);
      let rest = e.meshes[0].restVertices.slice();
      for (const l of e.levels.slice(1)) {
        const s = l.stencil;
        if (!s) throw new Error('finer level without stencil');
        const fine = new Float32Array(s.rowCount * 3);
        for (let r = 0; r < s.rowCount; r++)
          for (let q = s.rowOffsets[r]; q < s.rowOffsets[r + 1]; q++)
            for (let c = 0; c < 3; c++) fine[r * 3 + c] += s.weights[q] * rest[s.cols[q] * 3 + c];
        rest = fine;
      }
      const top = e.levels[e.levels.length - 1];
      // Measured (base / high): rest 0 (nothing to subdivide) / 1.8e-7 m, posed 1.6e-7 / 2.1e-7 m,
      // normals 2.1e-7 / 3.9e-7; about 10x margin.
      expect(maxDiff(e.top.restVertices, rest)).toBeLessThan(1.5e-6);
      const posed = lbs(e.top.restVertices, top.influences.joints, top.influences.weights, e.rig.skinningTransforms);
      expect(maxDiff(e.positions, posed)).toBeLessThan(1.5e-6);
      expect(maxDiff(e.normals, quadNormals(e.positions, top.mesh.quads))).toBeLessThan(2e-6);
      e.dispose();
    });
  }

  // The rig takes no surface or expression input (a property of its construction, see the crate's
  // tests), so the joint check here can fail only where the evaluator routes a parameter group into
  // the rig's inputs: it tests that wiring.
  it('routes surface and expressions away from the rig: no joint moves, and expressions move only their vertices', () => {
    const e = CpuEvaluator.create(k, source, 'base');
    e.setParams({ pose: { rotations: Float32Array.from({ length: 237 }, (_, i) => 0.2 * Math.cos(i)) } });
    e.evaluate();
    const joints = e.rig.jointPositions.slice();
    const before = e.positions.slice();
    e.setParams({ expression: Float32Array.from({ length: 52 }, () => 0.8) });
    e.evaluate();
    const moves = new Set(source.expressions?.rows);
    let movedOutside = 0;
    for (let v = 0; v < before.length / 3; v++) {
      const d = Math.hypot(...[0, 1, 2].map((c) => e.positions[v * 3 + c] - before[v * 3 + c]));
      if (!moves.has(v) && d > 0) movedOutside++;
    }
    expect(movedOutside).toBe(0);
    e.setParams({ surface: [3, 3, -3] });
    e.evaluate();
    expect(e.rig.jointPositions).toEqual(joints);
    // Measured 0.14 m.
    expect(maxDiff(e.positions, before)).toBeGreaterThan(1.4e-2);
    e.dispose();
  });

  it('after a skeleton or translation edit alone, keeping X̃ gives what a full evaluation gives', () => {
    const e = CpuEvaluator.create(k, source, 'high');
    e.setParams({
      surface: [1.5, -1, 0.5],
      pose: { rotations: Float32Array.from({ length: 237 }, (_, i) => 0.2 * Math.sin(i)) },
    });
    e.evaluate();
    e.setParams({
      skeleton: { coefficients: [0.8, -0.6], attributeOffsets: [0.1] },
      pose: { translation: [0, 0.2, 0] },
    });
    e.evaluate({ rest: false });
    const kept = [e.positions.slice(), e.normals.slice()];
    e.evaluate();
    expect(kept[0]).toEqual(e.positions);
    expect(kept[1]).toEqual(e.normals);
    // And it does keep X̃: a surface edit is not seen until X̃ is recomputed.
    e.setParams({ surface: [-1.5] });
    e.evaluate({ rest: false });
    expect(e.positions).toEqual(kept[0]);
    e.evaluate();
    expect(maxDiff(e.positions, kept[0])).toBeGreaterThan(1e-3);
    e.dispose();
  });

  it('rejects NaN parameters and keeps the last mesh', () => {
    const e = CpuEvaluator.create(k, source, 'base');
    const before = e.positions.slice();
    e.setParams({ surface: [Number.NaN] });
    expect(() => e.evaluate()).toThrow(/NaN or infinity/);
    expect(e.positions).toEqual(before);
    expect(() => e.setParams({ surface: new Float32Array(129) })).toThrow(/the model has 128/);
    e.dispose();
  });
});
