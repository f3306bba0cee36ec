/**
 * The synthetic evaluation set of docs/fitting.md, run by `node scripts/fitSynthetic.mjs [bodies]
 * [first seed]`: fits each body with and without the depth term and prints per-body errors, the means
 * and the stage timings; then the same bodies with hands and faces through stage 2.
 */
import { readFile } from 'node:fs/promises';
import * as ort from 'onnxruntime-web';
import { BodyKeypointModel, type BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { type BodyFitOptions, type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import type { Stage1Weights } from '../../src/fit/solve/KeypointFitProblem';
import { eulerToMatrix } from '../../src/fit/solve/rotation';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';
import { errorsOf, type FitErrors, faceErrorsOf, handErrorsOf, makeBody } from './fitSynthetic';

const COLUMNS: (keyof FitErrors)[] = [
  'reprojectionPx',
  'droppedPx',
  'paMpjpe',
  'mpjpe',
  'statureMm',
  'scaleRms',
  'lengthRmsMm',
];

function stateOf(r: BodyFitResult): BodyState {
  const rot = r.parameters.pose.rotations;
  return {
    rootRotation: eulerToMatrix(rot[0], rot[1], rot[2]),
    translation: Float64Array.from(r.parameters.pose.translation),
    skeleton: Float64Array.from(r.parameters.skeleton.coefficients),
    latent: Float64Array.from(r.latent),
  };
}

/**
 * The decoder's cost: one decode with and without its Jacobian in TypeScript, and one run of the same
 * graph in onnxruntime-web (wasm, one thread), which finite differences would need L + 1 times.
 */
async function timeDecoder(model: BodyKeypointModel, atlas: AtlasModel, print: (line: string) => void): Promise<void> {
  const dec = model.decoder;
  const L = dec.latentSize;
  const z = new Float64Array(L).fill(0.3);
  const angles = new Float64Array(3 * dec.joints.length);
  const jac = new Float64Array(angles.length * L);
  const time = async (f: () => unknown, n = 100) => {
    for (let i = 0; i < 10; i++) await f();
    const t = performance.now();
    for (let i = 0; i < n; i++) await f();
    return (performance.now() - t) / n;
  };
  const withJacobian = await time(() => dec.decode(z, angles, jac));
  const without = await time(() => dec.decode(z, angles));
  ort.env.wasm.numThreads = 1;
  const prior = atlas.meta.learned.posePrior;
  if (!prior) throw new Error('the model has no pose prior');
  const session = await ort.InferenceSession.create(new Uint8Array(atlas.file(prior.decoder)));
  const feed = { latent: new ort.Tensor('float32', new Float32Array(L).fill(0.3), [1, L]) };
  const run = await time(() => session.run(feed));
  await session.release();
  print(
    `decoder: ${withJacobian.toFixed(2)} ms with its Jacobian, ${without.toFixed(2)} ms without; onnxruntime-web ` +
      `${run.toFixed(2)} ms a run, ${((L + 1) * run).toFixed(0)} ms for a forward-difference Jacobian`,
  );
}

/** Cells: the part scales' log2 RMS with 3 decimals, the rest with 1. */
const format = (v: number, i: number) => v.toFixed(COLUMNS[i] === 'scaleRms' ? 3 : 1);

/** Fits `count` bodies from seed `first` on with `weights` over the defaults (and stage 1's `schedule`), prints a Markdown table per configuration. */
export async function runSyntheticSet(
  count: number,
  first: number,
  print: (line: string) => void,
  weights: Partial<Stage1Weights> = {},
  schedule?: BodyFitOptions['schedule'],
): Promise<void> {
  const url = new URL('../../public/models/default/model.json', import.meta.url);
  const atlas = await loadModel(url, {
    read: async (u) => {
      const b = await readFile(u);
      return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
    },
  });
  const model = BodyKeypointModel.create(await Kinematics.load(), atlas);
  await timeDecoder(model, atlas, print);
  for (const withDepth of [true, false]) {
    print(
      `\n${withDepth ? 'E_kps2d + E_depth + priors' : 'E_kps2d + priors (no depth)'}, ${count} bodies, seeds ${first}..${first + count - 1}\n`,
    );
    print(`| seed | ${COLUMNS.join(' | ')} | initialise ms | body ms | iterations |`);
    print(`|${' --- |'.repeat(COLUMNS.length + 4)}`);
    const sums: Record<string, number> = {};
    for (let seed = first; seed < first + count; seed++) {
      const body = makeBody(model, seed);
      const r = await fitBody(
        model,
        { ...body.input, depth: withDepth ? body.input.depth : undefined },
        { weights, schedule },
      );
      const e = errorsOf(model, body, stateOf(r), r.projected);
      const cells = [
        ...COLUMNS.map((k) => e[k]),
        r.energies[0].milliseconds,
        r.energies[1].milliseconds,
        r.energies[1].iterations,
      ];
      cells.forEach((v, i) => {
        sums[i] = (sums[i] ?? 0) + v / count;
      });
      print(`| ${seed} | ${cells.map(format).join(' | ')} |`);
    }
    print(`| mean | ${Object.values(sums).map(format).join(' | ')} |`);
  }
  print(`\nStage 2 on the same bodies with hands and faces: means\n`);
  print(
    '| hands mm (stage 1 → 2) | face mm (none → fitted) | initialise ms | body ms | hands ms (per hand) | expression ms |',
  );
  print('| --- | --- | --- | --- | --- | --- |');
  const m = { h1: 0, h2: 0, f1: 0, f2: 0, init: 0, body: 0, hands: 0, expression: 0 };
  for (let seed = first; seed < first + count; seed++) {
    const body = makeBody(model, seed, { hands: true, expression: true });
    const r = await fitBody(model, body.input, { weights, schedule });
    const fitted = stateOf(r);
    const offsets = Float64Array.from(r.parameters.pose.rotations).map((v, i) => v - model.rotationsOf(fitted)[i]);
    for (const side of ['left', 'right'] as const) {
      m.h1 += handErrorsOf(model, body, fitted, null, side).alignedMm / (2 * count);
      m.h2 += handErrorsOf(model, body, fitted, offsets, side).alignedMm / (2 * count);
    }
    m.f1 += faceErrorsOf(model, body, fitted, offsets, null).alignedMm / count;
    m.f2 += faceErrorsOf(model, body, fitted, offsets, Float64Array.from(r.parameters.expression)).alignedMm / count;
    const ms = (stage: string) =>
      r.energies.filter((e) => e.stage === stage).reduce((sum, e) => sum + e.milliseconds, 0);
    m.init += ms('initialise') / count;
    m.body += ms('body') / count;
    m.hands += ms('hands') / (2 * count);
    m.expression += ms('expression') / count;
  }
  print(
    `| ${m.h1.toFixed(1)} → ${m.h2.toFixed(1)} | ${m.f1.toFixed(2)} → ${m.f2.toFixed(2)} | ${m.init.toFixed(0)} | ${m.body.toFixed(0)} | ${m.hands.toFixed(0)} | ${m.expression.toFixed(0)} |`,
  );
  model.dispose();
}
