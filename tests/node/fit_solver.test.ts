/**
 * Stage 1 of the fitter on synthetic ground truth (`fitSynthetic.ts`: β^k and z from their priors, a
 * known camera, σ = 2 px noise, three dropped keypoints), its cancellation and its bad-input errors.
 * The fits are deterministic (seeded data, wasm and float64 arithmetic), so the bounds sit ~1.5x
 * above the measured means: 10x would not notice a solver that got twice as bad.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import { eulerToMatrix, rotationVectorToMatrix } from '../../src/fit/solve/rotation';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { errorsOf, type FitErrors, jointsOf, makeBody, random } from './fitSynthetic';
import { loadDefaultModel } from './kinematicsModel';
import { procrustesError } from './procrustes';

/** The fitted state back from a result (root rotation from its Euler angles). */
function stateOf(r: BodyFitResult): BodyState {
  const rot = r.parameters.pose.rotations;
  return {
    rootRotation: eulerToMatrix(rot[0], rot[1], rot[2]),
    translation: Float64Array.from(r.parameters.pose.translation),
    skeleton: Float64Array.from(r.parameters.skeleton.coefficients),
    latent: Float64Array.from(r.latent),
  };
}

describe('fitBody (stage 1) on synthetic bodies', () => {
  let model: BodyKeypointModel;
  beforeAll(async () => {
    model = BodyKeypointModel.create(await Kinematics.load(), await loadDefaultModel());
  });

  it('fits 5 bodies: means 2D 2.7 px, PA-MPJPE 16.7 mm, MPJPE 22.8 mm, stature 41 mm, bone lengths 5.4 mm RMS, part scales 0.013 log2 RMS (measured)', async () => {
    const all: FitErrors[] = [];
    for (const seed of [1, 2, 3, 4, 5]) {
      const body = makeBody(model, seed);
      const r = await fitBody(model, body.input);
      const e = errorsOf(model, body, stateOf(r), r.projected);
      all.push(e);
      console.log(`seed ${seed}: ${JSON.stringify(e, (_, v) => (typeof v === 'number' ? Number(v.toFixed(2)) : v))}`);
      expect(r.energies.map((s) => s.stage)).toEqual(['initialise', 'body']);
      expect(r.energies[1].final).toBeLessThan(r.energies[1].initial);
    }
    const mean = (k: keyof FitErrors) => all.reduce((s, e) => s + e[k], 0) / all.length;
    console.log(
      `means: ${(['reprojectionPx', 'droppedPx', 'paMpjpe', 'mpjpe', 'statureMm', 'scaleRms', 'lengthRmsMm'] as const).map((k) => `${k} ${mean(k).toFixed(3)}`).join(', ')}`,
    );
    expect(mean('reprojectionPx')).toBeLessThan(4.1);
    expect(mean('paMpjpe')).toBeLessThan(25);
    expect(mean('mpjpe')).toBeLessThan(34);
    expect(mean('statureMm')).toBeLessThan(62);
    expect(mean('lengthRmsMm')).toBeLessThan(8.1);
    expect(mean('scaleRms')).toBeLessThan(0.02);
  }, 120_000);

  it('fits upper-body views (legs invisible) of 5 bodies: upper-body PA-MPJPE 10.9 mm (9.2 mm with every keypoint), the unseen leg keypoints 78 px off, from the prior (means measured)', async () => {
    // Root, spine, neck, head, clavicles and arms (model joint indices); knees, ankles, heels, toes dropped.
    const upper = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18, 19, 39, 40, 41, 42, 43, 44, 45];
    const legs = [25, 26, 27, 28, 29, 30, 31, 32];
    const [partial, full, legErr] = [[], [], []] as number[][];
    for (const seed of [1, 2, 3, 4, 5]) {
      const body = makeBody(model, seed, { drop: 0 });
      const visibility = Float64Array.from(body.input.visibility);
      for (const k of legs) visibility[k] = 0.05;
      const cut = await fitBody(model, { ...body.input, visibility });
      const all = await fitBody(model, body.input);
      const truth = jointsOf(model, body.truth, upper);
      partial.push(1000 * procrustesError(jointsOf(model, stateOf(cut), upper), truth));
      full.push(1000 * procrustesError(jointsOf(model, stateOf(all), upper), truth));
      legErr.push(errorsOf(model, { ...body, dropped: legs }, stateOf(cut), cut.projected).droppedPx);
    }
    const mean = (a: number[]) => a.reduce((s, v) => s + v, 0) / a.length;
    console.log(
      `upper-body PA-MPJPE: ${mean(partial).toFixed(2)} mm with the legs invisible, ${mean(full).toFixed(2)} mm with all; ` +
        `the invisible leg keypoints ${mean(legErr).toFixed(1)} px from their truth`,
    );
    expect(mean(partial)).toBeLessThan(16.5);
    expect(mean(legErr)).toBeLessThan(117);
  }, 120_000);

  it('fits half-length views (hips and legs invisible, as in a portrait) of 5 bodies: upper-body PA-MPJPE 15.3 mm (mean measured; 10.9 with the hips seen)', async () => {
    const upper = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18, 19, 39, 40, 41, 42, 43, 44, 45];
    const hidden = [23, 24, 25, 26, 27, 28, 29, 30, 31, 32];
    const errors: number[] = [];
    for (const seed of [1, 2, 3, 4, 5]) {
      const body = makeBody(model, seed, { drop: 0 });
      const visibility = Float64Array.from(body.input.visibility);
      for (const k of hidden) visibility[k] = 0.05;
      const r = await fitBody(model, { ...body.input, visibility });
      errors.push(1000 * procrustesError(jointsOf(model, stateOf(r), upper), jointsOf(model, body.truth, upper)));
    }
    const mean = errors.reduce((s, v) => s + v, 0) / errors.length;
    console.log(
      `half-length views: upper-body PA-MPJPE ${errors.map((v) => v.toFixed(1)).join(', ')} mm, mean ${mean.toFixed(2)}`,
    );
    expect(mean).toBeLessThan(23);
  }, 120_000);

  it('fits side views (yaw 30°–150°) and back views (120°–240°): PA-MPJPE 9.2 mm, 2D 2.5 px (means of 4, measured)', async () => {
    const pa: number[] = [];
    const px: number[] = [];
    for (const yawCentre of [90, 180]) {
      for (const seed of [1, 2]) {
        const body = makeBody(model, seed, { yawCentre });
        const r = await fitBody(model, body.input);
        const e = errorsOf(model, body, stateOf(r), r.projected);
        pa.push(e.paMpjpe);
        px.push(e.reprojectionPx);
      }
    }
    const mean = (a: number[]) => a.reduce((s, v) => s + v, 0) / a.length;
    console.log(
      `side and back views: PA-MPJPE ${pa.map((v) => v.toFixed(1)).join(', ')} mm; 2D ${mean(px).toFixed(2)} px`,
    );
    expect(mean(pa)).toBeLessThan(14);
    expect(mean(px)).toBeLessThan(3.8);
  }, 120_000);

  it('measures PA-MPJPE by a similarity Procrustes: 0 for a rotated, scaled, moved copy; positive with one point moved', () => {
    const u = random(12);
    const a = Float64Array.from({ length: 60 }, () => u() - 0.5);
    const R = rotationVectorToMatrix([0.3, -1.1, 0.7]);
    const b = new Float64Array(60);
    for (let i = 0; i < 20; i++) {
      for (let r = 0; r < 3; r++) {
        b[3 * i + r] =
          1.7 * (R[3 * r] * a[3 * i] + R[3 * r + 1] * a[3 * i + 1] + R[3 * r + 2] * a[3 * i + 2]) + [0.2, -3, 5][r];
      }
    }
    expect(procrustesError(a, b)).toBeLessThan(1e-12);
    // No similarity undoes one moved point: the mean error is positive, and (the least-squares map
    // costing at most the original map's squared error, 0.2²) at most √(0.2²/n) by Cauchy–Schwarz.
    b[0] += 0.2;
    const e = procrustesError(a, b);
    expect(e).toBeGreaterThan(0);
    expect(e).toBeLessThan(Math.sqrt(0.04 / 20) + 1e-12);
  });

  it("stops within one iteration of a cancel, rejecting with the signal's reason", async () => {
    const body = makeBody(model, 1);
    const controller = new AbortController();
    let after = 0;
    const run = fitBody(model, body.input, {
      signal: controller.signal,
      onProgress: (p) => {
        if (controller.signal.aborted) after++;
        if (p.stage === 'body' && p.iteration === 2) controller.abort(new Error('user cancelled'));
      },
    });
    await expect(run).rejects.toThrow('user cancelled');
    expect(after).toBe(0);
    const early = new AbortController();
    early.abort(new Error('cancelled before the start'));
    await expect(fitBody(model, body.input, { signal: early.signal })).rejects.toThrow('cancelled before the start');
  });

  it('rejects bad input with a clear error', async () => {
    const body = makeBody(model, 2);
    const run = (change: Partial<typeof body.input>) => fitBody(model, { ...body.input, ...change });
    const nan = Float64Array.from(body.input.keypoints);
    nan[7] = Number.NaN;
    await expect(run({ keypoints: nan })).rejects.toThrow('keypoints[7] is NaN, not a finite number');
    await expect(run({ keypoints: Array.from(body.input.keypoints).slice(0, 64) })).rejects.toThrow(
      'keypoints has 64 values, expected 66',
    );
    await expect(run({ visibility: new Float64Array(32) })).rejects.toThrow('visibility has 32 values, expected 33');
    await expect(run({ depth: new Float64Array(30) })).rejects.toThrow('depth has 30 values, expected 33');
    await expect(run({ visibility: new Float64Array(33).fill(0.1) })).rejects.toThrow('no keypoint is visible');
    // A hidden hip is a half-length photo (fitted from the shoulders: above); a hidden shoulder is refused.
    const noShoulder = Float64Array.from(body.input.visibility);
    noShoulder[11] = 0;
    await expect(run({ visibility: noShoulder })).rejects.toThrow(
      'fit: both shoulders must be visible to start; not seen: leftShoulder',
    );
    await expect(run({ leftHand: { keypoints: new Float64Array(40) } })).rejects.toThrow(
      'leftHand.keypoints has 40 values, expected 42',
    );
    await expect(run({ face: { keypoints: new Float64Array(44), visibility: new Float64Array(22) } })).rejects.toThrow(
      'no face.keypoint is visible',
    );
    await expect(run({ imageWidth: 0 })).rejects.toThrow('image width must be a positive number');
    await expect(run({ focalLength35mm: -5 })).rejects.toThrow('FocalLengthIn35mmFilm must be a positive number');
  });
});
