/**
 * The render page of the fitter's evaluation (driven by `scripts/fitRenders.mjs`): the app's own
 * renderer (`Viewer`, the GPU `Body` with the skin material and its texture masks) draws a
 * {@link RenderScene} through the solver's camera, a pinhole at the origin looking down −Z. The driver
 * takes the canvas's pixels as the PNG.
 */
import { CanvasTexture, Color, DirectionalLight, HemisphereLight, SRGBColorSpace, Vector3 } from 'three/webgpu';
import { BodyModelGpu } from '../../src/gpu/BodyModelGpu';
import { requestGpuDevice } from '../../src/gpu/requestGpuDevice';
import { Kinematics } from '../../src/kinematics/Kinematics';
import { loadModel } from '../../src/model/loadModel';
import { toModelSource } from '../../src/model/toModelSource';
import { Body } from '../../src/scene/Body';
import { createEyeMaterial } from '../../src/scene/eyeMaterial';
import { createSkinMaterial, loadSkinMasks } from '../../src/scene/skinMaterial';
import { Viewer } from '../../src/ui/Viewer';
import { random } from '../../tests/node/fitSynthetic';
import type { RenderBackground, RenderScene } from './renderScene';

declare global {
  interface Window {
    /** Set once the model is on the GPU: draws a scene; resolves when the frame is finished. */
    atlasFitRender?: { ok: true; render: (scene: RenderScene) => Promise<void> } | { ok: false; error: string };
  }
}

/** A background texture: plain, a linear gradient, or smooth value noise on a 12×16 grid with grain. */
function backgroundTexture(b: RenderBackground, width: number, height: number): CanvasTexture {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const g = canvas.getContext('2d');
  if (!g) throw new Error('no 2D canvas for the background');
  const hex = (c: number) => `#${c.toString(16).padStart(6, '0')}`;
  if (b.kind === 'plain') {
    g.fillStyle = hex(b.colors[0]);
    g.fillRect(0, 0, width, height);
  } else if (b.kind === 'gradient') {
    const r = 0.5 * Math.hypot(width, height);
    const [dx, dy] = [Math.cos(b.angle) * r, Math.sin(b.angle) * r];
    const grad = g.createLinearGradient(width / 2 - dx, height / 2 - dy, width / 2 + dx, height / 2 + dy);
    grad.addColorStop(0, hex(b.colors[0]));
    grad.addColorStop(1, hex(b.colors[1]));
    g.fillStyle = grad;
    g.fillRect(0, 0, width, height);
  } else {
    const u = random(b.noiseSeed);
    const small = document.createElement('canvas');
    [small.width, small.height] = [12, 16];
    const s = small.getContext('2d');
    if (!s) throw new Error('no 2D canvas for the background');
    const cell = s.createImageData(12, 16);
    for (let i = 0; i < 12 * 16; i++) {
      const t = u();
      for (let c = 0; c < 3; c++) {
        const shift = 16 - 8 * c;
        cell.data[4 * i + c] = ((b.colors[0] >> shift) & 255) * (1 - t) + ((b.colors[1] >> shift) & 255) * t;
      }
      cell.data[4 * i + 3] = 255;
    }
    s.putImageData(cell, 0, 0);
    g.imageSmoothingEnabled = true;
    g.imageSmoothingQuality = 'high';
    g.drawImage(small, 0, 0, width, height);
    const img = g.getImageData(0, 0, width, height);
    for (let i = 0; i < width * height; i++) {
      const grain = (u() - 0.5) * 24;
      for (let c = 0; c < 3; c++) img.data[4 * i + c] = Math.max(0, Math.min(255, img.data[4 * i + c] + grain));
    }
    g.putImageData(img, 0, 0);
  }
  const texture = new CanvasTexture(canvas);
  texture.colorSpace = SRGBColorSpace;
  return texture;
}

async function start(): Promise<(scene: RenderScene) => Promise<void>> {
  const got = await requestGpuDevice(navigator.gpu, {
    limits: { maxStorageBufferBindingSize: 1 << 30, maxBufferSize: 1 << 30 },
  });
  if (!got.ok) throw new Error(got.message);
  const canvas = document.getElementById('view') as HTMLCanvasElement;
  const [model, kinematics, masks] = await Promise.all([
    loadModel(new URL('/models/default/model.json', location.href), { graphs: false }),
    Kinematics.load(),
    loadSkinMasks(),
  ]);
  const skin = createSkinMaterial({ masks });
  const viewer = await Viewer.create(canvas, got.device);
  const gpuModel = new BodyModelGpu(got.device, toModelSource(model));
  const body = Body.createGpu({
    model,
    gpuModel,
    renderer: viewer.renderer,
    kinematics,
    material: [skin.material, createEyeMaterial().material],
  });
  viewer.scene.add(body);
  let failure: unknown = null;
  body.addEventListener('error', (e) => {
    failure = e.error;
  });
  const floor = viewer.scene.getObjectByName('floor');
  if (floor) floor.visible = false;
  const hemisphere = viewer.scene.children.find((o): o is HemisphereLight => o instanceof HemisphereLight);
  const [key, rim] = viewer.scene.children.filter((o): o is DirectionalLight => o instanceof DirectionalLight);
  if (!hemisphere || !key || !rim) throw new Error("the viewer's lights are not the three this page expects");
  return async (scene) => {
    const { width, height, light } = scene;
    canvas.style.width = `${width}px`;
    canvas.style.height = `${height}px`;
    viewer.resize();
    viewer.viewFrom(new Vector3(0, 0, 0), new Vector3(0, 0, -1), scene.camera.fovYDegrees);
    // The viewer keeps its orbit camera above the floor (y = 0), which lifts this one: put it back at
    // the solver's pinhole (the page never starts the viewer's loop, so nothing moves it after this).
    viewer.camera.position.set(0, 0, 0);
    viewer.camera.lookAt(0, 0, -1);
    viewer.camera.updateMatrixWorld();
    hemisphere.color.setHex(light.hemisphere.sky);
    hemisphere.groundColor.setHex(light.hemisphere.ground);
    hemisphere.intensity = light.hemisphere.intensity;
    for (const [lamp, spec] of [
      [key, light.key],
      [rim, light.rim],
    ] as const) {
      lamp.color.setHex(spec.color);
      lamp.intensity = spec.intensity;
      // A directional light shines from its position towards its target (the origin); the body is at
      // −Z in front of the camera, so the target moves there.
      const target = new Vector3(0, 0, scene.parameters.pose.translation[2]);
      lamp.target.position.copy(target);
      lamp.target.updateMatrixWorld();
      lamp.position.copy(target).add(new Vector3(...spec.direction).multiplyScalar(3));
    }
    const old = viewer.scene.background;
    viewer.scene.background = backgroundTexture(scene.background, width, height);
    if (old instanceof CanvasTexture) old.dispose();
    skin.setTone(new Color(scene.skinTone));
    body.params.setParams(scene.parameters);
    failure = null;
    body.update();
    await viewer.renderFrame();
    // A second frame: the first after a resize may draw before the new drawing buffer is in place.
    await viewer.renderFrame();
    if (failure) throw failure;
  };
}

start().then(
  (render) => {
    window.atlasFitRender = { ok: true, render };
  },
  (error: unknown) => {
    window.atlasFitRender = { ok: false, error: String(error) };
  },
);
