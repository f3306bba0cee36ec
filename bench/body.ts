import { DirectionalLight, HemisphereLight, PerspectiveCamera, Scene, WebGPURenderer } from 'three/webgpu';
import { BodyModelGpu } from '../src/gpu/BodyModelGpu';
import { loadModel } from '../src/model/loadModel';
import { LEVEL_NAMES, type LevelName } from '../src/model/lod';
import { toGpuSource } from '../src/model/toGpuSource';
import { BodyMesh } from '../src/scene/BodyMesh';
import { createSkinMaterial } from '../src/scene/skinMaterial';
import { makeRandom } from '../tests/support/syntheticSkin';
import { benchThreeBaseline } from './threeBaseline';
import { type BenchRow, type BenchSuite, median } from './types';

const WIDTH = 640;
const HEIGHT = 480;

/** Skinning transforms of a gentle random pose: small rotations about each joint's rest position. */
function randomPose(rest: Float32Array, J: number, rnd: () => number): Float32Array {
  const g = new Float32Array(J * 16);
  for (let j = 0; j < J; j++) {
    const a = (rnd() - 0.5) * 0.2;
    const [c, s] = [Math.cos(a), Math.sin(a)];
    const [px, py] = [rest[j * 3], rest[j * 3 + 1]];
    // Rotation about z through (px, py): x' = R(x − p) + p.
    g.set([c, s, 0, 0, -s, c, 0, 0, 0, 0, 1, 0, px - c * px + s * py, py - s * px - c * py, 0, 1], j * 16);
  }
  return g;
}

interface Setup {
  renderer: WebGPURenderer;
  scene: Scene;
  camera: PerspectiveCamera;
}

async function setupRenderer(device: GPUDevice): Promise<Setup> {
  const canvas = document.createElement('canvas');
  canvas.width = WIDTH;
  canvas.height = HEIGHT;
  const renderer = new WebGPURenderer({ canvas, device, antialias: false });
  await renderer.init();
  const scene = new Scene();
  scene.add(new HemisphereLight(0xffffff, 0x333333, 1.5));
  const light = new DirectionalLight(0xffffff, 2);
  light.position.set(1, 2, 3);
  scene.add(light);
  const camera = new PerspectiveCamera(35, WIDTH / HEIGHT, 0.01, 100);
  camera.position.set(0, 0, 3.5);
  return { renderer, scene, camera };
}

/** Times whole frames: parameter upload, evaluation, draw, GPU done. */
async function timeFrames(s: Setup, device: GPUDevice, frames: number, step: (f: number) => void): Promise<number> {
  const times: number[] = [];
  for (let f = -2; f < frames; f++) {
    const t0 = performance.now();
    step(f);
    s.renderer.render(s.scene, s.camera);
    await device.queue.onSubmittedWorkDone();
    if (f >= 0) times.push(performance.now() - t0);
  }
  return median(times);
}

/**
 * The viewer's body at every level of detail: full-update and pose-only frames of our GPU pipeline,
 * beside three.js's own SkinnedMesh (64 morph targets, 4 influences) drawing the same mesh, and ten
 * bodies at `high`.
 */
export async function benchBody(device: GPUDevice, frames: number): Promise<BenchSuite> {
  const model = await loadModel(new URL('/models/default/model.json', location.href));
  const source = toGpuSource(model);
  const gpuModel = new BodyModelGpu(device, source);
  const joints = new Float32Array(model.counts.J * 3);
  // Rest joint positions are the translations of T_j(0); the bench only needs plausible pivots.
  for (let j = 0; j < model.counts.J; j++) joints.set(model.template.subarray(j * 3, j * 3 + 3), j * 3);
  const rnd = makeRandom(7);
  const rows: BenchRow[] = [];
  const s = await setupRenderer(device);
  const { material } = createSkinMaterial();
  for (const level of LEVEL_NAMES) {
    const body = new BodyMesh(gpuModel, s.renderer, material, level as LevelName);
    s.scene.add(body);
    const vertices = gpuModel.level(level).level.mesh.vertexCount;
    const surface = new Float32Array(model.counts.S);
    const expressions = new Float32Array(model.counts.E);
    const full = await timeFrames(s, device, frames, () => {
      for (let i = 0; i < surface.length; i++) surface[i] = rnd() * 2 - 1;
      for (let i = 0; i < expressions.length; i++) expressions[i] = rnd();
      body.setSurface(surface);
      body.setExpressions(expressions);
      body.setSkinTransforms(randomPose(joints, model.counts.J, rnd));
    });
    const pose = await timeFrames(s, device, frames, () =>
      body.setSkinTransforms(randomPose(joints, model.counts.J, rnd)),
    );
    rows.push({ label: `ours, full update frame (${level})`, vertices, medianMs: full, runs: frames });
    rows.push({ label: `ours, pose-only frame (${level})`, vertices, medianMs: pose, runs: frames });
    const still = await timeFrames(s, device, frames, () => {});
    rows.push({ label: `ours, draw only, nothing changed (${level})`, vertices, medianMs: still, runs: frames });
    s.scene.remove(body);
    body.dispose();

    const lvl = gpuModel.level(level).level;
    // The baseline draws the same render mesh: rest positions subdivided on the CPU, same triangles.
    let rest = Float32Array.from(source.template);
    for (let l = 1; l <= LEVEL_NAMES.indexOf(level); l++) {
      const st = gpuModel.level(LEVEL_NAMES[l]).level.stencil;
      if (!st) continue;
      const fine = new Float32Array(st.rowCount * 3);
      for (let r = 0; r < st.rowCount; r++) {
        for (let k = st.rowOffsets[r]; k < st.rowOffsets[r + 1]; k++) {
          for (let a = 0; a < 3; a++) fine[r * 3 + a] += st.weights[k] * rest[st.cols[k] * 3 + a];
        }
      }
      rest = fine;
    }
    const positions = new Float32Array(lvl.render.renderVertices.length * 3);
    lvl.render.renderVertices.forEach((v, r) => {
      positions.set(rest.subarray(v * 3, v * 3 + 3), r * 3);
    });
    rows.push(
      ...(await benchThreeBaseline(
        { name: level, positions, index: lvl.render.index },
        device,
        Math.max(3, frames >> 1),
      )),
    );
  }
  const many: BodyMesh[] = [];
  for (let i = 0; i < 10; i++) {
    const b = new BodyMesh(gpuModel, s.renderer, material, 'high');
    b.position.x = (i - 4.5) * 0.7;
    s.scene.add(b);
    many.push(b);
  }
  s.camera.position.set(0, 0, 9);
  const ten = await timeFrames(s, device, frames, () => {
    for (const b of many) b.setSkinTransforms(randomPose(joints, model.counts.J, rnd));
  });
  rows.push({
    label: 'ours, 10 bodies pose-only frame (high)',
    vertices: 10 * gpuModel.level('high').level.mesh.vertexCount,
    medianMs: ten,
    runs: frames,
  });
  for (const b of many) b.dispose();
  gpuModel.destroy();
  s.renderer.dispose();
  return {
    name: 'body',
    method:
      `Default model, ${WIDTH}×${HEIGHT} canvas, whole frames (upload, evaluation, draw, onSubmittedWorkDone). Full update: ` +
      `${model.counts.S} surface + ${model.counts.E} expression coefficients + pose; pose-only: new skinning transforms. ` +
      'No pose correctives yet. Baseline: three.js SkinnedMesh, 64 morph targets, 4 influences, same render mesh.',
    rows,
  };
}
