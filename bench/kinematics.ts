import { CpuEvaluator } from '../src/kinematics/CpuEvaluator';
import type { CpuMesh } from '../src/kinematics/CpuMesh';
import { Kinematics } from '../src/kinematics/Kinematics';
import type { Rig } from '../src/kinematics/Rig';
import { loadModel } from '../src/model/loadModel';
import { LEVEL_NAMES } from '../src/model/lod';
import { toModelSource } from '../src/model/toModelSource';
import { type BenchRow, type BenchSuite, median } from './types';

/** The module with the synthetic bodies that `wasm/examples/bench_native.rs` also times. */
const BENCH_MODULE = new URL('../wasm/pkg/atlas_kinematics_bench.wasm', import.meta.url);

/** Evaluations per timed batch at each level, so a batch spans several ms of a 0.1 ms browser clock. */
const BATCH = [10, 4, 1];

/**
 * Median time per call of `call`, timed in batches of `calls` (timer resolution is coarse in browsers),
 * after 300 ms of warm-up so the engine has tiered the module up to its optimising compiler.
 */
function time(label: string, calls: number, runs: number, call: (i: number) => void, vertices?: number): BenchRow {
  let i = 0;
  for (const start = performance.now(); performance.now() - start < 300; ) call(i++);
  const times: number[] = [];
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now();
    for (let c = 0; c < calls; c++) call(i++);
    times.push((performance.now() - t0) / calls);
  }
  return { label: `${label} (wasm)`, vertices, medianMs: median(times), runs };
}

/** One full evaluation: blend at the base, subdivide, skin and normals at the top level. */
function evaluateLevels(rig: Rig, levels: CpuMesh[]): void {
  const top = levels.length - 1;
  levels.forEach((m, l) => {
    m.evaluate(rig, { source: l > 0 ? levels[l - 1] : undefined, skin: l === top });
  });
}

/**
 * Kinematics benchmark in wasm: FK with skinning transforms, the joint Jacobian, and the CPU evaluator
 * at every level on the synthetic bodies `bench_native` times natively, then on the default model.
 */
export async function benchKinematics(): Promise<BenchSuite> {
  const k = await Kinematics.load(BENCH_MODULE);
  const rows: BenchRow[] = [];
  const rig = k.createSyntheticRig(1);
  const joints = rig.jointCount;
  const pose = (i: number) => {
    rig.rotations[0] = (i % 1000) * 1e-3;
    rig.update();
  };
  rows.push(time(`FK + skinning transforms, ${joints} joints`, 2000, 30, pose));
  const identity = Uint32Array.from({ length: joints + 1 }, (_, i) => i);
  const keypoints = k.createKeypoints(rig, {
    indptr: identity,
    indices: identity.subarray(0, joints),
    weights: new Float32Array(joints).fill(1),
  });
  const jacobianLabel = `FK + joint Jacobian [${joints},3,${keypoints.parameterCount}]`;
  rows.push(
    time(jacobianLabel, 200, 30, (i) => {
      pose(i);
      keypoints.evaluate(rig);
    }),
  );
  keypoints.dispose();
  for (let level = 0; level < LEVEL_NAMES.length; level++) {
    const levels = k.createSyntheticLevels(rig, level, 2);
    const v = levels[level].sizes.vertexCount;
    const row = time(
      `CPU evaluator, ${LEVEL_NAMES[level]}`,
      BATCH[level],
      level === 2 ? 15 : 30,
      (i) => {
        pose(i);
        levels[0].surfaceCoefficients[0] = i * 1e-3;
        evaluateLevels(rig, levels);
      },
      v,
    );
    rows.push(row);
    for (const m of levels) m.dispose();
  }
  rig.dispose();

  const source = toModelSource(await loadModel(new URL('/models/default/model.json', window.location.href)));
  const app = await Kinematics.load();
  for (const level of LEVEL_NAMES) {
    const e = CpuEvaluator.create(app, source, level);
    // Every component non-zero, as in the goal: 64 surface components, all expressions.
    e.setParams({
      surface: Float32Array.from({ length: 64 }, (_, i) => Math.sin(i + 1)),
      expression: new Float32Array(source.expressions?.componentCount ?? 0).fill(0.3),
      pose: { rotations: Float32Array.from({ length: e.rig.jointCount * 3 }, (_, i) => 0.3 * Math.sin(i)) },
    });
    const row = time(
      `CPU evaluator, default model, ${level}`,
      BATCH[LEVEL_NAMES.indexOf(level)],
      level === 'ultra' ? 15 : 30,
      (i) => {
        e.rig.rotations[0] = (i % 100) * 1e-3;
        e.evaluate();
      },
      e.top.sizes.vertexCount,
    );
    rows.push(row);
    e.dispose();
  }
  return {
    name: 'kinematics',
    method:
      'wasm (SIMD128) on one thread, called from JS; each call a fresh pose; synthetic bodies are the ones ' +
      'wasm/examples/bench_native.rs times natively; the evaluator rows run rig update + blend (64 surface ' +
      'components, all expressions) + subdivision + 8-influence LBS + quad normals.',
    rows,
  };
}
