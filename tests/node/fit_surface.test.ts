/**
 * Stage 3 fits on synthetic bodies with known β^s (docs/fitting.md, "Stage 3: surface from the
 * silhouette"): from the mean surface with skeleton and pose known, then through `fitBody` with stage 1
 * fitted; a mask widened by 6 px of "clothing"; the ablation switches, cancellation and bad masks.
 * `npx vitest run --project node tests/node/fit_surface.test.ts` prints the figures.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { DistanceField } from '../../src/fit/solve/DistanceField';
import { type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import { fitSurface } from '../../src/fit/solve/fitSurface';
import { eulerToMatrix } from '../../src/fit/solve/rotation';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadDefaultModel } from './kinematicsModel';
import { areaOf, makeSurfaceBody, maskOf, paPve, posedMesh, statureOf, volumeOf } from './silhouetteSynthetic';

function stateOf(r: BodyFitResult): BodyState {
  const rot = r.parameters.pose.rotations;
  return {
    rootRotation: eulerToMatrix(rot[0], rot[1], rot[2]),
    translation: Float64Array.from(r.parameters.pose.translation),
    skeleton: Float64Array.from(r.parameters.skeleton.coefficients),
    latent: Float64Array.from(r.latent),
  };
}

const mean = (a: number[]) => a.reduce((s, v) => s + v, 0) / a.length;

describe('stage 3: surface fits', () => {
  let model: BodyKeypointModel;
  let bodyVertices: number;
  beforeAll(async () => {
    const atlas = await loadDefaultModel();
    model = BodyKeypointModel.create(await Kinematics.load(), atlas);
    bodyVertices = atlas.meta.mesh.parts[0].vertexCount;
  });

  it('fits β^s of 5 bodies with skeleton and pose known: PA-PVE 5.5 → 3.2 mm (bounds: each drops, mean under 4.8 mm)', async () => {
    const before: number[] = [];
    const after: number[] = [];
    for (let seed = 1; seed <= 5; seed++) {
      const body = makeSurfaceBody(model, seed);
      const truth = posedMesh(model, body.truth, body.surface);
      const field = DistanceField.fromMask(maskOf(model, truth, body.camera));
      const t0 = performance.now();
      const r = await fitSurface(model, body.truth, null, body.camera, field);
      const ms = performance.now() - t0;
      before.push(paPve(posedMesh(model, body.truth, null), truth, bodyVertices));
      after.push(paPve(posedMesh(model, body.truth, r.surface), truth, bodyVertices));
      console.log(
        `seed ${seed}: PA-PVE ${before[seed - 1].toFixed(2)} → ${after[seed - 1].toFixed(2)} mm, ${r.iterations} iterations, ` +
          `${r.outlineCount} outline vertices, ${ms.toFixed(0)} ms`,
      );
      expect(after[seed - 1]).toBeLessThan(before[seed - 1]);
    }
    console.log(`known skeleton and pose: PA-PVE ${mean(before).toFixed(2)} → ${mean(after).toFixed(2)} mm`);
    expect(mean(after)).toBeLessThan(4.8);
  }, 240_000);

  it('grows less under 6 px of clothing: 2.7 mm along the normals against 4.5 mm for a symmetric term (bounds 4 mm and below the symmetric)', async () => {
    const growth: number[] = [];
    const symmetric: number[] = [];
    const stature: number[] = [];
    for (let seed = 1; seed <= 3; seed++) {
      const body = makeSurfaceBody(model, seed);
      const truth = posedMesh(model, body.truth, body.surface);
      const clean = DistanceField.fromMask(maskOf(model, truth, body.camera));
      const dressed = DistanceField.fromMask(maskOf(model, truth, body.camera, 6));
      const fitted = async (field: DistanceField, weights = {}) =>
        (await fitSurface(model, body.truth, null, body.camera, field, { weights })).surface;
      const cleanSurface = await fitted(clean);
      const wideSurface = await fitted(dressed);
      const base = posedMesh(model, body.truth, cleanSurface);
      const wide = posedMesh(model, body.truth, wideSurface);
      // Litres per m² are mm: the mean outward displacement.
      const grown = (x: Float64Array) => (volumeOf(model, x) - volumeOf(model, base)) / areaOf(model, base);
      growth.push(grown(wide));
      stature.push(statureOf(model, body.truth, wideSurface) - statureOf(model, body.truth, cleanSurface));
      // The reference: outside and inside alike, no reverse cut-off.
      const symmetricSurface = await fitted(dressed, { insideWeight: 1, insideScale: 0.05, reverseScale: 0.05 });
      symmetric.push(grown(posedMesh(model, body.truth, symmetricSurface)));
      console.log(
        `seed ${seed}: grew ${growth[seed - 1].toFixed(2)} mm (symmetric ${symmetric[seed - 1].toFixed(2)} mm), ` +
          `volume ${volumeOf(model, base).toFixed(1)} → ${volumeOf(model, wide).toFixed(1)} l, ` +
          `stature ${stature[seed - 1].toFixed(1)} mm, PA-PVE ${paPve(wide, truth, bodyVertices).toFixed(2)} mm`,
      );
    }
    console.log(
      `6 px dilation: grew ${mean(growth).toFixed(2)} mm, symmetric term ${mean(symmetric).toFixed(2)} mm, stature ${mean(stature).toFixed(1)} mm`,
    );
    expect(mean(growth)).toBeLessThan(4);
    expect(mean(growth)).toBeLessThan(mean(symmetric));
  }, 240_000);

  it('lowers the PA-PVE through fitBody with stage 1 fitted (+ mask): 22.6 → 21.8 mm on 3 bodies (bound: each drops)', async () => {
    const before: number[] = [];
    const after: number[] = [];
    for (let seed = 1; seed <= 3; seed++) {
      const body = makeSurfaceBody(model, seed);
      const truth = posedMesh(model, body.truth, body.surface);
      const stages = new Set<string>();
      const r = await fitBody(
        model,
        { ...body.input, mask: maskOf(model, truth, body.camera) },
        { onProgress: (p) => stages.add(p.stage) },
      );
      expect(stages.has('surface')).toBe(true);
      expect(r.parameters.surface).toHaveLength(model.evaluator.meshes[0].sizes.surfaceCount);
      const fitted = stateOf(r);
      before.push(paPve(posedMesh(model, fitted, null), truth, bodyVertices));
      after.push(paPve(posedMesh(model, fitted, r.parameters.surface), truth, bodyVertices));
      const s3 = r.energies.find((e) => e.stage === 'surface');
      console.log(
        `seed ${seed}: PA-PVE ${before[seed - 1].toFixed(2)} → ${after[seed - 1].toFixed(2)} mm; stage 3 ${s3?.iterations} iterations, ${s3?.milliseconds.toFixed(0)} ms`,
      );
      expect(after[seed - 1]).toBeLessThan(before[seed - 1]);
    }
    console.log(`fitted skeleton and pose: PA-PVE ${mean(before).toFixed(2)} → ${mean(after).toFixed(2)} mm`);
  }, 240_000);

  it('turns each data term off for the ablation (depth, mask), stops stage 3 on abort, names a bad mask', async () => {
    const body = makeSurfaceBody(model, 7);
    const mask = maskOf(model, posedMesh(model, body.truth, body.surface), body.camera);
    const quick = { schedule: [{ prior: 1, iterations: 5 }] };
    const off = await fitBody(model, { ...body.input, mask }, { ...quick, terms: { mask: false, depth: false } });
    expect(off.parameters.surface).toEqual([]);
    expect(off.energies.map((e) => e.stage)).not.toContain('surface');
    expect(off.energies[1].terms.depth).toBe(0);
    const withDepth = await fitBody(model, body.input, quick);
    expect(withDepth.energies[1].terms.depth).toBeGreaterThan(0);
    const controller = new AbortController();
    let after = 0;
    const run = fitBody(
      model,
      { ...body.input, mask },
      {
        ...quick,
        signal: controller.signal,
        onProgress: (p) => {
          if (controller.signal.aborted) after++;
          if (p.stage === 'surface' && p.iteration === 2) controller.abort(new Error('user cancelled'));
        },
      },
    );
    await expect(run).rejects.toThrow('user cancelled');
    expect(after).toBe(0);
    await expect(
      fitBody(model, { ...body.input, mask: { width: 10, height: 10, data: new Float32Array(99) } }),
    ).rejects.toThrow('fitBody: mask: data has 99 values, expected 10×10 = 100');
  }, 120_000);
});
