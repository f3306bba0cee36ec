/**
 * The wasm core, through its TypeScript wrapper, against the model pipeline's own golden outputs
 * (`tests/fixtures/model/forward.json`, written by `tools/make_fixtures.py` from the numpy reference):
 * joints, world and skinning transforms, rest and posed vertices and keypoints, to 1e-5 m.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { CpuEvaluator } from '../../src/model/cpu/CpuEvaluator';
import { toCpuSource } from '../../src/model/cpu/cpuModelSource';
import { loadDefaultModel, MODEL_JSON, maxDiff } from './kinematicsModel';

const FIXTURE = new URL('../fixtures/model/forward.json', import.meta.url);

interface ForwardCase {
  name: string;
  params: Record<
    'shape' | 'skeleton' | 'attributes' | 'expression' | 'rotations' | 'translation',
    number[] | number[][]
  >;
  world: number[][];
  skinning: number[][];
  restVertices: number[][];
  vertices: number[][];
  keypoints: Record<string, number[][]>;
}

describe('wasm core vs tests/fixtures/model/forward.json', () => {
  const fixture = JSON.parse(readFileSync(FIXTURE, 'utf8')) as {
    modelFiles: Record<string, string>;
    vertexIndices: number[];
    cases: ForwardCase[];
  };
  let model: AtlasModel;
  let kinematics: Kinematics;
  let evaluator: CpuEvaluator;
  beforeAll(async () => {
    model = await loadDefaultModel();
    kinematics = await Kinematics.load();
    // The reference applies no limits, and the fixture's random attributes may leave the slider ranges.
    const source = { ...toCpuSource(model), attributeMin: undefined, attributeMax: undefined };
    evaluator = CpuEvaluator.create(kinematics, source, 'base');
  });

  it('was generated from the committed model files', () => {
    for (const [name, sha] of Object.entries(fixture.modelFiles)) {
      const got = createHash('sha256')
        .update(readFileSync(new URL(name, MODEL_JSON)))
        .digest('hex');
      expect(got, `${name} changed: run tools/.venv/bin/python -m tools.make_fixtures`).toBe(sha);
    }
  });

  for (const c of fixture.cases) {
    it(`agrees to 1e-5 m on case "${c.name}"`, () => {
      const p = c.params;
      const flat = (a: number[] | number[][]) => a.flat();
      evaluator.setParams({
        identity: { shape: flat(p.shape) },
        skeleton: { coefficients: flat(p.skeleton), attributes: flat(p.attributes) },
        pose: { rotations: flat(p.rotations), translation: flat(p.translation) },
        expression: flat(p.expression),
      });
      expect(evaluator.evaluate()).toBe(0);
      const rig = evaluator.rig;
      expect(maxDiff(rig.worldTransforms, c.world.flat())).toBeLessThan(1e-5);
      expect(maxDiff(rig.skinningTransforms, c.skinning.flat())).toBeLessThan(1e-5);
      const mesh = evaluator.top;
      const pick = (a: Float32Array) => fixture.vertexIndices.flatMap((v) => [a[v * 3], a[v * 3 + 1], a[v * 3 + 2]]);
      expect(maxDiff(pick(mesh.restVertices), c.restVertices.flat())).toBeLessThan(1e-5);
      expect(maxDiff(pick(mesh.positions), c.vertices.flat())).toBeLessThan(1e-5);
      for (const [set, want] of Object.entries(c.keypoints)) {
        const keypoints = kinematics.createKeypoints(rig, model.keypointSet(set), mesh);
        keypoints.evaluate(rig, false);
        expect(maxDiff(keypoints.positions, want.flat()), set).toBeLessThan(1e-5);
        keypoints.dispose();
      }
    });
  }
});
