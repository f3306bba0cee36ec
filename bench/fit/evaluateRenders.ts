/**
 * The rendered evaluation in Node (docs/fitting.md, "Evaluation"; `node scripts/fitRenders.mjs
 * evaluate`): each render through the real pipeline, perception (`PosePipeline`, onnxruntime-web's
 * wasm EP, the shipped ONNX files) then the solver (`fitBody`) with the input `fitInput` makes of
 * perception's landmarks, as `PhotoFitter` does; once per configuration of the ablation; errors against
 * the render's truth (bench/fit/truth.ts).
 */
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import { fitInput, PhotoFitError } from '../../src/fit/PhotoFitter';
import { HandPipeline } from '../../src/fit/perception/HandPipeline';
import { PerceptionError } from '../../src/fit/perception/PerceptionError';
import { PosePipeline, type PoseResult } from '../../src/fit/perception/PosePipeline';
import type { RgbaImage } from '../../src/fit/perception/types';
import { BodyKeypointModel } from '../../src/fit/solve/BodyKeypointModel';
import { type BodyFitInput, type BodyFitOptions, type BodyFitResult, fitBody } from '../../src/fit/solve/fitBody';
import { eulerToMatrix } from '../../src/fit/solve/rotation';
import { VertexCentricModel } from '../../src/fit/solve/VertexCentricModel';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import { decodePng } from '../../tests/e2e/png';
import { vertexParts } from './bodyParts';
import { printTables } from './evaluationTables';
import type { RenderScene } from './renderScene';
import { cameraOf, errorsOf, evaluateBody, type RenderErrors } from './truth';

const MODELS = new URL('../../public/models/perception/', import.meta.url);

/** The default model with its graphs, and the solver's keypoint model of it (read from `public/`). */
export async function loadFitModel(): Promise<BodyKeypointModel> {
  const url = new URL('../../public/models/default/model.json', import.meta.url);
  const atlas = await loadModel(url, {
    read: async (u) => {
      const b = await readFile(u);
      return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
    },
  });
  return BodyKeypointModel.create(await Kinematics.load(), atlas);
}

/** The vertex-centric baseline of the default model (`VertexCentricModel`, built at load: a few seconds). */
export async function loadBaselineModel(): Promise<VertexCentricModel> {
  const url = new URL('../../public/models/default/model.json', import.meta.url);
  const atlas = await loadModel(url, {
    read: async (u) => {
      const b = await readFile(u);
      return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
    },
  });
  return VertexCentricModel.createVertexCentric(await Kinematics.load(), atlas);
}

/** Perception's pose pipeline in Node (one wasm thread). */
export async function loadPosePipeline(): Promise<PosePipeline> {
  ort.env.wasm.numThreads = 1;
  return PosePipeline.create(ort, async (file) => new Uint8Array(readFileSync(new URL(file, MODELS))));
}

/**
 * One row of the ablation: which data terms the solver gets. `depth` keeps perception's relative
 * depths (E_depth); `mask` hands perception's person mask to the solver as `input.mask`
 * (`{ width, height, data: [H,W] row-major probabilities }`) for the silhouette term once stage 3 reads
 * it; `options` are merged into `fitBody`'s (a term's switch, weights).
 */
export interface FitConfiguration {
  /** The row's name. */
  label: string;
  /** Keep E_depth. */
  depth: boolean;
  /** Pass the person mask. */
  mask?: boolean;
  /** Extra solver options. */
  options?: Partial<BodyFitOptions> & Record<string, unknown>;
  /**
   * The body model the solver fits: ours (default), or the vertex-centric baseline
   * (`VertexCentricModel`, the SMPLify-X analog). The errors are always against our model's truth.
   */
  model?: 'ours' | 'vertex-centric';
  /** Fit the hands too (stage 2) from perception's hand landmarks. */
  hands?: boolean;
}

/**
 * The paper's ablation: keypoints only, + depth, + mask. The mask row runs where the solver has stage 3
 * (`fitBody` reports a `surface` stage); {@link evaluateRenderFolder} drops it elsewhere.
 */
export const CONFIGURATIONS: readonly FitConfiguration[] = [
  { label: 'E_kps2d + priors, hands', depth: false, hands: true },
  { label: 'E_kps2d + E_depth + priors, hands', depth: true, hands: true },
  { label: 'E_kps2d + E_depth + E_mask + priors, hands', depth: true, mask: true, hands: true },
  { label: 'E_kps2d + E_depth + priors, no hands', depth: true },
  { label: 'vertex-centric baseline, E_kps2d + E_depth + priors, no hands', depth: true, model: 'vertex-centric' },
];

