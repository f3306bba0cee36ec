/**
 * The learned parts through the app's loader and the CPU reference evaluator: pose correctives from the
 * model files against the numpy reference (`tests/fixtures/learned/correctives.json`, from
 * `tools/atlas_ref/forward.py`), their sparsity (vertices outside a joint's mask receive exactly zero),
 * joint limits reaching the rig, and the loader's errors for a broken learned section.
 */
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';
import type { CorrectiveSet } from '../../src/model/ModelSource';
import { toModelSource } from '../../src/model/toModelSource';
import { DEFAULT_MODEL_JSON, diskReader, editJson } from '../support/modelFiles';
import { loadDefaultModel, maxDiff } from './kinematicsModel';

interface Case {
  rotations: number[][];
  vertexIndices: number[];
  offsets: number[][];
  vertices: number[][];
  largestOffset: number;
}
const fixture = JSON.parse(readFileSync(new URL('../fixtures/learned/correctives.json', import.meta.url), 'utf8')) as {
  cases: Case[];
};

/** Only group g of a corrective set, re-based to start at 0. */
function oneGroup(c: CorrectiveSet, g: number): CorrectiveSet {
  const { hiddenWidth: H, outputWidth: C } = c.sizes;
  const [j0, j1] = [c.groupJointStart[g], c.groupJointStart[g + 1]];
  const [v0, v1] = [c.groupVertexStart[g], c.groupVertexStart[g + 1]];
  return {
    sizes: { groupCount: 1, neighbourCount: j1 - j0, hiddenWidth: H, outputWidth: C, vertexEntryCount: v1 - v0 },
    activation: c.activation,
    groupJointStart: Uint32Array.of(0, j1 - j0),
    groupJoints: c.groupJoints.slice(j0, j1),
    w1: c.w1.slice(H * 6 * j0, H * 6 * j1),
    b1: c.b1.slice(g * H, (g + 1) * H),
    w2: c.w2.slice(g * C * H, (g + 1) * C * H),
    b2: c.b2.slice(g * C, (g + 1) * C),
    groupVertexStart: Uint32Array.of(0, v1 - v0),
    groupVertices: c.groupVertices.slice(v0, v1),
    p: c.p.slice(v0 * 3 * C, v1 * 3 * C),
  };
}

