/**
 * The skin material on the default model, drawn as the app draws it (a CPU-evaluated `Body` with the
 * region masks of `public/assets/skin/`), on the WebGPU backend and on the WebGL 2 fallback:
 * - the region tints sit where the regions are: the lips' red is centred on the mouth and the whole
 *   tint is mirror-symmetric on the mirror-symmetric template (masks read mirrored in v put the lips'
 *   red on the left cheek);
 * - nothing tints the neck and upper back (mirrored masks put the fingernails' white there);
 * - what an open jaw reveals, the base mesh's mouth pocket, is drawn dark.
 * Each check compares the tinted material with the untinted one on the same picture. Lights are
 * symmetric about x = 0 and the orthographic cameras are centred on it.
 */
import {
  BufferAttribute,
  BufferGeometry,
  Color,
  DirectionalLight,
  HemisphereLight,
  type Material,
  Mesh,
  MeshBasicNodeMaterial,
  type Object3D,
  OrthographicCamera,
  RenderTarget,
  Scene,
  WebGPURenderer,
} from 'three/webgpu';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import type { AtlasModel } from '../../src/model/AtlasModel';
import { loadModel } from '../../src/model/loadModel';
import { LEVEL_NAMES, type LevelName } from '../../src/model/lod';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { createEyeMaterial } from '../../src/scene/eyeMaterial';
import { createSkinMaterial, loadSkinMasks, type SkinMasks } from '../../src/scene/skinMaterial';

const SIZE = 192;

/** Camera height and the half-size of the square it sees, metres; `back` looks from −Z. */
interface View {
  y: number;
  half: number;
  back?: boolean;
}
// The template's face, chin to brows (0.94 mm a pixel), and its neck and upper back.
const FACE: View = { y: 0.72, half: 0.09 };
const NAPE: View = { y: 0.6, half: 0.16, back: true };

/** RGBA8 pixels, rows in the order the backend returns them. */
type Picture = Uint8Array;

/** Labels each body face with its texture island: faces are joined where they share a uv index. */
function uvIslands(model: AtlasModel, bodyFaces: number): Int32Array {
  const faceUvs = model.tensor('mesh.faceUvs') as Uint32Array;
  const parent = Int32Array.from({ length: model.counts.NUV }, (_, i) => i);
  const find = (i: number): number => {
    let r = i;
    while (parent[r] !== r) r = parent[r];
    return r;
  };
  for (let f = 0; f < bodyFaces; f++) {
    for (let c = 1; c < 4; c++) parent[find(faceUvs[f * 4 + c])] = find(faceUvs[f * 4]);
  }
  const ids = new Map<number, number>();
  const island = new Int32Array(bodyFaces);
  for (let f = 0; f < bodyFaces; f++) {
    const root = find(faceUvs[f * 4]);
    if (!ids.has(root)) ids.set(root, ids.size);
    island[f] = ids.get(root) as number;
  }
  return island;
}

/** A renderer, a lit scene with one body in it, and an offscreen target to read pictures from. */
class Stage {
  readonly scene = new Scene();
  private readonly target = new RenderTarget(SIZE, SIZE);
  private constructor(
    private readonly renderer: WebGPURenderer,
    readonly body: Body,
    private readonly device: GPUDevice | null,
  ) {
    this.scene.background = new Color(0x000000);
    this.scene.add(new HemisphereLight(0xffffff, 0x404040, 2));
    this.scene.add(body);
  }

  static async create(backend: 'webgpu' | 'webgl', level: LevelName, model: AtlasModel): Promise<Stage> {
    const canvas = document.createElement('canvas');
    let device: GPUDevice | null = null;
    if (backend === 'webgpu') {
      const got = await requestGpuDevice();
      if (!got.ok) throw new Error(got.message);
      device = got.device;
    }
    const renderer = device ? new WebGPURenderer({ canvas, device }) : new WebGPURenderer({ canvas, forceWebGL: true });
    await renderer.init();
    const isWebGpu = (renderer.backend as { isWebGPUBackend?: boolean }).isWebGPUBackend === true;
    if (isWebGpu !== (backend === 'webgpu')) throw new Error(`asked for ${backend}, got the other backend`);
    const kinematics = await Kinematics.load();
    const body = Body.createCpu({
      model,
      source: toModelSource(model),
      kinematics,
      material: createSkinMaterial().material,
      level,
    });
    return new Stage(renderer, body, device);
  }

