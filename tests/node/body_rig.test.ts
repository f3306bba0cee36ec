/**
 * A body's rig follows its parameters: forward kinematics and the correctives' MLP stage rerun on a
 * skeleton or pose change only, never on a surface or expression change.
 */
import { describe, expect, it } from 'vitest';
import { BodyRig } from '../../src/kinematics/BodyRig';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { BodyParameters } from '../../src/model/BodyParameters';
import { toCpuSource } from '../../src/model/cpu/cpuModelSource';
import { loadDefaultModel } from './kinematicsModel';

describe('BodyRig', async () => {
  const model = await loadDefaultModel();
  const kinematics = await Kinematics.load();
  const source = toCpuSource(model);

  it('reruns FK and the corrective MLP on a pose change, not on a surface or expression change', () => {
    const rig = BodyRig.create(kinematics, source);
    const params = new BodyParameters(model.meta);
    expect(rig.sync(params)).toBe(true);
    const h = rig.correctiveOutputs;
    expect(h).not.toBeNull();
    const atRest = Float32Array.from(h ?? []);
    // At the zero pose every feature is zero; bending the elbow changes the outputs.
    params.setSurface(0, 2);
    params.setExpression('jawOpen', 1);
    expect(rig.sync(params)).toBe(false);
    params.setJointRotation('lowerarm01.L', [0, 0, 1.2]);
    expect(rig.sync(params)).toBe(true);
    const bent = Float32Array.from(rig.correctiveOutputs ?? []);
    expect(bent.some((v, i) => v !== atRest[i])).toBe(true);
    expect(rig.sync(params)).toBe(false);
    rig.dispose();
  });

  it('clamps to the model limits and says how many values it clamped', () => {
    const rig = BodyRig.create(kinematics, source);
    const params = new BodyParameters(model.meta);
    const a = model.meta.skeletalAttributes[0];
    params.setAttribute(a.name, a.max + 1);
    rig.sync(params);
    expect(rig.clamped).toBeGreaterThanOrEqual(1);
    expect(rig.rig.attributes[0]).toBeCloseTo(a.max, 6);
    rig.dispose();
  });
});
