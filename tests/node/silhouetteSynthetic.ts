/**
 * Synthetic ground truth for stage 3 (the surface from the mask): the bodies of `fitSynthetic.ts` with a
 * surface β^s ~ N(0, 1) drawn from its prior, their mask rasterised from the crate's posed mesh at the
 * photo's 1080×1440 and handed to the fit at half that (a 2×2 box average, as `PhotoFitter` shrinks
 * perception's mask), optionally widened by "clothing" (a dilation of the full-resolution mask); and
 * the measures of docs/fitting.md, "Stage 3".
 */
import type { BodyKeypointModel, BodyState } from '../../src/fit/solve/BodyKeypointModel';
import type { MaskImage } from '../../src/fit/solve/DistanceField';
import { squaredDistanceTransform } from '../../src/fit/solve/distanceTransform';
import type { FitCamera } from '../../src/fit/solve/FitCamera';
import { rasteriseMesh } from '../../src/fit/solve/rasteriseMesh';
import { makeBody, normal, random, type SyntheticBody } from './fitSynthetic';
import { procrustesError } from './procrustes';

/** A synthetic body with a surface. */
export interface SurfaceBody extends SyntheticBody {
  /** `[S]` the true β^s. */
  surface: Float64Array;
}

/** The body of `makeBody(model, seed)` with β^s ~ N(0, 1) (its own stream, so the rest is unchanged). */
export function makeSurfaceBody(model: BodyKeypointModel, seed: number): SurfaceBody {
  const body = makeBody(model, seed);
  const n = normal(random(seed + 104729));
  const S = model.evaluator.meshes[0].sizes.surfaceCount;
  return { ...body, surface: Float64Array.from({ length: S }, () => n()) };
}

/** `[V,3]` the crate's posed base mesh at `state` with `surface` β^s (the mesh's coefficients are reset to 0 after). */
export function posedMesh(model: BodyKeypointModel, state: BodyState, surface: ArrayLike<number> | null): Float64Array {
  const mesh = model.evaluator.meshes[0];
  mesh.surfaceCoefficients.fill(0);
  if (surface) mesh.surfaceCoefficients.set(surface);
  model.poseRig(state, null, { rest: true });
  const out = Float64Array.from(mesh.positions);
  mesh.surfaceCoefficients.fill(0);
  model.poseRig(state, null, { rest: true });
  return out;
}

/**
 * The person's mask of `positions` `[V,3]` seen by `camera`: rasterised at the camera's resolution,
 * dilated by `dilatePx` pixels there (clothing), then box-averaged by `shrink` into probabilities.
 */
export function maskOf(
  model: BodyKeypointModel,
  positions: Float64Array,
  camera: FitCamera,
  dilatePx = 0,
  shrink = 2,
): MaskImage {
  const { width: W, height: H } = camera;
  const uv = new Float64Array((2 * positions.length) / 3);
  camera.project(positions, uv);
  let full = rasteriseMesh(uv, model.evaluator.meshes[0].faces, W, H);
  if (dilatePx > 0) {
    const d2 = squaredDistanceTransform(full, W, H);
    full = Uint8Array.from(d2, (d) => (d <= dilatePx * dilatePx ? 1 : 0));
  }
  const [w, h] = [Math.floor(W / shrink), Math.floor(H / shrink)];
  const data = new Float32Array(w * h);
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) {
      let s = 0;
      for (let j = 0; j < shrink; j++)
        for (let i = 0; i < shrink; i++) s += full[(y * shrink + j) * W + x * shrink + i];
      data[y * w + x] = s / (shrink * shrink);
    }
  return { width: w, height: h, data };
}

/** Mean per-vertex distance after a similarity Procrustes (PA-PVE), mm, over the first `count` vertices. */
export function paPve(a: Float64Array, b: Float64Array, count: number): number {
  return 1000 * procrustesError(a.subarray(0, 3 * count), b.subarray(0, 3 * count));
}

/** The enclosed volume of the mesh at `positions` `[V,3]` (quads as two triangles, divergence theorem), litres. */
export function volumeOf(model: BodyKeypointModel, positions: Float64Array): number {
  const f = model.evaluator.meshes[0].faces;
  const p = positions;
  const tet = (a: number, b: number, c: number) =>
    (p[3 * a] * (p[3 * b + 1] * p[3 * c + 2] - p[3 * b + 2] * p[3 * c + 1]) -
      p[3 * a + 1] * (p[3 * b] * p[3 * c + 2] - p[3 * b + 2] * p[3 * c]) +
      p[3 * a + 2] * (p[3 * b] * p[3 * c + 1] - p[3 * b + 1] * p[3 * c])) /
    6;
  let v = 0;
  for (let k = 0; k < f.length; k += 4) {
    v += tet(f[k], f[k + 1], f[k + 2]);
    if (f[k + 3] !== f[k + 2]) v += tet(f[k], f[k + 2], f[k + 3]);
  }
  return 1000 * Math.abs(v);
}

/** The height (y extent) of the rest-pose body with `state`'s skeleton and `surface`, mm. */
export function statureOf(model: BodyKeypointModel, state: BodyState, surface: ArrayLike<number> | null): number {
  const rest = model.createState();
  rest.skeleton.set(state.skeleton);
  const p = posedMesh(model, rest, surface);
  let [y0, y1] = [Infinity, -Infinity];
  for (let i = 1; i < p.length; i += 3) {
    y0 = Math.min(y0, p[i]);
    y1 = Math.max(y1, p[i]);
  }
  return 1000 * (y1 - y0);
}

/** The surface area of the mesh at `positions` `[V,3]`, m². */
export function areaOf(model: BodyKeypointModel, positions: Float64Array): number {
  const f = model.evaluator.meshes[0].faces;
  const p = positions;
  const tri = (a: number, b: number, c: number) => {
    const u = [0, 1, 2].map((k) => p[3 * b + k] - p[3 * a + k]);
    const v = [0, 1, 2].map((k) => p[3 * c + k] - p[3 * a + k]);
    return 0.5 * Math.hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
  };
  let area = 0;
  for (let k = 0; k < f.length; k += 4) {
    area += tri(f[k], f[k + 1], f[k + 2]);
    if (f[k + 3] !== f[k + 2]) area += tri(f[k], f[k + 2], f[k + 3]);
  }
  return area;
}