  get mesh(): Mesh<BufferGeometry, Material | Material[]> {
    const mesh = this.body.children.find((c: Object3D) => (c as { isBodyMesh?: boolean }).isBodyMesh);
    if (!mesh) throw new Error('no body mesh');
    return mesh as Mesh<BufferGeometry, Material | Material[]>;
  }

  /** Draws `scene` from `view`, with a light from the camera's side, and reads the picture. */
  async draw(view: View, scene: Scene = this.scene): Promise<Picture> {
    const camera = new OrthographicCamera(-view.half, view.half, view.half, -view.half, 0.01, 10);
    const z = view.back ? -2 : 2;
    camera.position.set(0, view.y, z);
    camera.lookAt(0, view.y, 0);
    const light = new DirectionalLight(0xffffff, 3);
    light.position.set(0, view.y + 1, z);
    light.target.position.set(0, view.y, 0);
    scene.add(light, light.target);
    this.body.update();
    this.renderer.setRenderTarget(this.target);
    this.renderer.render(scene, camera);
    const pixels = (await this.renderer.readRenderTargetPixelsAsync(this.target, 0, 0, SIZE, SIZE)) as Uint8Array;
    scene.remove(light, light.target);
    this.renderer.setRenderTarget(null);
    return pixels.slice();
  }

  /**
   * Draws each body face flat in red = 1 + its coarse face's texture island (eyes 255), background 0.
   * @param island `[body faces at base]` island of each face
   * @param childrenPerFace 4^level: faces of the drawn level per base face
   */
  async drawIslands(view: View, island: Int32Array, childrenPerFace: number): Promise<Picture> {
    this.body.update();
    const src = this.mesh.geometry;
    const position = src.getAttribute('position').array as Float32Array;
    const index = src.getIndex()?.array as Uint32Array;
    const positions = new Float32Array(index.length * 3);
    const colors = new Float32Array(index.length * 3);
    for (let i = 0; i < index.length; i++) {
      positions.set(position.subarray(index[i] * 3, index[i] * 3 + 3), i * 3);
      const face = Math.floor(i / 6 / childrenPerFace);
      colors[i * 3] = (face < island.length ? island[face] + 1 : 255) / 255;
    }
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(positions, 3));
    geometry.setAttribute('color', new BufferAttribute(colors, 3));
    const scene = new Scene();
    scene.background = new Color(0x000000);
    scene.add(new Mesh(geometry, new MeshBasicNodeMaterial({ vertexColors: true })));
    const picture = await this.draw(view, scene);
    geometry.dispose();
    return picture;
  }

  dispose(): void {
    this.body.dispose();
    this.target.dispose();
    this.renderer.dispose();
    this.device?.destroy();
  }
}

const channel = (p: Picture | Int16Array, i: number, c: number, stride: number) => p[i * stride + c];
const luminance = (p: Picture, i: number) => 0.2126 * p[i * 4] + 0.7152 * p[i * 4 + 1] + 0.0722 * p[i * 4 + 2];
const mirror = (i: number) => Math.floor(i / SIZE) * SIZE + (SIZE - 1 - (i % SIZE));
const mean = (values: number[]) => values.reduce((a, b) => a + b, 0) / values.length;

let model: AtlasModel;
let masks: SkinMasks;
let island: Int32Array;

beforeAll(async () => {
  model = await loadModel(new URL('/models/default/model.json', location.href), { graphs: false });
  masks = await loadSkinMasks();
  const body = model.meta.mesh.parts.find((p) => p.name === 'body');
  if (!body) throw new Error('no body part');
  island = uvIslands(model, body.faceCount);
});

