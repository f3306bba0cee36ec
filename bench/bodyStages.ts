import * as THREE from 'three';
import { DirectRenderPipeline, MeshStandardNodeMaterial, WebGPURenderer } from 'three/webgpu';
import { BodyEvaluator } from '../src/gpu/BodyEvaluator';
import { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { StageTimer } from '../src/gpu/StageTimer';
import { Kinematics } from '../src/kinematics/Kinematics';
import { loadModel } from '../src/model/loadModel';
import { LEVEL_NAMES, type LevelName } from '../src/model/lod';
import { toModelSource } from '../src/model/toModelSource';
import { Body } from '../src/scene/Body';
import { makeRandom } from '../tests/support/syntheticSkin';
import { setupRenderer } from './body';
import { type BenchRow, type BenchSuite, median } from './types';

const WIDTH = 640;
const HEIGHT = 480;

/** Median per label over rounds of a {@link StageTimer}. */
function medians(rounds: Map<string, number>[]): Map<string, number> {
  const out = new Map<string, number>();
  for (const label of rounds[0]?.keys() ?? []) out.set(label, median(rounds.map((r) => r.get(label) ?? 0)));
  return out;
}

/** Whole-frame times of an empty scene: what a frame costs before anything is drawn. */
async function frameFloors(device: GPUDevice, frames: number): Promise<BenchRow[]> {
  const rows: BenchRow[] = [];
  const wait: number[] = [];
  for (let f = -2; f < frames; f++) {
    const t0 = performance.now();
    device.queue.submit([device.createCommandEncoder().finish()]);
    await device.queue.onSubmittedWorkDone();
    if (f >= 0) wait.push(performance.now() - t0);
  }
  rows.push({ label: 'empty submit + onSubmittedWorkDone', medianMs: median(wait), runs: frames });
  for (const api of ['webgl', 'webgpu', 'webgpu-direct'] as const) {
    const canvas = document.createElement('canvas');
    canvas.width = WIDTH;
    canvas.height = HEIGHT;
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x1d2026);
    const camera = new THREE.PerspectiveCamera(35, WIDTH / HEIGHT, 0.01, 100);
    const times: number[] = [];
    if (api === 'webgl') {
      const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
      const gl = renderer.getContext();
      const pixel = new Uint8Array(4);
      for (let f = -2; f < frames; f++) {
        const t0 = performance.now();
        renderer.render(scene, camera);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
        if (f >= 0) times.push(performance.now() - t0);
      }
      renderer.dispose();
    } else {
      const renderer = new WebGPURenderer({ canvas, device, antialias: false });
      await renderer.init();
      const pipeline = api === 'webgpu-direct' ? new DirectRenderPipeline(renderer) : renderer;
      for (let f = -2; f < frames; f++) {
        const t0 = performance.now();
        pipeline.render(scene, camera);
        await device.queue.onSubmittedWorkDone();
        if (f >= 0) times.push(performance.now() - t0);
      }
      renderer.dispose();
    }
    const what = {
      webgl: 'WebGLRenderer',
      webgpu: 'WebGPURenderer (output pass)',
      'webgpu-direct': 'WebGPURenderer, DirectRenderPipeline',
    }[api];
    rows.push({ label: `empty scene frame, ${what}`, medianMs: median(times), runs: frames });
  }
  return rows;
}

/** GPU time of the body's draw (three.js's render pass, timestamp queries) and its whole frame. */
async function drawTimes(
  device: GPUDevice,
  frames: number,
  shared: BodyModelGpu,
  make: (renderer: WebGPURenderer, level: LevelName) => Body,
): Promise<BenchRow[]> {
  const { renderer, pipeline: direct, scene, camera } = await setupRenderer(device, true);
  const rows: BenchRow[] = [];
  const pipelines = { 'output pass': renderer, DirectRenderPipeline: direct };
  for (const level of LEVEL_NAMES) {
    const body = make(renderer, level);
    scene.add(body);
    for (const [name, pipeline] of Object.entries(pipelines)) {
      const wall: number[] = [];
      const gpu: number[] = [];
      for (let f = -2; f < frames; f++) {
        const t0 = performance.now();
        pipeline.render(scene, camera);
        await device.queue.onSubmittedWorkDone();
        const t1 = performance.now();
        const ms = await renderer.resolveTimestampsAsync('render');
        if (f >= 0) {
          wall.push(t1 - t0);
          if (ms !== undefined) gpu.push(ms);
        }
      }
      rows.push({
        label: `draw only, ${name} (${level})`,
        vertices: shared.level(level).topology.renderCount,
        medianMs: median(wall),
        ...(gpu.length ? { gpuMedianMs: median(gpu) } : {}),
        runs: frames,
      });
    }
    scene.remove(body);
    body.dispose();
  }
  renderer.dispose();
  return rows;
}

