/**
 * The GPU path against the CPU reference evaluator (wasm) on the default model, for random surface,
 * expression, skeleton, attribute and pose parameters: positions per drawn vertex within 1e-4 m, and
 * the normals pass against the literal formula. The base and high levels run here; `npm run bench`
 * repeats the check at every level.
 */
import { describe, expect, it } from 'vitest';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import type { LevelName } from '../../src/model/lod';
import { compareGpuWithCpu } from '../support/compareGpuCpu';

describe('GPU evaluation against the CPU reference evaluator, default model', () => {
  it.each(['base', 'high'] as LevelName[])('agrees within 1e-4 m at the %s level', async (level) => {
    const got = await requestGpuDevice();
    if (!got.ok) throw new Error(got.message);
    const model = await loadModel(new URL('/models/default/model.json', location.href));
    const kinematics = await Kinematics.load();
    // Where the model has pose correctives they take part (their sparse stage runs in WGSL).
    const diff = await compareGpuWithCpu(got.device, model, kinematics, level, level === 'base' ? 11 : 12);
    expect(diff.renderVertices).toBeGreaterThan(model.counts.V);
    expect(diff.positions).toBeLessThan(1e-4);
    expect(diff.normals).toBeLessThan(1e-4);
    got.device.destroy();
  });
});
