import * as THREE from 'three';
import { DirectRenderPipeline, MeshStandardNodeMaterial, WebGPURenderer } from 'three/webgpu';
import { makeRandom } from '../tests/support/syntheticSkin';
import { type BenchRow, median } from './types';

/** A triangle mesh to render in the baseline. */
export interface BaselineMesh {
  /** Name of the level of detail. */
  name: string;
  /** `[V,3]` positions, metres, Y up. */
  positions: Float32Array;
  /** `[T*3]` triangle vertex indices. */
  index: Uint32Array;
}

/** Morph targets and influences per vertex of three.js's side of the comparison. */
export const BASELINE_MORPH_TARGETS = 64;
const BONES = 77;

interface Scene3 {
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  mesh: THREE.SkinnedMesh;
  bones: THREE.Bone[];
}

/**
 * Builds the same skinned, morphed mesh for either renderer: 64 relative morph targets of small random
 * offsets, 77 bones in a chain up the mesh's height, 4 influences per vertex by height.
 */
function buildScene(mesh: BaselineMesh, api: 'webgl' | 'webgpu'): Scene3 {
  // 'three' and 'three/webgpu' share one core build, so only the material differs between renderers.
  const T = THREE;
  const v = mesh.positions.length / 3;
  const rnd = makeRandom(v);
  const geometry = new T.BufferGeometry();
  geometry.setAttribute('position', new T.BufferAttribute(mesh.positions.slice(), 3));
  geometry.setIndex(new T.BufferAttribute(mesh.index, 1));
  geometry.computeVertexNormals();
  let minY = Number.POSITIVE_INFINITY;
  let maxY = Number.NEGATIVE_INFINITY;
  for (let i = 1; i < mesh.positions.length; i += 3) {
    minY = Math.min(minY, mesh.positions[i]);
    maxY = Math.max(maxY, mesh.positions[i]);
  }
  const skinIndex = new Uint16Array(v * 4);
  const skinWeight = new Float32Array(v * 4);
  for (let i = 0; i < v; i++) {
    const h = ((mesh.positions[i * 3 + 1] - minY) / (maxY - minY || 1)) * (BONES - 1);
    const b = Math.min(BONES - 2, Math.floor(h));
    const f = h - b;
    skinIndex.set([b, b + 1, Math.max(0, b - 1), Math.min(BONES - 1, b + 2)], i * 4);
    skinWeight.set([0.7 * (1 - f), 0.7 * f, 0.15, 0.15], i * 4);
  }
  geometry.setAttribute('skinIndex', new T.Uint16BufferAttribute(skinIndex, 4));
  geometry.setAttribute('skinWeight', new T.Float32BufferAttribute(skinWeight, 4));
  const morphs = [];
  for (let m = 0; m < BASELINE_MORPH_TARGETS; m++) {
    const d = new Float32Array(v * 3);
    for (let i = 0; i < d.length; i++) d[i] = (rnd() - 0.5) * 0.002;
    morphs.push(new T.Float32BufferAttribute(d, 3));
  }
  geometry.morphAttributes.position = morphs;
  geometry.morphTargetsRelative = true;
  const bones: THREE.Bone[] = [];
  for (let b = 0; b < BONES; b++) {
    const bone = new T.Bone();
    bone.position.y = b === 0 ? minY : (maxY - minY) / (BONES - 1);
    if (b > 0) bones[b - 1].add(bone);
    bones.push(bone);
  }
  const material =
    api === 'webgl'
      ? new THREE.MeshStandardMaterial({ color: 0xd8a48f, roughness: 0.6 })
      : new MeshStandardNodeMaterial({ color: 0xd8a48f, roughness: 0.6 });
  const skinned = new T.SkinnedMesh(geometry, material);
  skinned.add(bones[0]);
  skinned.bind(new T.Skeleton(bones));
  skinned.morphTargetInfluences = new Array(BASELINE_MORPH_TARGETS).fill(0);
  skinned.frustumCulled = false;
  const scene = new T.Scene();
  scene.background = new T.Color(0x1d2026);
  scene.add(skinned);
  const light = new T.DirectionalLight(0xffffff, 2);
  light.position.set(1, 2, 3);
  scene.add(light);
  const camera = new T.PerspectiveCamera(35, 4 / 3, 0.01, 100);
  camera.position.set(0, (minY + maxY) / 2, 3.5);
  return { scene, camera, mesh: skinned, bones };
}

/** A new pose and new morph weights each frame, as a customizer or animation would set. */
function animate(s: Scene3, frame: number): void {
  for (let b = 1; b < s.bones.length; b++) s.bones[b].rotation.z = 0.01 * Math.sin(frame + b);
  const w = s.mesh.morphTargetInfluences;
  if (w) for (let m = 0; m < w.length; m++) w[m] = 0.5 + 0.5 * Math.sin(frame * 0.7 + m);
}

/**
 * Times whole frames of three.js's own `SkinnedMesh` (64 morph targets, 4 influences): animation,
 * draw, and a wait until the GPU has finished, on a 640×480 canvas.
 * @param device WebGPU device for the WebGPURenderer side
 */
export async function benchThreeBaseline(mesh: BaselineMesh, device: GPUDevice, frames: number): Promise<BenchRow[]> {
  const v = mesh.positions.length / 3;
  const rows: BenchRow[] = [];
  {
    const canvas = document.createElement('canvas');
    canvas.width = 640;
    canvas.height = 480;
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    const gl = renderer.getContext();
    const s = buildScene(mesh, 'webgl');
    const pixel = new Uint8Array(4);
    const times: number[] = [];
    for (let f = -2; f < frames; f++) {
      const t0 = performance.now();
      animate(s, f);
      renderer.render(s.scene, s.camera);
      // readPixels waits for every command before it: the frame is finished when it returns.
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      if (f >= 0) times.push(performance.now() - t0);
    }
    renderer.dispose();
    rows.push({
      label: `three.js SkinnedMesh, WebGL (${mesh.name})`,
      vertices: v,
      medianMs: median(times),
      runs: frames,
    });
  }
  {
    const canvas = document.createElement('canvas');
    canvas.width = 640;
    canvas.height = 480;
    const renderer = new WebGPURenderer({ canvas, device, antialias: false });
    await renderer.init();
    // As the body side draws: the colour-space conversion in the material shaders, as WebGL does it.
    const pipeline = new DirectRenderPipeline(renderer);
    const s = buildScene(mesh, 'webgpu');
    const times: number[] = [];
    for (let f = -2; f < frames; f++) {
      const t0 = performance.now();
      animate(s, f);
      pipeline.render(s.scene, s.camera);
      await device.queue.onSubmittedWorkDone();
      if (f >= 0) times.push(performance.now() - t0);
    }
    renderer.dispose();
    rows.push({
      label: `three.js SkinnedMesh, WebGPU (${mesh.name})`,
      vertices: v,
      medianMs: median(times),
      runs: frames,
    });
  }
  return rows;
}