/**
 * Where a body's frame goes: GPU time of every evaluation stage at each level (timestamp queries,
 * one compute pass per stage), the draw's render pass, and the cost of an empty frame in either
 * renderer, so that the body suite's ratios can be read against what cannot be removed.
 */
export async function benchBodyStages(device: GPUDevice, frames: number): Promise<BenchSuite> {
  const model = await loadModel(new URL('/models/default/model.json', location.href), { graphs: false });
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  const shared = new BodyModelGpu(device, source);
  const rows: BenchRow[] = [...(await frameFloors(device, frames))];
  const timestamps = device.features.has('timestamp-query');
  const rnd = makeRandom(11);
  const J = source.jointCount;
  const corr = shared.correctives;
  for (const level of LEVEL_NAMES) {
    const evaluator = new BodyEvaluator(shared, level);
    const transforms = new Float32Array(J * 16);
    const timer = timestamps ? new StageTimer(device) : null;
    const full: Map<string, number>[] = [];
    const pose: Map<string, number>[] = [];
    const poseWall: number[] = [];
    const fullWall: number[] = [];
    const poseSpan: number[] = [];
    const fullSpan: number[] = [];
    for (let f = -2; f < frames; f++) {
      for (const poseOnly of [false, true]) {
        if (!poseOnly) {
          evaluator.setSurface(Float32Array.from({ length: shared.surface.componentCount }, () => rnd() * 2 - 1));
          if (shared.expressions)
            evaluator.setExpressions(Float32Array.from({ length: shared.expressions.componentCount }, () => rnd()));
        }
        for (let j = 0; j < J; j++) transforms.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, rnd() * 1e-3, 0, 0, 1], j * 16);
        evaluator.setSkinTransforms(transforms);
        if (corr)
          evaluator.setCorrectiveOutputs(Float32Array.from({ length: corr.groupCount * corr.outputWidth }, rnd));
        const t0 = performance.now();
        const encoder = device.createCommandEncoder();
        evaluator.encode(encoder, timer ?? undefined);
        timer?.resolve(encoder);
        device.queue.submit([encoder.finish()]);
        await device.queue.onSubmittedWorkDone();
        const t1 = performance.now();
        const stages = timer ? await timer.read() : new Map<string, number>();
        if (f < 0) continue;
        (poseOnly ? pose : full).push(stages);
        (poseOnly ? poseWall : fullWall).push(t1 - t0);
        if (timer) (poseOnly ? poseSpan : fullSpan).push(timer.spanMs);
      }
    }
    const vertices = shared.level(level).level.mesh.vertexCount;
    for (const [label, ms] of medians(full))
      rows.push({
        label: `stage ${label}, full update (${level})`,
        vertices,
        gpuMedianMs: ms,
        runs: frames,
      });
    for (const [kind, wall, span] of [
      ['full update', fullWall, fullSpan],
      ['pose-only', poseWall, poseSpan],
    ] as const) {
      rows.push({
        label: `${kind} evaluation, no draw (${level})`,
        vertices,
        medianMs: median([...wall]),
        ...(span.length ? { gpuMedianMs: median([...span]) } : {}),
        runs: frames,
      });
    }
    timer?.destroy();
    evaluator.destroy(true);
  }
  const material = new MeshStandardNodeMaterial({ color: 0xd8a48f, roughness: 0.6 });
  rows.push(
    ...(await drawTimes(device, frames, shared, (renderer, level) =>
      Body.createGpu({ model, gpuModel: shared, renderer, kinematics, material, level }),
    )),
  );
  shared.destroy();
  return {
    name: 'body-stages',
    method:
      'GPU time per evaluation stage (timestamp queries around one compute pass per stage, median; a stage has no wall ' +
      'time of its own, so its rows give GPU time only), wall time of a full and of a pose-only evaluation without drawing (GPU: the span from ' +
      "the first stage's start to the last one's end, StageTimer.spanMs), GPU time of the body's render passes (three.js trackTimestamp) with three.js's default " +
      'output pass and with DirectRenderPipeline, and whole frames of an empty ' +
      `${WIDTH}×${HEIGHT} scene in WebGLRenderer (readPixels) and WebGPURenderer (onSubmittedWorkDone).`,
    rows,
  };
}