/** What must match for a row without the mask to be read off a mask row's stage 1. */
function stageOneKey(c: FitConfiguration): string {
  return JSON.stringify([c.depth, c.model ?? 'ours', c.hands === true, c.options ?? {}]);
}

/** Settings for `npm test`: stage 1's two phases cut to 10 + 25 iterations. */
export const FAST_SCHEDULE = [
  { prior: 10, iterations: 10 },
  { prior: 1, iterations: 25 },
] as const;

/** One render's outcome under one configuration. */
export type RenderOutcome =
  | {
      ok: true;
      errors: RenderErrors;
      detectionPx: number;
      perceptionMs: number;
      solveMs: number;
      iterations: number;
      /** The solver's stages that ran (`surface` where stage 3 fitted the mask). */
      stages: string[];
      /**
       * PA-PVE (mm) with one half of the fit replaced by the truth: `trueSkeleton` the fitted pose on the
       * true β^k, `truePose` the fitted β^k in the true pose (where the evaluation asked for parts).
       */
      swapped?: { trueSkeleton: number; truePose: number };
    }
  | { ok: false; failure: string };

/** A render: its scene and ground truth, and its pixels. */
export interface LoadedRender {
  scene: RenderScene;
  image: RgbaImage;
}

/** Reads `render-<seed>.json` and its PNG from `dir`. */
export function readRender(dir: string, name: string): LoadedRender {
  const scene = JSON.parse(readFileSync(join(dir, `${name}.json`), 'utf8')) as RenderScene;
  const png = decodePng(new Uint8Array(readFileSync(join(dir, `${name}.png`))));
  if (png.width !== scene.width || png.height !== scene.height) {
    throw new Error(`${name}.png is ${png.width}×${png.height}, its JSON says ${scene.width}×${scene.height}`);
  }
  return { scene, image: { width: png.width, height: png.height, data: png.data } };
}

/**
 * Perceives `render` once, then fits it under each configuration and measures the fit. The camera's
 * focal length is given to the solver as EXIF would give it (a PNG has none).
 */
