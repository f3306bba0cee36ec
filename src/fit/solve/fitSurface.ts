import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';
import type { DistanceField } from './DistanceField';
import type { FitCamera } from './FitCamera';
import { levenbergMarquardt, type MinimiseOptions, type StopReason } from './LevenbergMarquardt';
import { PosedSurface } from './PosedSurface';
import { rasteriseMesh } from './rasteriseMesh';
import {
  DEFAULT_SILHOUETTE_WEIGHTS,
  type SilhouetteCorrespondences,
  SilhouetteFitProblem,
  type SilhouetteWeights,
} from './SilhouetteFitProblem';

/** Options of {@link fitSurface}. */
export interface SurfaceFitOptions extends Pick<MinimiseOptions, 'signal' | 'onIteration' | 'yieldControl'> {
  /** Weights over {@link DEFAULT_SILHOUETTE_WEIGHTS}. */
  weights?: Partial<SilhouetteWeights>;
  /** Rounds of outline selection (default 4). */
  rounds?: number;
  /** Levenberg–Marquardt iterations per round (default 10). */
  iterations?: number;
  /** At most this many mask outline points in the reverse term (default 600). */
  maskPoints?: number;
}

/** What {@link fitSurface} returns. */
export interface SurfaceFitResult {
  /** `[S]` β^s. */
  surface: Float64Array;
  /** E at β^s = 0 with the first round's outline. */
  initial: number;
  /** E at the end with the last round's outline. */
  final: number;
  /** E per term at the end. */
  terms: Record<string, number>;
  /** Iterations over all rounds. */
  iterations: number;
  /** Why the last round stopped. */
  reason: StopReason;
  /** Outline vertices in the last round. */
  outlineCount: number;
}

/**
 * The model's outline at `positions` `[V,3]`: contour vertices (`PosedSurface.contourVertices`) whose
 * projection lies within 2 mask pixels of a pixel the rasterised model does not cover (so a contour in
 * front of the body, an arm's over the torso, is left out), and at least 1 pixel inside the image.
 * @returns the vertices and `[n,2]` their projections, mask pixels
 */
export function outlineOf(
  surface: PosedSurface,
  positions: Float64Array,
  camera: FitCamera,
  field: DistanceField,
): { vertices: Int32Array; uv: Float64Array } {
  const { width: W, height: H } = field;
  const V = surface.vertexCount;
  const uv = new Float64Array(2 * V);
  camera.project(positions, uv);
  for (let v = 0; v < V; v++) {
    uv[2 * v] *= W / camera.width;
    uv[2 * v + 1] *= H / camera.height;
  }
  const covered = rasteriseMesh(uv, surface.faces, W, H);
  const vertices: number[] = [];
  const points: number[] = [];
  for (const v of surface.contourVertices(positions)) {
    const [u, w] = [uv[2 * v], uv[2 * v + 1]];
    if (!field.contains(u, w)) continue;
    const [x, y] = [Math.floor(u), Math.floor(w)];
    let edge = false;
    for (let j = Math.max(0, y - 2); j <= Math.min(H - 1, y + 2) && !edge; j++)
      for (let i = Math.max(0, x - 2); i <= Math.min(W - 1, x + 2); i++) if (!covered[j * W + i]) edge = true;
    if (!edge) continue;
    vertices.push(v);
    points.push(u, w);
  }
  return { vertices: Int32Array.from(vertices), uv: Float64Array.from(points) };
}

/** `[m,2]` the mask's outline: centres of person pixels with a 4-neighbour that is not, inside the image's 1-pixel border; every k-th to keep at most `limit`. */
export function maskOutline(field: DistanceField, limit: number): Float64Array {
  const { width: W, height: H, inside } = field;
  const all: number[] = [];
  for (let y = 1; y < H - 1; y++) {
    for (let x = 1; x < W - 1; x++) {
      const i = y * W + x;
      if (inside[i] && (!inside[i - 1] || !inside[i + 1] || !inside[i - W] || !inside[i + W]))
        all.push(x + 0.5, y + 0.5);
    }
  }
  const step = Math.max(1, Math.ceil(all.length / 2 / limit));
  const out: number[] = [];
  for (let k = 0; k < all.length / 2; k += step) out.push(all[2 * k], all[2 * k + 1]);
  return Float64Array.from(out);
}

