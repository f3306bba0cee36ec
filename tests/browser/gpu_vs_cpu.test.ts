/**
 * The GPU path against the CPU reference evaluator (wasm) on the default model, for random surface,
 * expression, skeleton, attribute and pose parameters, at every level: positions per drawn vertex,
 * and the normals pass against the literal formula; then a second pose alone, which reruns the pose
 * correctives and what follows them but neither blend stage. The bounds are what f32 arithmetic gives
 * here, so that a precision loss in any stage (e.g. a basis stored as f16: 1.8e-5 m) fails.
 */
import { describe, expect, it } from 'vitest';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import type { LevelName } from '../../src/model/lod';
import { compareGpuWithCpu } from '../support/compareGpuCpu';
import { subdivisionStages } from '../support/referenceBody';

// Measured on SwiftShader, default model, positions / normals, full update then pose-only:
// base 5.4e-7 m / 5.0e-7, 5.4e-7 m / 3.0e-7; high 3.6e-7 m / 4.4e-7, 3.6e-7 m / 4.6e-7;
// ultra 4.2e-7 m / 5.4e-7, 4.8e-7 m / 5.2e-7. About 10x margin on each.
const POSITION_BOUND = 4e-6;
const NORMAL_BOUND = 4e-6;

describe('GPU evaluation against the CPU reference evaluator, default model', () => {
  it.each([
    ['base', 11],
    ['high', 12],
    ['ultra', 13],
  ] as [LevelName, number][])(
    'agrees within 4e-6 m (normals 4e-6) at the %s level, also after a pose-only update',
    async (level, seed) => {
      const got = await requestGpuDevice();
      if (!got.ok) throw new Error(got.message);
      const model = await loadModel(new URL('/models/default/model.json', location.href));
      const kinematics = await Kinematics.load();
      // Where the model has pose correctives they take part (their sparse stage runs in WGSL).
      const diff = await compareGpuWithCpu(got.device, model, kinematics, level, seed);
      expect(diff.renderVertices).toBeGreaterThan(model.counts.V);
      expect(diff.positions).toBeLessThan(POSITION_BOUND);
      expect(diff.normals).toBeLessThan(NORMAL_BOUND);
      expect(diff.poseOnly.stages).toEqual(['correctives', ...subdivisionStages(level), 'skin', 'normals']);
      expect(diff.poseOnly.positions).toBeLessThan(POSITION_BOUND);
      expect(diff.poseOnly.normals).toBeLessThan(NORMAL_BOUND);
      got.device.destroy();
    },
  );
});