export async function evaluateRender(
  model: BodyKeypointModel,
  pipeline: PosePipeline,
  render: LoadedRender,
  configurations: readonly FitConfiguration[] = CONFIGURATIONS,
  options: Partial<BodyFitOptions> = {},
  extra: { parts?: Uint8Array; baseline?: BodyKeypointModel; hands?: HandPipeline } = {},
): Promise<RenderOutcome[]> {
  const { parts, baseline } = extra;
  const { scene, image } = render;
  const t0 = performance.now();
  let pose: PoseResult;
  let input: BodyFitInput;
  try {
    pose = await pipeline.run(image);
    // Hands only where a row fits them (stage 2: the wrists' offsets and the hand pose from 21 landmarks each).
    const hands = extra.hands && configurations.some((c) => c.hands) ? await extra.hands.run(image) : undefined;
    input = fitInput(
      { width: scene.width, height: scene.height, exif: { focalLength35mm: scene.camera.focal35mm } },
      { pose, hands },
    );
  } catch (error) {
    const known = error instanceof PerceptionError || error instanceof PhotoFitError;
    if (!known) throw error;
    const failure = `${error.code}: ${error.message}`;
    return configurations.map(() => ({ ok: false, failure }));
  }
  const perceptionMs = performance.now() - t0;
  const truth = evaluateBody(model, scene.parameters);
  const t2d = new Float64Array(2 * model.count);
  cameraOf(scene).project(truth.keypoints, t2d);
  let [sum, n] = [0, 0];
  for (let k = 0; k < model.count; k++) {
    if (input.visibility[k] < 0.5) continue;
    sum += Math.hypot(input.keypoints[2 * k] - t2d[2 * k], input.keypoints[2 * k + 1] - t2d[2 * k + 1]);
    n++;
  }
  const detectionPx = sum / n;
  const out: RenderOutcome[] = new Array(configurations.length);
  // Stage 3 moves no joint and leaves stage 1's result as it was, so a row without the mask whose
  // stage 1 matches a mask row's is that fit's parameters before stage 3 (the mask rows run first).
  const stageOne = new Map<string, { parameters: BodyFitResult['parameters']; ms: number; iterations: number }>();
  const order = configurations
    .map((_, i) => i)
    .sort((a, b) => Number(!!configurations[b].mask) - Number(!!configurations[a].mask));
  const measure = (parameters: BodyFitResult['parameters']) => {
    const t = scene.parameters;
    const swapped = parts && {
      trueSkeleton: errorsOf(model, scene, truth, { ...parameters, skeleton: t.skeleton }).paPve,
      truePose: errorsOf(model, scene, truth, { ...parameters, pose: t.pose }).paPve,
    };
    return { swapped, errors: errorsOf(model, scene, truth, parameters, parts) };
  };
  for (const i of order) {
    const c = configurations[i];
    const reuse = c.mask ? undefined : stageOne.get(stageOneKey(c));
    if (reuse) {
      out[i] = {
        ok: true,
        ...measure(reuse.parameters),
        detectionPx,
        perceptionMs,
        solveMs: reuse.ms,
        iterations: reuse.iterations,
        stages: ['initialise', 'body'],
      };
      continue;
    }
    const solver = c.model === 'vertex-centric' ? baseline : model;
    if (!solver) throw new Error(`evaluateRender: the row "${c.label}" needs the vertex-centric model`);
    // Each term is switched both ways, by the input and by stage 3's `terms` option, so that the rows
    // mean the same before and after `fitInput` starts handing the solver the mask itself.
    const given: BodyFitInput & { mask?: unknown } = { ...input, depth: c.depth ? input.depth : undefined };
    if (!c.mask) delete given.mask;
    if (!c.hands) {
      delete given.leftHand;
      delete given.rightHand;
    } else given.mask ??= { width: image.width, height: image.height, data: pose.pose.mask };
    const terms = { depth: c.depth, mask: c.mask === true };
    const t1 = performance.now();
    try {
      const r = await fitBody(solver, given, { terms, ...options, ...c.options } as BodyFitOptions);
      const bodyIterations = r.energies.filter((e) => e.stage === 'body').reduce((sum, e) => sum + e.iterations, 0);
      if (c.mask) {
        const msOf = (stages: string[]) =>
          r.energies.filter((e) => stages.includes(e.stage)).reduce((sum, e) => sum + e.milliseconds, 0);
        const before = { ...r.parameters, surface: [] };
        stageOne.set(stageOneKey(c), {
          parameters: before,
          ms: msOf(['initialise', 'body', 'hands']),
          iterations: bodyIterations,
        });
        if (c.hands) {
          // Stage 2 only adds the hands' angles to stage 1's: stage 1's own are the state's again.
          const rot = r.parameters.pose.rotations;
          const state = {
            ...solver.createState(),
            rootRotation: eulerToMatrix(rot[0], rot[1], rot[2]),
            latent: Float64Array.from(r.latent),
          };
          const stage1 = { ...before, pose: { ...before.pose, rotations: Array.from(solver.rotationsOf(state)) } };
          stageOne.set(stageOneKey({ ...c, hands: false }), {
            parameters: stage1,
            ms: msOf(['initialise', 'body']),
            iterations: bodyIterations,
          });
        }
      }
      out[i] = {
        ok: true,
        ...measure(r.parameters),
        detectionPx,
        perceptionMs,
        solveMs: performance.now() - t1,
        iterations: bodyIterations,
        stages: r.energies.map((e) => e.stage as string),
      };
    } catch (error) {
      out[i] = { ok: false, failure: `fit: ${error instanceof Error ? error.message : String(error)}` };
    }
  }
  return out;
}

/** `[J]` the default model's joint names (model.json), for the body parts. */
export function jointNames(): string[] {
  const url = new URL('../../public/models/default/model.json', import.meta.url);
  const meta = JSON.parse(readFileSync(url, 'utf8')) as { joints: { name: string }[] };
  return meta.joints.map((j) => j.name);
}

/** Means of the successful outcomes' figures. */
export interface OutcomeSummary {
  fitted: number;
  failed: number;
  means: RenderErrors & { detectionPx: number; perceptionMs: number; solveMs: number; iterations: number };
  /** Median PA-MPJPE and PA-PVE, mm. */
  medians: { paMpjpe: number; paPve: number };
}

