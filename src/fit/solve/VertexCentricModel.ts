import { CpuEvaluator } from '../../kinematics/CpuEvaluator';
import type { KeypointDefinition } from '../../kinematics/KeypointEvaluator';
import type { Kinematics } from '../../kinematics/Kinematics';
import type { AtlasModel } from '../../model/AtlasModel';
import { toModelSource } from '../../model/toModelSource';
import { BodyKeypointModel, type BodyState } from './BodyKeypointModel';
import { solveCholesky, symmetricEigen } from './linalg';
import { PoseDecoder } from './PoseDecoder';

/** How {@link VertexCentricModel.createVertexCentric} builds the baseline. */
export interface VertexCentricOptions {
  /** Bodies drawn from the priors to fit the keypoint regressor on (default 40). */
  samples?: number;
  /** Vertices each keypoint is regressed from: the nearest on the mean body (default 32). */
  neighbours?: number;
  /** Seed of the sample bodies (default 1). */
  seed?: number;
}

/**
 * The vertex-centric baseline through the same solver (the SMPLify-X analog of docs/fitting.md): the
 * state's K shape coefficients b are the top-K principal components of the rest mesh (the SMPL recipe,
 * a PCA over raw vertices), each a direction in (β^k, β^s) jointly, so the skeleton follows the surface
 * and no coefficient moves one without the other; and every body keypoint is a linear regressor on the
 * posed vertices (least squares over bodies from the priors), so a keypoint moves with soft tissue.
 * The components come from the mesh's linearisation at the mean, D = [∂x/∂β^k, ∂x/∂β^s] `[3V, K+S]`
 * (β^k by central differences, β^s exactly): with β ~ N(0, I) the rest mesh's covariance is DDᵀ, whose
 * top-K eigenvectors are D·u_i for the top-K eigenvectors u_i of DᵀD, and (β^k, β^s) = U b with
 * b ~ N(0, I) is the prior on them. The pose, root and camera are ours (the VAE prior's latent), so
 * the comparison isolates the body model.
 */
export class VertexCentricModel extends BodyKeypointModel {
  /** `[K+S, K]` row-major U: (β^k; β^s) = U b. */
  readonly shapeBasis: Float64Array;
  /** `[K]` each component's variance in the rest mesh, m² summed over the vertices' coordinates. */
  readonly variances: Float64Array;
  /** The keypoint regressor: rows over `[joints (J); vertices (V)]`, vertex entries only. */
  readonly regressor: KeypointDefinition;
  private readonly surfaceCount: number;
  private readonly jacobianB: Float64Array;

  private constructor(
    decoder: PoseDecoder,
    evaluator: CpuEvaluator,
    kinematics: Kinematics,
    regressor: KeypointDefinition,
    shapeBasis: Float64Array,
    variances: Float64Array,
  ) {
    super(decoder, evaluator, kinematics.createKeypoints(evaluator.rig, regressor, evaluator.top), null, null);
    this.regressor = regressor;
    this.shapeBasis = shapeBasis;
    this.variances = variances;
    this.surfaceCount = evaluator.meshes[0].sizes.surfaceCount;
    this.jacobianB = new Float64Array(3 * this.count * evaluator.rig.componentCount);
  }

  /**
   * Builds the baseline of `model` (loaded with its graphs): the rest mesh's PCA and the regressor.
   * @throws Error when the model has no pose prior, no surface components or no body keypoints
   */
  static createVertexCentric(
    kinematics: Kinematics,
    model: AtlasModel,
    options: VertexCentricOptions = {},
  ): VertexCentricModel {
    const prior = model.meta.learned.posePrior;
    if (!prior) throw new Error('VertexCentricModel: the model has no pose prior (learned.posePrior)');
    const decoder = PoseDecoder.fromOnnx(model.file(prior.decoder), prior);
    const evaluator = CpuEvaluator.create(kinematics, toModelSource(model), 'base');
    const mesh = evaluator.meshes[0];
    const K = evaluator.rig.componentCount;
    const S = mesh.sizes.surfaceCount;
    if (S === 0) throw new Error('VertexCentricModel: the model has no surface components');
    const V = evaluator.positions.length / 3;
    const restOf = (skeleton: ArrayLike<number>, surface: ArrayLike<number>): Float64Array => {
      evaluator.setParams({ skeleton: { coefficients: skeleton }, surface, pose: { rotations: [], translation: [] } });
      evaluator.evaluate();
      return Float64Array.from(evaluator.positions);
    };
    // D `[3V, K+S]` column-major by blocks: the skeleton's columns by central differences of ±0.5σ.
    const columns: Float64Array[] = [];
    const zeroK = new Float64Array(K);
    const zeroS = new Float64Array(S);
    for (let k = 0; k < K; k++) {
      const plus = zeroK.slice();
      const minus = zeroK.slice();
      plus[k] = 0.5;
      minus[k] = -0.5;
      const a = restOf(plus, zeroS);
      const b = restOf(minus, zeroS);
      columns.push(a.map((x, i) => x - b[i]));
    }
    restOf(zeroK, zeroS);
    const skin = skinMatrices(evaluator);
    const basis = mesh.surfaceBasis;
    for (let s = 0; s < S; s++) {
      const col = new Float64Array(3 * V);
      for (let v = 0; v < V; v++) {
        const d = 3 * (s * V + v);
        for (let r = 0; r < 3; r++) {
          const m = 9 * v + 3 * r;
          col[3 * v + r] = skin[m] * basis[d] + skin[m + 1] * basis[d + 1] + skin[m + 2] * basis[d + 2];
        }
      }
      columns.push(col);
    }
    const n = K + S;
    const gram = new Float64Array(n * n);
    for (let i = 0; i < n; i++) {
      for (let j = i; j < n; j++) {
        let s = 0;
        const [ci, cj] = [columns[i], columns[j]];
        for (let x = 0; x < ci.length; x++) s += ci[x] * cj[x];
        gram[i * n + j] = s;
        gram[j * n + i] = s;
      }
    }
    const { values, vectors } = symmetricEigen(gram, n);
    const shapeBasis = new Float64Array(n * K);
    for (let r = 0; r < n; r++) for (let c = 0; c < K; c++) shapeBasis[r * K + c] = vectors[r * n + c];
    const regressor = regressKeypoints(kinematics, model, evaluator, options);
    evaluator.setParams({ skeleton: { coefficients: zeroK }, surface: zeroS });
    return new VertexCentricModel(decoder, evaluator, kinematics, regressor, shapeBasis, values.slice(0, K));
  }

