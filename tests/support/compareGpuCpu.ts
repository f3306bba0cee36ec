import { BodyEvaluator } from '../../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { BodyRig } from '../../src/kinematics/BodyRig';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import type { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { BodyParameters } from '../../src/model/BodyParameters';
import type { LevelName } from '../../src/model/lod';
import { toModelSource } from '../../src/model/toModelSource';
import { readFloats } from './gpuReadback';
import { referenceQuadNormals } from './meshFixtures';
import { makeRandom } from './syntheticSkin';

/** Largest differences between the GPU path and its references, per drawn vertex. */
export interface GpuCpuDifference {
  /** Drawn (render) vertices compared. */
  renderVertices: number;
  /** max |GPU − CPU evaluator| over every position component, metres. */
  positions: number;
  /**
   * max |GPU normal − literal f64 quad normals of the GPU's positions| (the normals pass alone; the
   * CPU evaluator's own normals differ more where tiny faces amplify f32 position differences).
   */
  normals: number;
  /** The same after a second pose alone, and the stages that update recorded. */
  poseOnly: { positions: number; normals: number; stages: readonly string[] };
}

/**
 * Random parameters (64 surface components, every expression, skeleton components, attributes
 * within half their range, a pose), evaluated by the GPU chain (wasm rig → WGSL passes) and by the
 * CPU reference evaluator at `level`; then a second random pose alone, evaluated by both again (the
 * GPU body keeps its rest shape from the first). Reads the GPU result back: tests and benchmarks only.
 */
export async function compareGpuWithCpu(
  device: GPUDevice,
  model: AtlasModel,
  kinematics: Kinematics,
  level: LevelName,
  seed: number,
): Promise<GpuCpuDifference> {
  const source = toModelSource(model);
  const params = new BodyParameters(model.meta);
  const rnd = makeRandom(seed);
  const uniform = (lo: number, hi: number) => lo + (hi - lo) * rnd();
  const pose = () => ({
    rotations: Array.from({ length: params.rotations.length }, () => uniform(-0.4, 0.4)),
    translation: [uniform(-0.2, 0.2), 0, uniform(-0.2, 0.2)],
  });
  params.setParams({
    surface: Array.from({ length: Math.min(64, params.surface.length) }, () => uniform(-2, 2)),
    skeleton: {
      coefficients: Array.from({ length: params.skeleton.length }, () => uniform(-1.5, 1.5)),
      attributeOffsets: model.meta.skeletalAttributes.map((a) => uniform(a.min, a.max) * 0.5),
    },
    pose: pose(),
    expression: Array.from({ length: params.expression.length }, () => uniform(0, 1)),
  });
  const cpu = CpuEvaluator.create(kinematics, source, level);
  const gpuModel = new BodyModelGpu(device, source);
  const body = new BodyEvaluator(gpuModel, level, GPUBufferUsage.COPY_SRC);
  const rig = BodyRig.create(kinematics, source);
  /** Evaluates the current parameters on both sides, the GPU side from what changed since the last call. */
  const compare = async () => {
    cpu.setParams(params.getParams());
    cpu.evaluate();
    rig.sync(params);
    body.setSkinTransforms(rig.rig.skinningTransforms);
    const h = rig.correctiveOutputs;
    if (h) body.setCorrectiveOutputs(h);
    const encoder = device.createCommandEncoder();
    body.encode(encoder);
    device.queue.submit([encoder.finish()]);
    const R = body.renderCount;
    const positions = await readFloats(device, body.positions, R * 3);
    const normals = await readFloats(device, body.normals, R * 3);
    const top = cpu.levels[cpu.levels.length - 1];
    const map = top.render.renderVertices;
    if (map.length !== R) throw new Error(`GPU draws ${R} vertices, the CPU level has ${map.length}`);
    let dp = 0;
    const meshPositions = new Float32Array(cpu.positions.length);
    for (let r = 0; r < R; r++) {
      const v = map[r] * 3;
      for (let a = 0; a < 3; a++) {
        dp = Math.max(dp, Math.abs(positions[r * 3 + a] - cpu.positions[v + a]));
        meshPositions[v + a] = positions[r * 3 + a];
      }
    }
    const want = referenceQuadNormals(meshPositions, top.mesh.quads);
    let dn = 0;
    for (let r = 0; r < R; r++) {
      for (let a = 0; a < 3; a++) dn = Math.max(dn, Math.abs(normals[r * 3 + a] - want[map[r] * 3 + a]));
    }
    return { renderVertices: R, positions: dp, normals: dn, stages: body.lastStages };
  };
  try {
    body.setSurface(params.surface);
    body.setExpressions(params.expression);
    const full = await compare();
    params.setParams({ pose: pose() });
    const second = await compare();
    return {
      renderVertices: full.renderVertices,
      positions: full.positions,
      normals: full.normals,
      poseOnly: { positions: second.positions, normals: second.normals, stages: second.stages },
    };
  } finally {
    body.destroy();
    gpuModel.destroy();
    rig.dispose();
    cpu.dispose();
  }
}
