/** The OBJ export: the CPU evaluator's posed vertices, normals and the model's UVs, one face per quad. */
import { describe, expect, it } from 'vitest';
import { BodyExporter } from '../../src/export/BodyExporter';
import { CpuEvaluator } from '../../src/kinematics/CpuEvaluator';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { toModelSource } from '../../src/model/toModelSource';
import { loadDefaultModel } from './kinematicsModel';

describe('OBJ export', () => {
  it('writes the posed mesh to a micrometre, with UVs and normals per corner', async () => {
    const model = await loadDefaultModel();
    const kinematics = await Kinematics.load();
    const J = model.meta.joints.length;
    const rotations = new Float32Array(J * 3);
    rotations[model.meta.joints.findIndex((j) => j.name === 'lowerarm01.R') * 3] = 0.8;
    const params = { surface: [0.7, 0.3], pose: { rotations, translation: [0, 0.05, 0] } };
    const obj = new BodyExporter(kinematics, model).toObj(params);
    const lines = obj.split('\n');
    const of = (tag: string) => lines.filter((l) => l.startsWith(`${tag} `)).map((l) => l.split(' ').slice(1));
    const v = of('v').map((x) => x.map(Number));
    const faces = of('f');
    const source = toModelSource(model);
    const evaluator = CpuEvaluator.create(kinematics, source, 'base');
    evaluator.setParams(params);
    evaluator.evaluate();
    expect(v.length).toBe(source.baseMesh.vertexCount);
    let worst = 0;
    v.forEach((p, i) => {
      for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(p[c] - evaluator.positions[i * 3 + c]));
    });
    evaluator.dispose();
    console.log(`OBJ vertices vs the CPU evaluator: max ${worst.toExponential(2)} m`);
    expect(worst).toBeLessThan(6e-7); // 6 decimals: at most 5e-7 m of rounding (measured 5.0e-7)
    expect(of('vt').length).toBe(source.baseMesh.uvs.length / 2);
    expect(of('vn').length).toBe(v.length);
    expect(faces.length).toBe(source.baseMesh.quads.length / 4);
    const vt = of('vt').length;
    for (const f of faces) {
      expect(f.length === 3 || f.length === 4).toBe(true);
      for (const corner of f) {
        const [a, b, c] = corner.split('/').map(Number);
        expect(a >= 1 && a <= v.length && b >= 1 && b <= vt && c === a).toBe(true);
      }
    }
  });
});
