/** What a viewer that draws on demand listens to: BodyParameters.onChange and Body's `changed` event. */
import { MeshBasicNodeMaterial } from 'three/webgpu';
import { describe, expect, it } from 'vitest';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { BodyParameters } from '../../src/model/BodyParameters';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { loadDefaultModel } from './kinematicsModel';

describe('change notifications', async () => {
  const model = await loadDefaultModel();

  it('BodyParameters tells its listeners once per accepted change, never for a rejected one', () => {
    const p = new BodyParameters(model.meta);
    let calls = 0;
    const stop = p.onChange(() => calls++);
    p.setSurface(0, 1);
    p.setSkeleton(0, 1);
    p.setAttributeOffset('length.lowerleg.L', 0.01);
    p.setExpression('jawOpen', 0.5);
    p.setJointRotation('head', [0, 0.1, 0]);
    p.setTranslation([0, 0, 1]);
    p.setParams({ surface: [0.5] });
    p.reset();
    p.markChanged('pose');
    expect(calls).toBe(9);
    expect(() => p.setSurface(0, Number.NaN)).toThrow();
    expect(() => p.setParams({ surface: [Number.NaN] })).toThrow();
    p.setParams({});
    expect(calls).toBe(9);
    stop();
    p.setSurface(0, 2);
    expect(calls).toBe(9);
  });

  it('Body dispatches `changed` for its parameters, its level and its overlay, and stops after dispose', async () => {
    const kinematics = await Kinematics.load();
    const body = Body.createCpu({
      model,
      source: toModelSource(model),
      kinematics,
      material: new MeshBasicNodeMaterial(),
    });
    let changed = 0;
    body.addEventListener('changed', () => changed++);
    body.params.setAttributeOffset('scale.body', 0.1);
    body.showSkeleton(true);
    body.setStandsOnFloor(true);
    body.setLevel('high');
    expect(changed).toBe(4);
    // Evaluating is not a change: a viewer drawing the frame must not be asked for another.
    body.update();
    expect(changed).toBe(4);
    body.dispose();
    body.params.setSurface(0, 1);
    expect(changed).toBe(4);
  });
});
