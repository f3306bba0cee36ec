/**
 * A body's rig follows its parameters group by group: forward kinematics reruns on a skeleton, pose or
 * translation edit, the correctives' MLP stage (which reads only the pose features) on a pose edit only;
 * a surface or expression edit reruns neither.
 */
import { describe, expect, it } from 'vitest';
import { BodyRig } from '../../src/kinematics/BodyRig';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { BodyParameters } from '../../src/model/BodyParameters';
import { toModelSource } from '../../src/model/toModelSource';
import { loadDefaultModel } from './kinematicsModel';

describe('BodyRig', async () => {
  const model = await loadDefaultModel();
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);

  it('reruns FK on skeleton, pose and translation edits and the corrective MLP on pose edits only', () => {
    const rig = BodyRig.create(kinematics, source);
    const params = new BodyParameters(model.meta);
    expect(rig.sync(params)).toEqual({ transforms: true, correctives: true, pose: true });
    const h = rig.correctiveOutputs;
    expect(h).not.toBeNull();
    const atRest = Float32Array.from(h ?? []);
    params.setSurface(0, 2);
    params.setExpression('jawOpen', 1);
    expect(rig.sync(params)).toEqual({ transforms: false, correctives: false, pose: false });
    // A bone-length edit moves joints but leaves the pose features, and so the MLP's outputs, alone.
    const joints = Float32Array.from(rig.rig.jointPositions);
    const runs = rig.correctiveMlpRuns;
    params.setAttributeOffset('length.lowerarm.L', 0.02);
    expect(rig.sync(params)).toEqual({ transforms: true, correctives: false, pose: false });
    expect(rig.rig.jointPositions.some((v, i) => v !== joints[i])).toBe(true);
    params.setTranslation([0, 0.1, 0]);
    expect(rig.sync(params)).toEqual({ transforms: true, correctives: false, pose: false });
    expect(Array.from(rig.correctiveOutputs ?? [])).toEqual(Array.from(atRest));
    expect(rig.correctiveMlpRuns).toBe(runs);
    // At the zero pose every feature is zero; bending the elbow changes the outputs.
    params.setJointRotation('lowerarm01.L', [0, 0, 1.2]);
    expect(rig.sync(params)).toEqual({ transforms: true, correctives: true, pose: true });
    const bent = Float32Array.from(rig.correctiveOutputs ?? []);
    expect(bent.some((v, i) => v !== atRest[i])).toBe(true);
    expect(rig.sync(params)).toEqual({ transforms: false, correctives: false, pose: false });
    rig.dispose();
  });

  it('leaves the corrective MLP to another evaluator while the crate’s is off, and catches up when on', () => {
    const rig = BodyRig.create(kinematics, source);
    const reference = BodyRig.create(kinematics, source);
    const params = new BodyParameters(model.meta);
    rig.setCrateMlp(false);
    expect(rig.runsCorrectiveMlp).toBe(false);
    params.setJointRotation('lowerarm01.L', [0, 0, 1.2]);
    expect(rig.sync(params)).toEqual({ transforms: true, correctives: false, pose: true });
    expect(rig.correctiveOutputs).toBeNull();
    reference.sync(params);
    // On again: the current pose's h at once, without waiting for the next pose change.
    rig.setCrateMlp(true);
    expect(rig.sync(params)).toEqual({ transforms: false, correctives: false, pose: false });
    expect(Array.from(rig.correctiveOutputs ?? [])).toEqual(Array.from(reference.correctiveOutputs ?? [1]));
    rig.dispose();
    reference.dispose();
  });

  it('clamps attributes and angles above or below the model limits to those limits, and counts them', () => {
    const rig = BodyRig.create(kinematics, source);
    const params = new BodyParameters(model.meta);
    const lower = source.rotationMin;
    const upper = source.rotationMax;
    if (!lower || !upper) throw new Error('the default model has no joint limits');
    rig.sync(params);
    expect(rig.clamped, 'the zero pose lies within the limits').toBe(0);
    // The left elbow's bend (Z): one angle past each limit, one attribute past each.
    const elbow = model.meta.joints.findIndex((j) => j.name === 'lowerarm01.L');
    const [x, z] = [elbow * 3, elbow * 3 + 2];
    const [a0, a1] = [model.meta.skeletalAttributes[0], model.meta.skeletalAttributes[1]];
    params.setJointRotation(elbow, [upper[x] + 0.5, 0, lower[z] - 0.5]);
    // A quarter of each range beyond it: past the rig's clamp, inside BodyParameters' hard limits.
    params.setAttributeOffset(a0.name, a0.max + (a0.max - a0.min) / 4);
    params.setAttributeOffset(a1.name, a1.min - (a1.max - a1.min) / 4);
    rig.sync(params);
    expect(rig.clamped).toBe(4);
    // Clamped to the limits as stored (f32), exactly.
    expect(rig.rig.effectiveRotations[x]).toBe(upper[x]);
    expect(rig.rig.effectiveRotations[z]).toBe(lower[z]);
    expect(rig.rig.attributes[0]).toBe(Math.fround(a0.max));
    expect(rig.rig.attributes[1]).toBe(Math.fround(a1.min));
    rig.dispose();
  });
});