describe.each([
  ['webgpu', 'base'],
  ['webgl', 'base'],
  ['webgpu', 'ultra'],
] as const)('skin material on the default model (%s, %s)', (backend, level) => {
  let stage: Stage;
  let plain: Material[];
  let tinted: Material[];
  beforeAll(async () => {
    stage = await Stage.create(backend, level, model);
    const eyes = createEyeMaterial().material;
    plain = [createSkinMaterial().material, eyes];
    tinted = [createSkinMaterial({ masks }).material, eyes];
  });
  afterAll(() => stage.dispose());

  /** Both materials' pictures from `view`, and the tinted minus the untinted one `[SIZE², 3]`. */
  async function tint(view: View) {
    stage.mesh.material = plain;
    const base = await stage.draw(view);
    stage.mesh.material = tinted;
    const shaded = await stage.draw(view);
    const diff = new Int16Array(SIZE * SIZE * 3);
    for (let i = 0; i < SIZE * SIZE; i++) {
      for (let c = 0; c < 3; c++) diff[i * 3 + c] = shaded[i * 4 + c] - base[i * 4 + c];
    }
    return { diff, base, shaded };
  }

  it('tints the lips red, centred on the mouth, and the face mirror-symmetrically', async () => {
    stage.body.params.reset();
    const { diff, base } = await tint(FACE);
    // The lips' tint takes most of the green away (tint 0.38 at weight 0.55); no other region does.
    const red: number[] = [];
    const asymmetry: number[] = [];
    for (let i = 0; i < SIZE * SIZE; i++) {
      const green = channel(diff, i, 1, 3);
      if (green < -20) red.push(i % SIZE);
      if (luminance(base, i) > 0) asymmetry.push(Math.abs(green - channel(diff, mirror(i), 1, 3)));
    }
    // Measured on SwiftShader, both backends: 431 red pixels (ultra 459) centred 0.09 px (0.14)
    // from the axis, mean |asymmetry| 0.025 (0.026). With the masks mirrored in v, as before the
    // fix: 163 pixels (166) 30.5 px = 2.9 cm to the body's left, mean asymmetry 0.94.
    expect(red.length).toBeGreaterThan(300);
    expect(Math.abs(mean(red) - (SIZE - 1) / 2)).toBeLessThan(2);
    expect(mean(asymmetry)).toBeLessThan(0.25);
  });

  it('leaves the neck and upper back untinted', async () => {
    stage.body.params.reset();
    const { diff } = await tint(NAPE);
    let worst = 0;
    for (const d of diff) worst = Math.max(worst, Math.abs(d));
    // Measured: 5 (of 255) at base and ultra. With the masks mirrored in v: 95.
    expect(worst).toBeLessThan(16);
  });

  it('draws what an open jaw reveals dark', async () => {
    const children = 4 ** LEVEL_NAMES.indexOf(level);
    const count = (p: Picture) => {
      const n = new Map<number, number>();
      for (let i = 0; i < SIZE * SIZE; i++) n.set(p[i * 4], (n.get(p[i * 4]) ?? 0) + 1);
      return n;
    };
    stage.body.params.reset();
    const closed = count(await stage.drawIslands(FACE, island, children));
    stage.body.params.setExpression('jawOpen', 1);
    const ids = await stage.drawIslands(FACE, island, children);
    const open = count(ids);
    // The island the open jaw reveals: skin islands whose visible area grows twentyfold. Measured:
    // one, the mouth pocket: 4 pixels with the jaw closed (ultra 26, along the lips), 1,050 open
    // (1,071).
    const revealed = [...open.keys()].filter(
      (k) => k !== 0 && k !== 255 && (open.get(k) ?? 0) > 20 * (closed.get(k) ?? 0),
    );
    expect(revealed.length).toBe(1);
    const inside: number[] = [];
    const skin: number[] = [];
    for (let i = 0; i < SIZE * SIZE; i++) {
      const code = ids[i * 4];
      if (code === revealed[0]) inside.push(i);
      else if (code !== 0 && code !== 255) skin.push(i);
    }
    expect(inside.length).toBeGreaterThan(500);
    const { base, shaded } = await tint(FACE);
    const lum = (p: Picture, at: number[]) => mean(at.map((i) => luminance(p, i)));
    // Measured (linear 8-bit luminance, base and ultra): inside 5.6 on average and 5.9 at most,
    // the skin 84. Untinted, as the pocket was drawn before the mouth mask, the inside is 142
    // against the skin's 86: it faces the camera and the light.
    expect(lum(base, inside)).toBeGreaterThan(0.5 * lum(base, skin));
    expect(lum(shaded, inside)).toBeLessThan(0.15 * lum(shaded, skin));
    expect(Math.max(...inside.map((i) => luminance(shaded, i)))).toBeLessThan(0.3 * lum(shaded, skin));
  });
});