  /** (β^k, β^s) = U b, with b the state's `skeleton` slot. */
  override shapeOf(state: BodyState): { skeleton: Float64Array; surface: Float64Array } {
    const K = this.evaluator.rig.componentCount;
    const S = this.surfaceCount;
    const b = state.skeleton;
    const out = new Float64Array(K + S);
    for (let r = 0; r < K + S; r++) {
      let s = 0;
      for (let c = 0; c < K; c++) s += this.shapeBasis[r * K + c] * b[c];
      out[r] = s;
    }
    return { skeleton: out.subarray(0, K), surface: out.subarray(K) };
  }

  /** Also writes the state's surface into the mesh (the shape moves it). */
  override poseRig(
    state: BodyState,
    offsets: Float64Array | null = null,
    options: { rest?: boolean; latentJacobian?: boolean } = {},
  ): void {
    this.evaluator.meshes[0].surfaceCoefficients.set(this.shapeOf(state).surface);
    super.poseRig(state, offsets, options);
  }

  /**
   * As {@link BodyKeypointModel.evaluate}, always with X̃ re-evaluated (the shape moves the surface),
   * and the shape columns `[6, 6+K)` are ∂q/∂b = (∂q/∂β^k) U_k + (∂q/∂β^s) U_s, ∂q/∂β^s = Σ_v w_nv M_v 𝒮[v]
   * at the current pose (exact: skinning is linear in X̃).
   */
  override evaluate(
    state: BodyState,
    positions: Float64Array,
    jacobian?: Float64Array,
    options: { rest?: boolean; latent?: boolean; offsets?: Float64Array } = {},
  ): void {
    super.evaluate(state, positions, jacobian, { ...options, rest: true });
    if (!jacobian) return;
    const K = this.evaluator.rig.componentCount;
    const S = this.surfaceCount;
    const P = this.layout.count;
    const N = this.count;
    const J = this.evaluator.rig.jointCount;
    const V = this.evaluator.positions.length / 3;
    const U = this.shapeBasis;
    const skin = skinMatrices(this.evaluator);
    const basis = this.evaluator.meshes[0].surfaceBasis;
    const { indptr, indices, weights } = this.regressor;
    const out = this.jacobianB;
    out.fill(0);
    const ds = new Float64Array(3 * S);
    for (let n = 0; n < N; n++) {
      ds.fill(0);
      for (let e = indptr[n]; e < indptr[n + 1]; e++) {
        const v = indices[e] - J;
        const w = weights[e];
        for (let s = 0; s < S; s++) {
          const d = 3 * (s * V + v);
          for (let r = 0; r < 3; r++) {
            const m = 9 * v + 3 * r;
            ds[3 * s + r] += w * (skin[m] * basis[d] + skin[m + 1] * basis[d + 1] + skin[m + 2] * basis[d + 2]);
          }
        }
      }
      for (let r = 0; r < 3; r++) {
        const row = (3 * n + r) * P + this.layout.skeleton;
        for (let c = 0; c < K; c++) {
          let sum = 0;
          for (let k = 0; k < K; k++) sum += jacobian[row + k] * U[k * K + c];
          for (let s = 0; s < S; s++) sum += ds[3 * s + r] * U[(K + s) * K + c];
          out[(3 * n + r) * K + c] = sum;
        }
      }
    }
    for (let i = 0; i < 3 * N; i++) {
      for (let c = 0; c < K; c++) jacobian[i * P + this.layout.skeleton + c] = out[i * K + c];
    }
  }
}