describe('learned parts in the loader and the CPU evaluator', () => {
  let model: AtlasModel;
  let kinematics: Kinematics;
  beforeAll(async () => {
    model = await loadDefaultModel();
    kinematics = await Kinematics.load();
  });

  it('loads the learned section with its tensors', () => {
    const { poseCorrectives: pc, jointLimits, posePrior, handPoseSpace } = model.meta.learned;
    expect(pc && jointLimits && posePrior && handPoseSpace).toBeTruthy();
    expect(model.tensor('poseCorrectives.P').length).toBe((pc?.vertexEntries ?? 0) * 3 * (pc?.outputWidth ?? 0));
    expect(posePrior?.latent).toBe(32);
    expect(model.file(posePrior?.decoder ?? '').byteLength).toBe(model.meta.files[posePrior?.decoder ?? ''].bytes);
  });

  it('applies the model file correctives like the numpy reference (offsets 8e-7 m, vertices 1.2e-6 m)', () => {
    const source = toModelSource(model);
    expect(source.correctives?.sizes.groupCount).toBeGreaterThan(0);
    const body = CpuEvaluator.create(kinematics, source, 'base');
    const template = model.template;
    // Measured: offsets up to 8.0e-8 m and vertices up to 1.2e-7 m off, in cases whose largest offset
    // is 1.8e-2 m or more.
    for (const c of fixture.cases) {
      expect(c.largestOffset).toBeGreaterThan(1.5e-3);
      body.setParams({ pose: { rotations: c.rotations.flat() } });
      expect(body.evaluate()).toBe(0);
      const rest = body.meshes[0].restVertices;
      const gotOffsets = c.vertexIndices.flatMap((v) => [0, 1, 2].map((k) => rest[v * 3 + k] - template[v * 3 + k]));
      expect(maxDiff(gotOffsets, c.offsets.flat())).toBeLessThan(8e-7);
      const gotVertices = c.vertexIndices.flatMap((v) => [0, 1, 2].map((k) => body.positions[v * 3 + k]));
      expect(maxDiff(gotVertices, c.vertices.flat())).toBeLessThan(1.2e-6);
    }
    body.dispose();
  });

  it('moves exactly the vertices in a joint’s mask and gives every other vertex exactly zero', () => {
    const all = toModelSource(model).correctives as CorrectiveSet;
    const names = model.meta.joints.map((j) => j.name);
    const joints = model.meta.learned.poseCorrectives?.joints ?? [];
    for (const name of ['lowerarm01.L', 'lowerleg01.R', 'spine03', 'finger2-2.L']) {
      const g = joints.indexOf(names.indexOf(name));
      expect(g, name).toBeGreaterThanOrEqual(0);
      const single = oneGroup(all, g);
      const body = CpuEvaluator.create(kinematics, { ...toModelSource(model), correctives: single }, 'base');
      body.setParams({ pose: { rotations: fixture.cases[0].rotations.flat() } });
      body.evaluate();
      const rest = body.meshes[0].restVertices;
      const inMask = new Set(single.groupVertices);
      let moved = 0;
      for (let v = 0; v < model.counts.V; v++) {
        const d = [0, 1, 2].map((k) => rest[v * 3 + k] - model.template[v * 3 + k]);
        if (!inMask.has(v)) expect(d, `${name}: vertex ${v} outside the mask`).toEqual([0, 0, 0]);
        else if (d.some((x) => x !== 0)) moved++;
      }
      expect(moved, `${name} moves some of its ${inMask.size} mask vertices`).toBeGreaterThan(0);
      body.dispose();
    }
  });

  it('passes the joint limits to the rig, which clamps out-of-range angles', () => {
    const source = toModelSource(model);
    const body = CpuEvaluator.create(kinematics, source, 'base');
    const elbow = model.meta.joints.findIndex((j) => j.name === 'lowerarm01.L');
    expect(Array.from(body.rig.rotationMax.subarray(elbow * 3, elbow * 3 + 3))).toEqual(
      Array.from(source.rotationMax?.subarray(elbow * 3, elbow * 3 + 3) ?? []),
    );
    const rotations = new Float32Array(model.counts.J * 3);
    rotations.fill(3);
    body.setParams({ pose: { rotations } });
    expect(body.evaluate()).toBeGreaterThan(0);
    const upper = source.rotationMax as Float32Array;
    // A clamp is a min of two float32 values: exact (measured 0).
    for (let i = 3; i < rotations.length; i++)
      expect(body.rig.effectiveRotations[i], `angle ${i}`).toBe(Math.min(3, upper[i]));
    body.dispose();
  });
});

describe('loader errors for a broken learned section', () => {
  const load = (replace: Parameters<typeof diskReader>[0]) =>
    loadModel(DEFAULT_MODEL_JSON, { read: diskReader(replace), verifyHashes: false });
  const learned = (m: Record<string, unknown>) => m.learned as Record<string, Record<string, unknown>>;

  it('names the field of wrong sizes and references in model.json', async () => {
    await expect(load({ 'model.json': editJson((m) => (learned(m).poseCorrectives.groups = 3)) })).rejects.toThrow(
      /model\.json: learned\.poseCorrectives\.joints: \d+ entries for 3 groups/,
    );
    await expect(
      load({ 'model.json': editJson((m) => (learned(m).poseCorrectives.activation = 'gelu')) }),
    ).rejects.toThrow(/model\.json: learned\.poseCorrectives\.activation: must be "relu" or "tanh"/);
    await expect(load({ 'model.json': editJson((m) => (learned(m).posePrior.decoder = 'x.onnx')) })).rejects.toThrow(
      /model\.json: learned\.posePrior\.decoder: x\.onnx is not listed in files/,
    );
    await expect(
      load({ 'model.json': editJson((m) => ((learned(m).handPoseSpace.joints as number[])[0] = 500)) }),
    ).rejects.toThrow(/model\.json: learned\.handPoseSpace\.joints\[0\]: 500 is not a joint/);
  });

  it('names the file and tensor of a shape that disagrees with the learned sizes', async () => {
    await expect(load({ 'model.json': editJson((m) => (learned(m).poseCorrectives.outputWidth = 7)) })).rejects.toThrow(
      /learned\.safetensors: poseCorrectives\.w2: shape \[\d+,\d+,\d+\], expected \[\d+,7,\d+\]/,
    );
    await expect(load({ 'model.json': editJson((m) => (learned(m).handPoseSpace.components = 3)) })).rejects.toThrow(
      /learned\.safetensors: handPose\.components: shape \[\d+,114\], expected \[3,114\]/,
    );
  });
});