/** Summarises one configuration's outcomes. */
export function summarise(outcomes: RenderOutcome[]): OutcomeSummary {
  const ok = outcomes.filter((o) => o.ok);
  const mean = (f: (o: (typeof ok)[number]) => number) => ok.reduce((s, o) => s + f(o), 0) / ok.length;
  const median = (f: (o: (typeof ok)[number]) => number) => {
    const v = ok.map(f).sort((a, b) => a - b);
    return v.length % 2 ? v[v.length >> 1] : 0.5 * (v[v.length / 2 - 1] + v[v.length / 2]);
  };
  return {
    fitted: ok.length,
    failed: outcomes.length - ok.length,
    means: {
      paMpjpe: mean((o) => o.errors.paMpjpe),
      paPve: mean((o) => o.errors.paPve),
      mpjpe: mean((o) => o.errors.mpjpe),
      keypointPx: mean((o) => o.errors.keypointPx),
      boneMm: mean((o) => o.errors.boneMm),
      detectionPx: mean((o) => o.detectionPx),
      perceptionMs: mean((o) => o.perceptionMs),
      solveMs: mean((o) => o.solveMs),
      iterations: mean((o) => o.iterations),
    },
    medians: { paMpjpe: median((o) => o.errors.paMpjpe), paPve: median((o) => o.errors.paPve) },
  };
}

/**
 * Fits every render of `dir` (or the first `count`) under {@link CONFIGURATIONS} and prints a row per
 * render and the Markdown table of the means.
 */
export async function evaluateRenderFolder(
  dir: string,
  options: {
    count?: number;
    fast?: boolean;
    configurations?: readonly FitConfiguration[];
    /** Where to write every render's outcomes as JSON (optional). */
    json?: string;
    print: (line: string) => void;
  },
): Promise<OutcomeSummary[]> {
  const { print } = options;
  let configurations = options.configurations ?? CONFIGURATIONS;
  const names = readdirSync(dir)
    .filter((f) => /^render-\d+\.json$/.test(f))
    .map((f) => f.slice(0, -5))
    .sort((a, b) => Number(a.slice(7)) - Number(b.slice(7)))
    .slice(0, options.count);
  if (names.length === 0) throw new Error(`no render-<seed>.json in ${dir}: run node scripts/fitRenders.mjs render`);
  const model = await loadFitModel();
  const parts = vertexParts(model, jointNames());
  const baseline = configurations.some((c) => c.model === 'vertex-centric') ? await loadBaselineModel() : undefined;
  const pipeline = await loadPosePipeline();
  const hands = configurations.some((c) => c.hands)
    ? await HandPipeline.create(ort, async (file) => new Uint8Array(readFileSync(new URL(file, MODELS))))
    : undefined;
  const all: RenderOutcome[][] = configurations.map(() => []);
  const ceiling: RenderErrors[] = [];
  const records: unknown[] = [];
  const fit = options.fast ? { schedule: FAST_SCHEDULE } : {};
  try {
    for (const name of names) {
      const render = readRender(dir, name);
      const outcomes = await evaluateRender(model, pipeline, render, configurations, fit, { parts, baseline, hands });
      outcomes.forEach((o, i) => {
        all[i].push(o);
      });
      const cells = outcomes.map((o) =>
        o.ok ? `${o.errors.paMpjpe.toFixed(1)}/${o.errors.paPve.toFixed(1)} mm` : `failed (${o.failure})`,
      );
      const first = outcomes.find((o) => o.ok);
      const detected = first?.ok ? `detections ${first.detectionPx.toFixed(1)} px; ` : '';
      print(`${name}: ${detected}PA-MPJPE/PA-PVE ${cells.join(', ')}`);
      records.push({ name, background: render.scene.background.kind, camera: render.scene.camera, outcomes });
      // Written after every render, so that a long run cut short keeps what it measured.
      if (options.json) writeFileSync(options.json, `${JSON.stringify({ configurations, records }, null, 1)}\n`);
      // A mask row on a solver without stage 3 would repeat the depth row: dropped after the first render.
      if (all[0].length === 1) {
        const kept = configurations.filter((c, i) => {
          const o = outcomes[i];
          return !(c.mask && o.ok && !o.stages.includes('surface'));
        });
        if (kept.length < configurations.length) {
          print('(the mask rows are dropped: this solver ran no surface stage with the mask)');
          all.splice(0, all.length, ...configurations.flatMap((c, i) => (kept.includes(c) ? [all[i]] : [])));
          configurations = kept;
        }
      }
      const scene = render.scene;
      // The true skeleton and pose with the mean surface and no expressions: the best stage 1 can do.
      const p = scene.parameters;
      ceiling.push(errorsOf(model, scene, evaluateBody(model, p), { ...p, surface: [], expression: [] }, parts));
    }
  } finally {
    await pipeline.dispose();
    await hands?.dispose();
    model.dispose();
    baseline?.dispose();
  }
  const summaries = all.map(summarise);
  const where = `${names.length} renders (${names[0]} … ${names[names.length - 1]}) in ${dir}${options.fast ? ', fast schedule' : ''}`;
  printTables(print, where, configurations, all, ceiling);
  return summaries;
}
