/**
 * The stool under a seated body (`src/scene/Stool.ts`, `Body.showStool`): its top at the seat, the
 * lowest point of the pelvis' and upper thighs' skin, against the wasm CPU evaluator's whole base mesh
 * (every vertex whose largest skin weight is on those joints); its foot on the floor; hidden while the
 * body stands and when switched off.
 */

import { type Mesh, MeshBasicNodeMaterial } from 'three/webgpu';
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import type { ModelSource } from '../../src/model/ModelSource';
import { presetRotations } from '../../src/model/poses/jointRotations';
import { PRESETS } from '../../src/model/poses/presetData';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { loadDefaultModel } from './kinematicsModel';

const SEAT = ['root', 'spine05', 'pelvis.L', 'pelvis.R', 'upperleg01.L', 'upperleg01.R'];

describe('a stool under a seated body (default model, CPU backend)', () => {
  let kinematics: Kinematics;
  let model: AtlasModel;
  let source: ModelSource;
  beforeAll(async () => {
    kinematics = await Kinematics.load();
    model = await loadDefaultModel();
    source = toModelSource(model);
  });

  /**
   * The reference seat: the lowest base vertex whose largest skin weight is on a seat joint, by the CPU
   * evaluator, with the pose correctives or without them (as the stool's CPU skinning is).
   */
  const referenceSeat = (body: Body, correctives: boolean) => {
    const names = model.meta.joints.map((j) => j.name);
    const seat = new Set(SEAT.map((n) => names.indexOf(n)));
    const { joints, weights } = source.influences;
    const e = CpuEvaluator.create(kinematics, correctives ? source : { ...source, correctives: undefined }, 'base');
    try {
      e.setParams(body.params.getParams());
      e.evaluate();
      let low = Infinity;
      for (let v = 0; v * 3 < e.positions.length; v++) {
        let best = 0;
        for (let k = 1; k < 8; k++) if (weights[v * 8 + k] > weights[v * 8 + best]) best = k;
        if (seat.has(joints[v * 8 + best])) low = Math.min(low, e.positions[v * 3 + 1]);
      }
      return low;
    } finally {
      e.dispose();
    }
  };

  it('stands from the floor up to the seat in the sitting preset, and hides while the body stands or when off', () => {
    const body = Body.createCpu({ model, source, kinematics, material: new MeshBasicNodeMaterial() });
    body.setStandsOnFloor(true);
    const stool = body.getObjectByName('stool') as Mesh;
    body.showStool(true);
    // Standing (the rest pose), the seat is above the knees: no stool.
    expect(stool.visible).toBe(false);
    const sitting = PRESETS.find((p) => p.id === 'sitting');
    if (!sitting) throw new Error('no sitting preset');
    body.params.setParams({
      pose: {
        rotations: presetRotations(
          sitting,
          model.meta.joints.map((j) => j.name),
        ),
      },
    });
    body.update();
    expect(stool.visible).toBe(true);
    const top = stool.position.y + stool.scale.y / 2;
    const foot = stool.position.y - stool.scale.y / 2;
    // Measured: the foot 0 m from the floor; the top −1.3e-9 m from the skin's lowest seat point without
    // the correctives (the same skinning: exact but for f32), 2.83 cm above it with them (the correctives,
    // which the CPU skinning leaves out as FloorContact does, lower the buttocks' underside in this pose):
    // the seat sinks that far into the skin, as if pressed.
    expect(Math.abs(body.position.y + foot)).toBeLessThan(1e-6);
    expect(Math.abs(top - referenceSeat(body, false))).toBeLessThan(1e-8);
    const sunk = top - referenceSeat(body, true);
    expect(sunk).toBeGreaterThan(0);
    expect(sunk).toBeLessThan(0.05);
    body.showStool(false);
    expect(stool.visible).toBe(false);
    body.dispose();
  });
});