/** `[V,9]` row-major M_v = Σ_m ω_vm G_m[:3,:3] at the evaluator's last update. */
function skinMatrices(evaluator: CpuEvaluator): Float64Array {
  const mesh = evaluator.meshes[0];
  const joints = mesh.skinJoints;
  const weights = mesh.skinWeights;
  const G = evaluator.rig.skinningTransforms;
  const V = evaluator.positions.length / 3;
  const out = new Float64Array(9 * V);
  for (let v = 0; v < V; v++) {
    for (let m = 0; m < 8; m++) {
      const w = weights[8 * v + m];
      if (w === 0) continue;
      // Column-major 4×4: G[4·col + row].
      const g = 16 * joints[8 * v + m];
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out[9 * v + 3 * r + c] += w * G[g + 4 * c + r];
    }
  }
  return out;
}

/**
 * The regressor: each body keypoint from its `neighbours` nearest vertices on the mean body, weights w
 * with Σw = 1 (so that it moves with the body) minimising Σ_bodies ‖Σ_v w_v x_v − q‖² over bodies
 * drawn from the priors in the rest pose (β^k, β^s ~ N(0, I)), q the model's own keypoint.
 */
function regressKeypoints(
  kinematics: Kinematics,
  model: AtlasModel,
  evaluator: CpuEvaluator,
  options: VertexCentricOptions,
): KeypointDefinition {
  const count = options.samples ?? 40;
  const near = options.neighbours ?? 32;
  const K = evaluator.rig.componentCount;
  const S = evaluator.meshes[0].sizes.surfaceCount;
  const J = evaluator.rig.jointCount;
  const V = evaluator.positions.length / 3;
  const body = kinematics.createKeypoints(evaluator.rig, model.keypointSet('body'), evaluator.top);
  try {
    const random = normals(options.seed ?? 1);
    const meshes: Float64Array[] = [];
    const points: Float64Array[] = [];
    for (let b = 0; b <= count; b++) {
      // Body 0 is the mean, whose vertices pick each keypoint's neighbours.
      const skeleton = Float64Array.from({ length: K }, () => (b === 0 ? 0 : random()));
      const surface = Float64Array.from({ length: S }, () => (b === 0 ? 0 : random()));
      evaluator.setParams({ skeleton: { coefficients: skeleton }, surface, pose: { rotations: [], translation: [] } });
      evaluator.evaluate();
      body.setRestVertices(evaluator.rig, evaluator.top);
      body.evaluate(evaluator.rig, false);
      meshes.push(Float64Array.from(evaluator.positions));
      points.push(Float64Array.from(body.positions));
    }
    const N = body.count;
    const indptr = new Int32Array(N + 1);
    const indices: number[] = [];
    const weights: number[] = [];
    for (let n = 0; n < N; n++) {
      const q = points[0].subarray(3 * n, 3 * n + 3);
      const mean = meshes[0];
      const order = Array.from({ length: V }, (_, v) => v);
      const d2 = (v: number) =>
        (mean[3 * v] - q[0]) ** 2 + (mean[3 * v + 1] - q[1]) ** 2 + (mean[3 * v + 2] - q[2]) ** 2;
      const dist = Float64Array.from(order, d2);
      order.sort((a, b) => dist[a] - dist[b]);
      const chosen = order.slice(0, near);
      // Normal equations of the rows Σ_v w_v x_v[c] = q[c] (every body, coordinate), with Σw = 1 as a
      // heavy row and a small ridge towards equal weights for the near-collinear rings.
      const m = chosen.length;
      const ata = new Float64Array(m * m);
      const atb = new Float64Array(m);
      for (let b = 1; b <= count; b++) {
        for (let c = 0; c < 3; c++) {
          const row = chosen.map((v) => meshes[b][3 * v + c]);
          const y = points[b][3 * n + c];
          for (let i = 0; i < m; i++) {
            atb[i] += row[i] * y;
            for (let j = 0; j < m; j++) ata[i * m + j] += row[i] * row[j];
          }
        }
      }
      let trace = 0;
      for (let i = 0; i < m; i++) trace += ata[i * m + i];
      const heavy = trace;
      const ridge = 1e-6 * (trace / m);
      for (let i = 0; i < m; i++) {
        atb[i] += heavy + ridge / m;
        ata[i * m + i] += ridge;
        for (let j = 0; j < m; j++) ata[i * m + j] += heavy;
      }
      const w = solveCholesky(ata, atb, m);
      if (!w) throw new Error(`VertexCentricModel: the regressor of keypoint ${n} is singular`);
      chosen.forEach((v, i) => {
        indices.push(J + v);
        weights.push(w[i]);
      });
      indptr[n + 1] = indices.length;
    }
    return { indptr, indices: Int32Array.from(indices), weights: Float32Array.from(weights) };
  } finally {
    body.dispose();
  }
}

/** A seeded standard-normal generator (mulberry32 and Box–Muller). */
function normals(seed: number): () => number {
  let a = seed >>> 0;
  const uniform = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}
