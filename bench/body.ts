import {
  DirectionalLight,
  DirectRenderPipeline,
  MeshStandardNodeMaterial,
  PerspectiveCamera,
  Scene,
  WebGPURenderer,
} from 'three/webgpu';
import { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { Kinematics } from '../src/kinematics/Kinematics';
import type { AtlasModel } from '../src/model/AtlasModel';
import { loadModel } from '../src/model/loadModel';
import { LEVEL_NAMES, type LevelName } from '../src/model/lod';
import type { ModelSource } from '../src/model/ModelSource';
import { toModelSource } from '../src/model/toModelSource';
import { Body } from '../src/scene/Body';
import { compareGpuWithCpu } from '../tests/support/compareGpuCpu';
import { makeRandom } from '../tests/support/syntheticSkin';
import { baselineMesh } from './baselineMesh';
import { benchThreeBaseline } from './threeBaseline';
import { type BenchFact, type BenchRow, type BenchSuite, median } from './types';

const WIDTH = 640;
const HEIGHT = 480;

/** A renderer on the bench's canvas with the baseline's scene. */
export interface Setup {
  renderer: WebGPURenderer;
  /** Draws as the viewer does: output conversion in the material shaders, no output pass. */
  pipeline: DirectRenderPipeline;
  scene: Scene;
  camera: PerspectiveCamera;
}

/**
 * The baseline's scene: one directional light, the same camera, canvas and material.
 * @param trackTimestamp whether three.js times its render passes (`renderer.resolveTimestampsAsync`)
 */
export async function setupRenderer(device: GPUDevice, trackTimestamp = false): Promise<Setup> {
  const canvas = document.createElement('canvas');
  canvas.width = WIDTH;
  canvas.height = HEIGHT;
  const renderer = new WebGPURenderer({ canvas, device, antialias: false, trackTimestamp });
  await renderer.init();
  const scene = new Scene();
  const light = new DirectionalLight(0xffffff, 2);
  light.position.set(1, 2, 3);
  scene.add(light);
  const camera = new PerspectiveCamera(35, WIDTH / HEIGHT, 0.01, 100);
  camera.position.set(0, 0.9, 3.5);
  return { renderer, pipeline: new DirectRenderPipeline(renderer), scene, camera };
}

/** Times whole frames: parameter changes, wasm FK, evaluation, draw, GPU done. */
async function timeFrames(s: Setup, device: GPUDevice, frames: number, step: () => void): Promise<number> {
  const times: number[] = [];
  for (let f = -2; f < frames; f++) {
    const t0 = performance.now();
    step();
    s.pipeline.render(s.scene, s.camera);
    await device.queue.onSubmittedWorkDone();
    if (f >= 0) times.push(performance.now() - t0);
  }
  return median(times);
}

/** Bytes of the GPU buffers `device.createBuffer` allocates while `fn` runs. */
async function countBufferBytes(device: GPUDevice, fn: () => void | Promise<void>): Promise<number> {
  const original = device.createBuffer.bind(device);
  let bytes = 0;
  device.createBuffer = (d: GPUBufferDescriptor) => {
    bytes += d.size;
    return original(d);
  };
  try {
    await fn();
  } finally {
    device.createBuffer = original;
  }
  return bytes;
}

function randomizePose(body: Body, rnd: () => number): void {
  const r = body.params.rotations;
  const next = Array.from(r, () => (rnd() - 0.5) * 0.3);
  body.params.setParams({ pose: { rotations: next } });
}

function randomizeAll(body: Body, rnd: () => number): void {
  const p = body.params;
  p.setParams({
    surface: Array.from(p.surface, () => rnd() * 2 - 1),
    expression: Array.from(p.expression, () => rnd()),
  });
  randomizePose(body, rnd);
}

/**
 * The viewer's body at every level of detail: full-update and pose-only frames of the GPU pipeline
 * beside three.js's own SkinnedMesh (64 morph targets, 4 influences) on the same render mesh with the
 * same material, ten bodies at `high`, GPU memory per level, and the GPU-vs-CPU check at every level.
 */
export async function benchBody(device: GPUDevice, frames: number): Promise<BenchSuite> {
  const model: AtlasModel = await loadModel(new URL('/models/default/model.json', location.href));
  const kinematics = await Kinematics.load();
  const source = toModelSource(model);
  let gpuModel: BodyModelGpu<ModelSource> | null = null;
  const sharedBytes = await countBufferBytes(device, () => {
    gpuModel = new BodyModelGpu(device, source);
  });
  if (!gpuModel) throw new Error('no GPU model');
  const shared: BodyModelGpu<ModelSource> = gpuModel;
  const rnd = makeRandom(7);
  const rows: BenchRow[] = [];
  const facts: BenchFact[] = [
    { label: 'GPU memory, model data shared by all bodies (base)', value: sharedBytes / 2 ** 20, unit: 'MiB' },
  ];
  const s = await setupRenderer(device);
  // The baseline's material on both sides, so that the comparison is of evaluation, not shading.
  const material = new MeshStandardNodeMaterial({ color: 0xd8a48f, roughness: 0.6 });
  for (const level of LEVEL_NAMES) {
    const levelBytes = await countBufferBytes(device, () => {
      shared.level(level);
    });
    let body: Body | null = null;
    const bodyBytes = await countBufferBytes(device, () => {
      body = Body.createGpu({
        model,
        gpuModel: shared,
        renderer: s.renderer,
        kinematics,
        material,
        level: level as LevelName,
      });
      s.scene.add(body);
      s.pipeline.render(s.scene, s.camera);
    });
    if (!body) throw new Error('no body');
    const b: Body = body;
    const vertices = shared.level(level).level.mesh.vertexCount;
    const full = await timeFrames(s, device, frames, () => randomizeAll(b, rnd));
    const pose = await timeFrames(s, device, frames, () => randomizePose(b, rnd));
    const still = await timeFrames(s, device, frames, () => {});
    rows.push({ label: `ours, full update frame (${level})`, vertices, medianMs: full, runs: frames });
    rows.push({ label: `ours, pose-only frame (${level})`, vertices, medianMs: pose, runs: frames });
    rows.push({ label: `ours, draw only, nothing changed (${level})`, vertices, medianMs: still, runs: frames });
    s.scene.remove(b);
    b.dispose();
    const baseline = await benchThreeBaseline(baselineMesh(shared, level), device, Math.max(3, frames >> 1));
    rows.push(...baseline);
    const webgl = baseline.find((r) => r.label.includes('WebGL'))?.medianMs ?? Number.NaN;
    const diff = await compareGpuWithCpu(device, model, kinematics, level, 100 + LEVEL_NAMES.indexOf(level));
    facts.push(
      { label: `pose-only / WebGL baseline (${level})`, value: pose / webgl, unit: '×', goal: '≤ 0.2' },
      { label: `full update / WebGL baseline (${level})`, value: full / webgl, unit: '×', goal: '≤ 0.4' },
      { label: `GPU memory, level data shared by all bodies (${level})`, value: levelBytes / 2 ** 20, unit: 'MiB' },
      { label: `GPU memory per body, with three.js's buffers (${level})`, value: bodyBytes / 2 ** 20, unit: 'MiB' },
      { label: `max |GPU − CPU evaluator| position (${level})`, value: diff.positions, unit: 'm', goal: '≤ 1e-4' },
      { label: `max |GPU normal − f64 formula| (${level})`, value: diff.normals, unit: '', goal: '≤ 1e-4' },
    );
  }
  const many: Body[] = [];
  for (let i = 0; i < 10; i++) {
    const b = Body.createGpu({ model, gpuModel: shared, renderer: s.renderer, kinematics, material, level: 'high' });
    b.position.x = (i - 4.5) * 0.7;
    s.scene.add(b);
    many.push(b);
  }
  s.camera.position.set(0, 0.9, 9);
  const ten = await timeFrames(s, device, frames, () => {
    for (const b of many) randomizePose(b, rnd);
  });
  const tenFull = await timeFrames(s, device, frames, () => {
    for (const b of many) randomizeAll(b, rnd);
  });
  const highVertices = shared.level('high').level.mesh.vertexCount;
  rows.push({
    label: 'ours, 10 bodies pose-only frame (high)',
    vertices: 10 * highVertices,
    medianMs: ten,
    runs: frames,
  });
  rows.push({
    label: 'ours, 10 bodies full update frame (high)',
    vertices: 10 * highVertices,
    medianMs: tenFull,
    runs: frames,
  });
  for (const b of many) b.dispose();
  shared.destroy();
  s.renderer.dispose();
  return {
    name: 'body',
    method:
      `Default model, ${WIDTH}×${HEIGHT} canvas, whole frames (parameter change, wasm FK, GPU evaluation, draw, ` +
      `onSubmittedWorkDone). Full update: all ${model.counts.S} surface + ${model.counts.E} expression ` +
      'coefficients + a new pose; pose-only: a new pose. Both include the pose correctives (wasm MLP stage, WGSL ' +
      'sparse stage, then subdivision again). Both sides draw ' +
      'MeshStandardMaterial under one light. Baseline: three.js SkinnedMesh, 64 morph targets, 4 influences, ' +
      'same render mesh, new pose and morph weights every frame.',
    rows,
    facts,
  };
}