/** Pairs each mask outline point with its nearest model outline vertex, within `maxDistance` mask pixels. */
function pair(
  points: Float64Array,
  outline: { vertices: Int32Array; uv: Float64Array },
  maxDistance: number,
): { maskPoints: Float64Array; maskVertices: Int32Array } {
  const kept: number[] = [];
  const vertices: number[] = [];
  const { uv } = outline;
  for (let k = 0; k < points.length / 2; k++) {
    const [px, py] = [points[2 * k], points[2 * k + 1]];
    let best = maxDistance * maxDistance;
    let at = -1;
    for (let n = 0; n < uv.length / 2; n++) {
      const d2 = (uv[2 * n] - px) ** 2 + (uv[2 * n + 1] - py) ** 2;
      if (d2 < best) {
        best = d2;
        at = n;
      }
    }
    if (at < 0) continue;
    kept.push(px, py);
    vertices.push(outline.vertices[at]);
  }
  return { maskPoints: Float64Array.from(kept), maskVertices: Int32Array.from(vertices) };
}

/**
 * Stage 3, the surface β^s from the person's mask with skeleton, pose and camera held (`body` with
 * later stages' angle `offsets`): rounds of (outline of the posed mesh at the current β^s, pairs of the
 * mask's outline with it, then Levenberg–Marquardt on {@link SilhouetteFitProblem} with them fixed), from
 * β^s = 0. Leaves the mesh's surface coefficients at zero.
 * @throws Error when the model has no surface components; the signal's reason when aborted
 */
export async function fitSurface(
  model: BodyKeypointModel,
  body: BodyState,
  offsets: Float64Array | null,
  camera: FitCamera,
  field: DistanceField,
  options: SurfaceFitOptions = {},
): Promise<SurfaceFitResult> {
  const weights = { ...DEFAULT_SILHOUETTE_WEIGHTS, ...options.weights };
  const surface = PosedSurface.create(model, body, offsets);
  const rounds = options.rounds ?? 4;
  const points = maskOutline(field, options.maskPoints ?? 600);
  let beta: Float64Array = new Float64Array(surface.componentCount);
  let initial = Number.NaN;
  let result = { energy: 0, terms: {} as Record<string, number>, reason: 'iteration limit' as StopReason };
  let iterations = 0;
  let outlineCount = 0;
  for (let round = 0; round < rounds; round++) {
    options.signal?.throwIfAborted();
    const outline = outlineOf(surface, surface.positions(beta), camera, field);
    const correspondences: SilhouetteCorrespondences = {
      outline: outline.vertices,
      ...(weights.reverse > 0
        ? pair(points, outline, 0.1 * field.personSize)
        : { maskPoints: new Float64Array(0), maskVertices: new Int32Array(0) }),
    };
    outlineCount = outline.vertices.length;
    const problem = new SilhouetteFitProblem(surface, camera, field, correspondences, weights);
    const fit = await levenbergMarquardt(problem, beta, {
      maxIterations: options.iterations ?? 10,
      signal: options.signal,
      yieldControl: options.yieldControl,
      onIteration: (r) => options.onIteration?.({ ...r, iteration: iterations + r.iteration }),
    });
    if (round === 0) initial = fit.initialEnergy;
    iterations += fit.iterations;
    beta = fit.state;
    result = fit;
  }
  return {
    surface: beta,
    initial,
    final: result.energy,
    terms: result.terms,
    iterations,
    reason: result.reason,
    outlineCount,
  };
}
