/**
 * The wasm core, through its TypeScript wrapper, against the model pipeline's own golden outputs
 * (`tests/fixtures/model/forward.json`, written by `tools/make_fixtures.py` from the numpy reference):
 * joints, world and skinning transforms, rest and posed vertices and keypoints, each within ~10x of
 * what it measures on its case.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { toModelSource } from '../../src/model/toModelSource';
import { loadDefaultModel, MODEL_JSON, maxDiff } from './kinematicsModel';

// ATLAS_TEST_FORWARD_JSON: a forward fixture made from the scratch model ATLAS_TEST_MODEL_JSON names,
// for checking a build by hand before it is committed.
const FIXTURE = process.env.ATLAS_TEST_FORWARD_JSON
  ? new URL(`file://${process.env.ATLAS_TEST_FORWARD_JSON}`)
  : new URL('../fixtures/model/forward.json', import.meta.url);

type Bounds = Record<'world' | 'skinning' | 'rest' | 'vertices' | 'keypoints', number>;
/**
 * Per case, ~10x the largest difference measured (f32 outputs against float64; metres but for the
 * unitless rotation part of the transforms). Measured, in the order of the fields:
 *   zero        3.0e-8  3.3e-16  1.1e-10  7.6e-8  2.7e-8
 *   surface     3.0e-8  3.3e-16  5.7e-7   5.7e-7  4.1e-7
 *   skeleton    6.0e-8  5.7e-8   1.1e-10  1.6e-7  2.9e-8
 *   pose        5.9e-8  5.5e-8   6.6e-8   1.6e-7  3.7e-8
 *   expression  3.0e-8  3.3e-16  3.0e-8   7.6e-8  3.2e-8
 *   all         6.1e-8  5.8e-8   5.4e-7   5.2e-7  3.5e-7
 * (G = I exactly where neither pose nor skeleton changes; the rest surface is the template plus
 * correctives of 1e-10 m at rest where neither surface nor expression changes.)
 */
const BOUNDS: Record<string, Bounds> = {
  zero: { world: 3e-7, skinning: 3e-15, rest: 1e-9, vertices: 8e-7, keypoints: 3e-7 },
  surface: { world: 3e-7, skinning: 3e-15, rest: 6e-6, vertices: 6e-6, keypoints: 4e-6 },
  skeleton: { world: 6e-7, skinning: 6e-7, rest: 1e-9, vertices: 1.6e-6, keypoints: 3e-7 },
  pose: { world: 6e-7, skinning: 6e-7, rest: 7e-7, vertices: 1.6e-6, keypoints: 4e-7 },
  expression: { world: 3e-7, skinning: 3e-15, rest: 3e-7, vertices: 8e-7, keypoints: 3e-7 },
  all: { world: 6e-7, skinning: 6e-7, rest: 5e-6, vertices: 5e-6, keypoints: 3.5e-6 },
};

interface ForwardCase {
  name: string;
  params: Record<
    'surface' | 'skeleton' | 'attribute_offsets' | 'expression' | 'rotations' | 'translation',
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
    const source = { ...toModelSource(model), attributeMin: undefined, attributeMax: undefined };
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
    const b = BOUNDS[c.name];
    const e = (x: number) => x.toExponential();
    const title = b
      ? `case "${c.name}": transforms within ${e(b.world)} (world), ${e(b.skinning)} (skinning), rest vertices ${e(b.rest)} m, ` +
        `posed ${e(b.vertices)} m, keypoints ${e(b.keypoints)} m`
      : `case "${c.name}" has bounds`;
    it(title, () => {
      if (!b) throw new Error(`no bounds for case "${c.name}": measure it and add it to BOUNDS`);
      const p = c.params;
      const flat = (a: number[] | number[][]) => a.flat();
      evaluator.setParams({
        surface: flat(p.surface),
        skeleton: { coefficients: flat(p.skeleton), attributeOffsets: flat(p.attribute_offsets) },
        pose: { rotations: flat(p.rotations), translation: flat(p.translation) },
        expression: flat(p.expression),
      });
      expect(evaluator.evaluate()).toBe(0);
      const rig = evaluator.rig;
      expect(maxDiff(rig.worldTransforms, c.world.flat())).toBeLessThan(b.world);
      expect(maxDiff(rig.skinningTransforms, c.skinning.flat())).toBeLessThan(b.skinning);
      const mesh = evaluator.top;
      const pick = (a: Float32Array) => fixture.vertexIndices.flatMap((v) => [a[v * 3], a[v * 3 + 1], a[v * 3 + 2]]);
      expect(maxDiff(pick(mesh.restVertices), c.restVertices.flat())).toBeLessThan(b.rest);
      expect(maxDiff(pick(mesh.positions), c.vertices.flat())).toBeLessThan(b.vertices);
      for (const [set, want] of Object.entries(c.keypoints)) {
        const keypoints = kinematics.createKeypoints(rig, model.keypointSet(set), mesh);
        keypoints.evaluate(rig, false);
        expect(maxDiff(keypoints.positions, want.flat()), set).toBeLessThan(b.keypoints);
        keypoints.dispose();
      }
    });
  }
});
