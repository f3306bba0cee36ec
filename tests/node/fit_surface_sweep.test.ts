/**
 * Stage 3's weights, measured (docs/fitting.md, "Stage 3: surface from the silhouette"): a table of
 * weight choices on the tests' seeds and the defaults on held-out seeds. Slow, so it runs only when
 * asked: `ATLAS_SURFACE_SWEEP=1 npx vitest run --project node tests/node/fit_surface_sweep.test.ts`.
 */
import { describe, expect, it } from 'vitest';
import { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { DistanceField } from '../../src/fit/solve/DistanceField';
import { fitSurface } from '../../src/fit/solve/fitSurface';
import type { SilhouetteWeights } from '../../src/fit/solve/SilhouetteFitProblem';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadDefaultModel } from './kinematicsModel';
import { areaOf, makeSurfaceBody, maskOf, paPve, posedMesh, volumeOf } from './silhouetteSynthetic';

const CHOICES: [string, Partial<SilhouetteWeights>][] = [
  ['default', {}],
  [
    'symmetric (inside weight 1, inside and reverse scales 0.05)',
    { insideWeight: 1, insideScale: 0.05, reverseScale: 0.05 },
  ],
  ['no reverse term', { reverse: 0 }],
  ['reverse 10', { reverse: 10 }],
  ['outside scale 0.05', { outsideScale: 0.05 }],
  ['inside scale 0.004', { insideScale: 0.004 }],
  ['inside weight 0.1', { insideWeight: 0.1 }],
  ['outline 200', { outline: 200 }],
  ['outline 3200', { outline: 3200 }],
];

describe.skipIf(!process.env.ATLAS_SURFACE_SWEEP)('stage 3: weights', () => {
  it('prints PA-PVE (known skeleton and pose) and the growth under 6 px of clothing per weight choice', async () => {
    const atlas = await loadDefaultModel();
    const model = BodyKeypointModel.create(await Kinematics.load(), atlas);
    const count = atlas.meta.mesh.parts[0].vertexCount;
    const measure = async (seeds: number[], weights: Partial<SilhouetteWeights>) => {
      const m = { before: 0, after: 0, dressed: 0, growth: 0, ms: 0 };
      for (const seed of seeds) {
        const body = makeSurfaceBody(model, seed);
        const truth = posedMesh(model, body.truth, body.surface);
        const fitted = async (dilate: number) => {
          const field = DistanceField.fromMask(maskOf(model, truth, body.camera, dilate));
          const t0 = performance.now();
          const r = await fitSurface(model, body.truth, null, body.camera, field, { weights });
          m.ms += (performance.now() - t0) / (2 * seeds.length);
          return posedMesh(model, body.truth, r.surface);
        };
        const clean = await fitted(0);
        const wide = await fitted(6);
        m.before += paPve(posedMesh(model, body.truth, null), truth, count) / seeds.length;
        m.after += paPve(clean, truth, count) / seeds.length;
        m.dressed += paPve(wide, truth, count) / seeds.length;
        m.growth += (volumeOf(model, wide) - volumeOf(model, clean)) / areaOf(model, clean) / seeds.length;
      }
      return m;
    };
    const row = (name: string, m: Awaited<ReturnType<typeof measure>>) =>
      `| ${name} | ${m.before.toFixed(2)} → ${m.after.toFixed(2)} | ${m.dressed.toFixed(2)} | ${m.growth.toFixed(2)} | ${m.ms.toFixed(0)} |`;
    const lines = [
      '| weights | PA-PVE mm (mean → fitted) | PA-PVE mm, 6 px clothing | growth mm | ms a fit |',
      '| --- | --- | --- | --- | --- |',
    ];
    for (const [name, weights] of CHOICES) lines.push(row(name, await measure([1, 2, 3, 4, 5], weights)));
    lines.push(
      row('default, held-out seeds 100–109', await measure([100, 101, 102, 103, 104, 105, 106, 107, 108, 109], {})),
    );
    console.log(lines.join('\n'));
    expect(lines).toHaveLength(CHOICES.length + 3);
  }, 1_200_000);
});
