/**
 * The rendered evaluation set of the photo fitter (docs/fitting.md, "Evaluation"): a body drawn from
 * the model's priors with a held-out seed, a camera, a light and a background, as plain JSON that the
 * render page (bench/fit/render.ts) draws and the evaluation (bench/fit/evaluateRenders.ts) fits.
 * Everything is a function of the seed (mulberry32), so a set can be made again bit for bit.
 */
import type { BodyKeypointModel, BodyState } from '../../src/fit/solve/BodyKeypointModel';
import { FILM_DIAGONAL_MM, FitCamera } from '../../src/fit/solve/FitCamera';
import { multiply3, rotationVectorToMatrix } from '../../src/fit/solve/rotation';
import { normal, random } from '../../tests/node/fitSynthetic';
import type { RenderTruth } from './truth';

/** A body's parameters as `BodyParameters.setParams` takes them, every array at its full length. */
export interface RenderParameters {
  /** `[S]` β^s. */
  surface: number[];
  /** `[E]` β^f in [0, 1]. */
  expression: number[];
  /** `coefficients` `[K]` β^k, `attributeOffsets` `[A]` zeros. */
  skeleton: { coefficients: number[]; attributeOffsets: number[] };
  /** `rotations` `[J,3]` XYZ Euler radians (root: the camera-frame orientation), `translation` `[3]` metres. */
  pose: { rotations: number[]; translation: number[] };
}

/** The light of a render: the viewer's three lights with random strengths, directions and tints. */
export interface RenderLight {
  /** Hemisphere light: sky and ground colours (hex sRGB) and intensity. */
  hemisphere: { sky: number; ground: number; intensity: number };
  /** Key light: unit direction it shines from (camera frame), colour, intensity. */
  key: { direction: [number, number, number]; color: number; intensity: number };
  /** Rim light from behind the body. */
  rim: { direction: [number, number, number]; color: number; intensity: number };
}

/** The background: a plain colour, a linear gradient, or smooth value noise with grain. */
export interface RenderBackground {
  /** Which of the three. */
  kind: 'plain' | 'gradient' | 'noise';
  /** Two colours (hex sRGB): the plain one is the first; the gradient's ends; the noise's range. */
  colors: [number, number];
  /** The gradient's direction, radians from +x (image axes). */
  angle: number;
  /** Seed of the noise's grid and grain. */
  noiseSeed: number;
}

/** One render's scene and ground truth: what the page draws and what the fit is measured against. */
export interface RenderScene {
  /** The seed it all came from. */
  seed: number;
  /** Image size, pixels. */
  width: number;
  height: number;
  /**
   * The camera in the solver's convention (docs/fitting.md, "Camera"): a pinhole at the origin looking
   * down −Z, +Y up, principal point at the image centre, focal length `focalPx` pixels; the body's root
   * rotation and translation carry the extrinsics.
   */
  camera: { focalPx: number; focal35mm: number; fovYDegrees: number; elevationDegrees: number };
  /** The true parameters (the body's world frame is the camera's). */
  parameters: RenderParameters;
  /** `[L]` the pose prior's latent z the body pose was decoded from. */
  latent: number[];
  /** Base skin colour, hex sRGB. */
  skinTone: number;
  light: RenderLight;
  background: RenderBackground;
  /** In the saved JSON: the joints and keypoints at `parameters` (`scripts/fitRenders.mjs` adds it). */
  truth?: RenderTruth;
}

/** Options of {@link makeRenderScene}. */
export interface RenderSceneOptions {
  /** Image width and height, pixels (default 720×960). */
  width?: number;
  height?: number;
}

const DEG = Math.PI / 180;

/** Mixes two hex sRGB colours by `t` per channel. */
function mix(a: number, b: number, t: number): number {
  let out = 0;
  for (const shift of [16, 8, 0]) {
    const c = Math.round(((a >> shift) & 255) * (1 - t) + ((b >> shift) & 255) * t);
    out |= c << shift;
  }
  return out;
}

/** A random colour: hue anywhere, the lightness and saturation of a room's walls or a backdrop. */
function randomColor(u: () => number): number {
  const h = u();
  const s = 0.1 + 0.5 * u();
  const l = 0.15 + 0.7 * u();
  const f = (n: number) => {
    const k = (n + h * 12) % 12;
    const a = s * Math.min(l, 1 - l);
    return Math.round(255 * (l - a * Math.max(-1, Math.min(k - 3, 9 - k, 1))));
  };
  return (f(0) << 16) | (f(8) << 8) | f(4);
}

/** A unit vector from azimuth (about +Y, 0 = towards the camera, +Z) and elevation, radians. */
function direction(azimuth: number, elevation: number): [number, number, number] {
  return [Math.sin(azimuth) * Math.cos(elevation), Math.sin(elevation), Math.cos(azimuth) * Math.cos(elevation)];
}

/**
 * The scene of render `seed`: β^k, β^s and z ~ N(0, 1) (the priors), three expressions at U(0, 1);
 * the body turned by a yaw in ±60°, roll in ±6°, and seen from a camera elevation in [−10°, 25°] (the
 * body pitched towards the camera about its centre, which is the same view); a 35 mm-equivalent focal
 * length in [24, 70] mm; the body's keypoints spanning 55–90 % of the image height, shifted off centre
 * as far as keeps them in the frame; a skin tone between light and dark, random light, background.
 */
