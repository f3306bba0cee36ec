/**
 * The corrective MLP in onnxruntime-web's wasm execution provider (`OrtCorrectiveMlp`, Node build of
 * onnxruntime-web) against the crate's `CorrectiveMlp` on the same rig: the outputs the sparse stage
 * reads agree within 1e-6 on the shared fixture poses and seeded random ones; a pose superseded while
 * a run is in flight is skipped, not queued; a graph of the wrong sizes is refused.
 */
import * as ort from 'onnxruntime-web';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { createLimitedRig } from '../../src/kinematics/BodyRig';
import type { CorrectiveMlp } from '../../src/kinematics/CorrectiveMlp';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { OrtCorrectiveMlp } from '../../src/kinematics/OrtCorrectiveMlp';
import type { Rig } from '../../src/kinematics/Rig';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModelFile } from '../../src/model/loadModel';
import type { CorrectiveSet } from '../../src/model/ModelSource';
import { toModelSource } from '../../src/model/toModelSource';
import { correctivePoses } from '../support/correctivePoses';
import { DEFAULT_MODEL_JSON, diskReader } from '../support/modelFiles';
import { loadDefaultModel, maxDiff } from './kinematicsModel';

ort.env.wasm.numThreads = 1;

// Measured here (onnxruntime-web 1.31.1 Node wasm EP, x86_64): 0 on every pose, both sum in float32
// in the same order. The bound.
const BOUND = 1e-6;

describe('corrective MLP in onnxruntime-web (wasm EP) against the crate', () => {
  let model: AtlasModel;
  let rig: Rig;
  let crate: CorrectiveMlp;
  let graph: ArrayBuffer;
  let set: CorrectiveSet;
  beforeAll(async () => {
    model = await loadDefaultModel();
    const kinematics = await Kinematics.load();
    const source = toModelSource(model);
    if (!source.correctives) throw new Error('the default model has no pose correctives');
    set = source.correctives;
    rig = createLimitedRig(kinematics, source);
    crate = kinematics.createCorrectiveMlp(set);
    graph = model.file(model.meta.learned.poseCorrectives?.mlp ?? '');
  });
  afterAll(() => {
    crate?.dispose();
    rig?.dispose();
  });

  const sizes = () => ({
    jointCount: rig.jointCount,
    groupCount: set.sizes.groupCount,
    outputWidth: set.sizes.outputWidth,
  });
  const pose = (rotations: Float32Array) => {
    rig.rotations.set(rotations);
    rig.update();
  };

  it(`gives the crate's [G,C] outputs within ${BOUND} on every pose`, async () => {
    const mlp = await OrtCorrectiveMlp.create(ort, graph, sizes());
    expect(mlp.outputs.length).toBe(set.sizes.groupCount * set.sizes.outputWidth);
    const poses = correctivePoses(rig.jointCount);
    let worst = 0;
    let largest = 0;
    for (const rotations of poses) {
      pose(rotations);
      crate.evaluate(rig);
      expect(await mlp.evaluate(rig)).toBe(true);
      const d = maxDiff(mlp.outputs, crate.outputs);
      worst = Math.max(worst, d);
      for (const h of crate.outputs) largest = Math.max(largest, Math.abs(h));
    }
    console.log(
      `max |ORT wasm − crate| over ${poses.length} poses: ${worst.toExponential(2)} (|h| up to ${largest.toFixed(3)})`,
    );
    // Outputs that are not all tiny, so that the agreement means something.
    expect(largest).toBeGreaterThan(0.05);
    expect(worst).toBeLessThan(BOUND);
    await mlp.dispose();
  });

  it('keeps only the newest pose while a run is in flight', async () => {
    const mlp = await OrtCorrectiveMlp.create(ort, graph, sizes());
    const [a, b, c] = correctivePoses(rig.jointCount);
    pose(a);
    const first = mlp.evaluate(rig);
    expect(mlp.busy).toBe(true);
    pose(b);
    const second = mlp.evaluate(rig);
    pose(c);
    const third = mlp.evaluate(rig);
    expect(await Promise.all([first, second, third])).toEqual([true, false, true]);
    crate.evaluate(rig);
    expect(maxDiff(mlp.outputs, crate.outputs)).toBeLessThan(BOUND);
    expect(mlp.busy).toBe(false);
    await mlp.dispose();
    await expect(mlp.evaluate(rig)).rejects.toThrow(/after dispose/);
  });

  it('reads the graph alone, as listed in model.json (size, sha256)', async () => {
    const name = model.meta.learned.poseCorrectives?.mlp ?? '';
    const bytes = await loadModelFile(DEFAULT_MODEL_JSON, model.meta, name, { read: diskReader() });
    expect(Buffer.from(bytes).equals(Buffer.from(graph))).toBe(true);
    const flipped = diskReader({
      [name]: (b) => {
        const c = new Uint8Array(b.slice(0));
        c[100] ^= 1;
        return c.buffer;
      },
    });
    await expect(loadModelFile(DEFAULT_MODEL_JSON, model.meta, name, { read: flipped })).rejects.toThrow(/sha256/);
    await expect(loadModelFile(DEFAULT_MODEL_JSON, model.meta, 'nope.onnx')).rejects.toThrow(/files\.nope\.onnx/);
  });

  it('refuses a graph whose sizes disagree with the model', async () => {
    await expect(OrtCorrectiveMlp.create(ort, graph, { ...sizes(), outputWidth: 47 })).rejects.toThrow(
      /expected poseFeatures \[N,\d+,6\] → h \[N,76,47\] float32, got \[N,\d+,6\] → \[N,76,48\]/,
    );
  });
});
