/**
 * The body stands on the floor: FloorContact's lowest point (the base mesh's vertices skinned on the
 * CPU in TypeScript) against a plain formula on a tiny mesh, and on the default model against the
 * wasm CPU evaluator's whole posed mesh (correctives included), after skeleton, pose and surface edits.
 */
import { MeshBasicNodeMaterial } from 'three/webgpu';
import { beforeAll, describe, expect, it } from 'vitest';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import type { LevelName } from '../../src/model/lod';
import type { ModelSource } from '../../src/model/ModelSource';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { FloorContact } from '../../src/scene/FloorContact';
import { loadDefaultModel } from './kinematicsModel';

/** A column-major 4×4 translation. */
const translation = (x: number, y: number, z: number) => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1];

describe('FloorContact on a tiny mesh', () => {
  // Three vertices, two joints; vertex 2 is split half and half between them.
  const template = new Float32Array([0, 0, 0, 1, -1, 0, 0, 2, 1]);
  const joints = new Uint8Array(24);
  const weights = new Float32Array(24);
  weights[0] = 1; // vertex 0 → joint 0
  joints[8] = 1;
  weights[8] = 1; // vertex 1 → joint 1
  weights[16] = 0.5;
  joints[17] = 1;
  weights[17] = 0.5; // vertex 2 → both
  const basis = new Float32Array(9);
  basis[4] = -0.5; // surface component 0 lowers vertex 1 by half a metre per unit
  const source = {
    template,
    surface: { basis, rows: Uint32Array.from([0, 1, 2]), componentCount: 1 },
    influences: { joints, weights, jointCount: 2 },
  };

  it('gives the lowest skinned height, y = Σ w (G·x)_y, and follows the surface coefficients', () => {
    const contact = new FloorContact(source);
    // Vertex 2 lies above the feet (the lowest 15 % of the height) and is not one in four: left out.
    expect(Array.from(contact.candidates)).toEqual([0, 1]);
    // Joint 1 lifted by 3 m: vertex 1 at −1 + 3 = 2; vertex 0 stays at 0.
    const g = Float32Array.from([...translation(0, 0, 0), ...translation(0, 3, 0)]);
    expect(contact.lowestPoint(g, [0])).toBe(0);
    // Joint 1 lowered by 0.5 m: vertex 1 at −1.5, the lowest.
    g.set(translation(0, -0.5, 0), 16);
    expect(contact.lowestPoint(g, [0])).toBeCloseTo(-1.5, 6);
    // β = 2 moves vertex 1 down by a further metre before skinning.
    expect(contact.lowestPoint(g, [2])).toBeCloseTo(-2.5, 6);
    expect(contact.lowestPoint(g, [])).toBeCloseTo(-1.5, 6);
  });

  it('names what is wrong with a surface basis that does not cover every vertex', () => {
    const bad = { ...source, surface: { ...source.surface, rows: Uint32Array.from([0, 1]) } };
    expect(() => new FloorContact(bad)).toThrow(/surface basis must cover all 3 vertices/);
  });
});

describe('a body that stands on the floor (default model, CPU backend)', () => {
  let kinematics: Kinematics;
  let model: AtlasModel;
  let source: ModelSource;
  beforeAll(async () => {
    kinematics = await Kinematics.load();
    model = await loadDefaultModel();
    source = toModelSource(model);
  });

  /** The lowest vertex height of the whole mesh at `level`, from the wasm CPU evaluator: the reference. */
  const referenceLowest = (body: Body, level: LevelName) => {
    const e = CpuEvaluator.create(kinematics, source, level);
    try {
      e.setParams(body.params.getParams());
      e.evaluate();
      let low = Infinity;
      for (let i = 1; i < e.positions.length; i += 3) low = Math.min(low, e.positions[i]);
      return low;
    } finally {
      e.dispose();
    }
  };

  const makeBody = () => {
    const body = Body.createCpu({ model, source, kinematics, material: new MeshBasicNodeMaterial() });
    body.setStandsOnFloor(true);
    return body;
  };

  it('keeps its feet on y = 0 at length.lowerleg min and max, and after a pose and a surface edit', () => {
    const body = makeBody();
    const gaps: Record<string, number> = {};
    const lowerleg = model.meta.skeletalAttributes.find((a) => a.name === 'length.lowerleg.L');
    if (!lowerleg) throw new Error('the model has no length.lowerleg.L');
    for (const [name, value] of [
      ['rest', 0],
      ['lowerleg min', lowerleg.min],
      ['lowerleg max', lowerleg.max],
    ] as const) {
      body.params.setAttributeOffset('length.lowerleg.L', value);
      body.params.setAttributeOffset('length.lowerleg.R', value);
      body.update();
      gaps[name] = body.position.y + referenceLowest(body, 'base');
    }
    // Lifting the left thigh forward: the right foot alone carries the body.
    body.params.setJointRotation('upperleg01.L', [-0.6, 0, 0]);
    body.update();
    gaps['left thigh raised'] = body.position.y + referenceLowest(body, 'base');
    body.params.setSurface(0, 2.5);
    body.params.setSurface(1, -2.5);
    body.update();
    gaps.surface = body.position.y + referenceLowest(body, 'base');
    // Measured |gap| ≤ 1.5e-8 m in every case (f32 rounding: the correctives, which FloorContact leaves
    // out, do not move the lowest vertex here); bound 2e-7 m, far inside the few millimetres asked.
    for (const [name, gap] of Object.entries(gaps)) expect(Math.abs(gap), `${name}: ${gap} m`).toBeLessThan(2e-7);
    expect(body.params.translation).toEqual(new Float32Array(3));
    body.dispose();
  });

  it('floats above the floor by at most a few millimetres at the subdivided levels', () => {
    const body = makeBody();
    body.params.setAttributeOffset('length.lowerleg.L', 0.0995);
    body.update();
    const high = body.position.y + referenceLowest(body, 'high');
    // Finer vertices are convex combinations of the base's: never below (−1e-6 m for f32 rounding).
    // Measured 4.3e-4 m above; bound 4.3e-3 m.
    expect(high).toBeGreaterThan(-1e-6);
    expect(high).toBeLessThan(4.3e-3);
    body.dispose();
  });

  it('moves nothing when it does not stand on the floor, and goes back to y = 0 when switched off', () => {
    const body = makeBody();
    expect(body.position.y).toBeGreaterThan(0.5);
    body.setStandsOnFloor(false);
    expect(body.position.y).toBe(0);
    body.params.setAttributeOffset('length.lowerleg.L', 0.05);
    body.update();
    expect(body.position.y).toBe(0);
    body.dispose();
  });
});