export function makeRenderScene(model: BodyKeypointModel, seed: number, options: RenderSceneOptions = {}): RenderScene {
  const { width = 720, height = 960 } = options;
  const u = random(seed);
  const n = normal(u);
  const ev = model.evaluator;
  const base = ev.meshes[0];
  const state: BodyState = model.createState();
  for (let i = 0; i < state.skeleton.length; i++) state.skeleton[i] = n();
  for (let i = 0; i < state.latent.length; i++) state.latent[i] = n();
  const surface = Array.from({ length: base.surfaceCoefficients.length }, () => n());
  const expression = new Array<number>(base.expressionCoefficients.length).fill(0);
  for (let picked = 0; picked < 3 && expression.length > 0; ) {
    const i = Math.floor(u() * expression.length);
    if (expression[i] !== 0) continue;
    expression[i] = u();
    picked++;
  }
  const yaw = (2 * u() - 1) * 60 * DEG;
  const roll = (2 * u() - 1) * 6 * DEG;
  const elevation = -10 + 35 * u();
  state.rootRotation = multiply3(
    rotationVectorToMatrix([elevation * DEG, 0, roll]),
    rotationVectorToMatrix([0, yaw, 0]),
  );
  const focal35mm = 24 + 46 * u();
  const focalPx = (focal35mm / FILM_DIAGONAL_MM) * Math.hypot(width, height);
  const camera = new FitCamera(width, height, focalPx);
  const parameters = (): RenderParameters => ({
    surface,
    expression,
    skeleton: { coefficients: Array.from(state.skeleton), attributeOffsets: new Array(ev.rig.attributeCount).fill(0) },
    pose: { rotations: Array.from(model.rotationsOf(state)), translation: Array.from(state.translation) },
  });
  const q = keypointsAt(model, parameters());
  let [y0, y1] = [Infinity, -Infinity];
  const c = [0, 0, 0];
  for (let k = 0; k < model.count; k++) {
    y0 = Math.min(y0, q[3 * k + 1]);
    y1 = Math.max(y1, q[3 * k + 1]);
    for (let a = 0; a < 3; a++) c[a] += q[3 * k + a] / model.count;
  }
  const fill = 0.55 + 0.35 * u();
  const depth = (focalPx * (y1 - y0)) / (fill * height);
  // The free margin, in metres at the body's depth, shared out at random on each axis.
  const spare = (1 - fill) * 0.8;
  const shiftX = (2 * u() - 1) * 0.5 * spare * ((width * depth) / focalPx) * 0.5;
  const shiftY = (2 * u() - 1) * 0.5 * spare * ((height * depth) / focalPx);
  state.translation = Float64Array.of(-c[0] + shiftX, -c[1] + shiftY, -c[2] - depth);
  const light: RenderLight = {
    hemisphere: {
      sky: mix(0xf4f0ea, randomColor(u), 0.25),
      ground: mix(0x3a3430, randomColor(u), 0.3),
      intensity: 0.5 + 1.3 * u(),
    },
    key: {
      direction: direction((2 * u() - 1) * 70 * DEG, (10 + 60 * u()) * DEG),
      color: mix(0xffe2c0, 0xdfe8ff, u()),
      intensity: 1 + 2.5 * u(),
    },
    rim: {
      direction: direction(Math.PI + (2 * u() - 1) * 60 * DEG, (10 + 40 * u()) * DEG),
      color: mix(0xffffff, randomColor(u), 0.3),
      intensity: 1.2 * u(),
    },
  };
  const kinds = ['plain', 'gradient', 'noise'] as const;
  const background: RenderBackground = {
    kind: kinds[Math.floor(u() * 3)],
    colors: [randomColor(u), randomColor(u)],
    angle: 2 * Math.PI * u(),
    noiseSeed: Math.floor(u() * 2 ** 31),
  };
  return {
    seed,
    width,
    height,
    camera: { focalPx, focal35mm, fovYDegrees: camera.toData().fovYDegrees, elevationDegrees: elevation },
    parameters: parameters(),
    latent: Array.from(state.latent),
    skinTone: mix(0xf1c6a8, 0x5a3a28, u()),
    light,
    background,
  };
}

/**
 * The model's 33 body keypoints `[33,3]` (camera frame, metres) at `parameters`, surface and expressions
 * included (the vertex keypoints sit on the mesh).
 */
export function keypointsAt(model: BodyKeypointModel, parameters: RenderParameters): Float64Array {
  const ev = model.evaluator;
  ev.setParams(parameters);
  ev.evaluate();
  model.keypoints.setRestVertices(ev.rig, ev.top);
  model.keypoints.evaluate(ev.rig, false);
  const q = Float64Array.from(model.keypoints.positions);
  // Back to the mean surface without expressions, where the solver expects the shared evaluator.
  ev.meshes[0].surfaceCoefficients.fill(0);
  ev.meshes[0].expressionCoefficients.fill(0);
  return q;
}
