import type { BodyKeypointModel, BodyState } from './BodyKeypointModel';

/**
 * The posed base mesh as a function of the surface coefficients β^s with skeleton and pose held:
 * x_v(β^s) = x_v(0) + M_v Σ_i β^s_i 𝒮_i[v], exactly, with M_v = Σ_k ω_vk G_k[:3,:3] (the LBS weights and
 * the rig's skinning transforms). The surface enters only X̃ (docs/model-format.md, "The forward
 * model": it moves no joint), skinning is linear in X̃ at a fixed pose, and the pose correctives read
 * the pose alone, so they sit in x_v(0) and the model is linear in β^s with no approximation.
 */
export class PosedSurface {
  /** V. */
  readonly vertexCount: number;
  /** S. */
  readonly componentCount: number;
  /** `[V,3]` posed vertices at β^s = 0 (pose correctives included), metres. */
  readonly base: Float64Array;
  /** `[V,9]` row-major M_v = Σ_k ω_vk G_k[:3,:3]. */
  readonly skin: Float64Array;
  /** `[S,V,3]` the surface basis 𝒮 (a copy of the mesh's float32 data, metres per σ). */
  readonly basis: Float32Array;
  /** `[F,4]` quads, counter-clockwise seen from outside. */
  readonly faces: Uint32Array;
  /** `[Ed,4]` each edge's vertices a < b and its one or two faces (−1 for a boundary edge). */
  private readonly edges: Int32Array;

  private constructor(base: Float64Array, skin: Float64Array, basis: Float32Array, faces: Uint32Array) {
    this.vertexCount = base.length / 3;
    this.componentCount = basis.length / base.length;
    this.base = base;
    this.skin = skin;
    this.basis = basis;
    this.faces = faces;
    this.edges = edgesOf(faces, this.vertexCount);
  }

  /**
   * Linearises `model`'s base mesh at `state` (with later stages' angle `offsets` `[J,3]`): evaluates
   * it at β^s = 0 and reads the skinning transforms. Leaves the mesh's surface coefficients at zero.
   * @throws Error when the model's evaluator is not at the base level or has no surface components
   */
  static create(model: BodyKeypointModel, state: BodyState, offsets: Float64Array | null): PosedSurface {
    const ev = model.evaluator;
    if (ev.meshes.length !== 1) throw new Error('PosedSurface: the body must be evaluated at the base level');
    const mesh = ev.meshes[0];
    if (mesh.sizes.surfaceCount === 0) throw new Error('PosedSurface: the model has no surface components');
    mesh.surfaceCoefficients.fill(0);
    model.poseRig(state, offsets, { rest: true });
    const base = Float64Array.from(mesh.positions);
    const V = base.length / 3;
    const joints = mesh.skinJoints;
    const weights = mesh.skinWeights;
    const G = ev.rig.skinningTransforms;
    const skin = new Float64Array(9 * V);
    for (let v = 0; v < V; v++) {
      for (let m = 0; m < 8; m++) {
        const w = weights[8 * v + m];
        if (w === 0) continue;
        // Column-major 4×4: G[4·col + row].
        const g = 16 * joints[8 * v + m];
        for (let row = 0; row < 3; row++)
          for (let col = 0; col < 3; col++) skin[9 * v + 3 * row + col] += w * G[g + 4 * col + row];
      }
    }
    return new PosedSurface(base, skin, mesh.surfaceBasis.slice(), mesh.faces.slice());
  }

  /** `out` `[V,3]` the posed vertices at `beta` `[≤S]`, metres. */
  positions(beta: ArrayLike<number>, out = new Float64Array(3 * this.vertexCount)): Float64Array {
    const V = this.vertexCount;
    const rest = new Float64Array(3 * V);
    for (let i = 0; i < Math.min(beta.length, this.componentCount); i++) {
      const b = beta[i];
      if (b === 0) continue;
      const row = this.basis.subarray(3 * V * i, 3 * V * (i + 1));
      for (let k = 0; k < 3 * V; k++) rest[k] += b * row[k];
    }
    for (let v = 0; v < V; v++) this.skinInto(v, rest, 3 * v, out);
    return out;
  }

  /** `out` `[n,3]` the posed positions of `vertices` `[n]` at `beta` `[≤S]`, metres. */
  positionsOf(
    vertices: ArrayLike<number>,
    beta: ArrayLike<number>,
    out = new Float64Array(3 * vertices.length),
  ): Float64Array {
    const V = this.vertexCount;
    const S = Math.min(beta.length, this.componentCount);
    const rest = new Float64Array(3);
    for (let n = 0; n < vertices.length; n++) {
      const v = vertices[n];
      rest.fill(0);
      for (let i = 0; i < S; i++) {
        const b = beta[i];
        if (b === 0) continue;
        const d = 3 * (V * i + v);
        rest[0] += b * this.basis[d];
        rest[1] += b * this.basis[d + 1];
        rest[2] += b * this.basis[d + 2];
      }
      this.skinInto(v, rest, 0, out, 3 * n);
    }
    return out;
  }

  /** `out` `[3,S]` row-major ∂x_v/∂β^s = M_v 𝒮[:, v], metres per σ. */
  vertexJacobian(v: number, out = new Float64Array(3 * this.componentCount)): Float64Array {
    const V = this.vertexCount;
    const S = this.componentCount;
    const M = this.skin.subarray(9 * v, 9 * v + 9);
    for (let i = 0; i < S; i++) {
      const d = 3 * (V * i + v);
      const [a, b, c] = [this.basis[d], this.basis[d + 1], this.basis[d + 2]];
      for (let row = 0; row < 3; row++) out[row * S + i] = M[3 * row] * a + M[3 * row + 1] * b + M[3 * row + 2] * c;
    }
    return out;
  }

  /**
   * The vertices on the occluding contour seen from the camera at the origin: those of every edge
   * between a face turned towards it and one turned away (and of boundary edges).
   * @param positions `[V,3]` posed vertices, metres
   * @returns vertex indices, ascending
   */
  contourVertices(positions: Float64Array): Int32Array {
    const F = this.faces.length / 4;
    const front = new Int8Array(F);
    const f = this.faces;
    const p = positions;
    for (let k = 0; k < F; k++) {
      const [a, b, c, d] = [3 * f[4 * k], 3 * f[4 * k + 1], 3 * f[4 * k + 2], 3 * f[4 * k + 3]];
      // Normal from the diagonals (the triangle's own for (a, b, c, c)); the camera sits at the origin.
      const e1 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
      const e2 = [p[d] - p[b], p[d + 1] - p[b + 1], p[d + 2] - p[b + 2]];
      if (d === c) [e2[0], e2[1], e2[2]] = [p[c] - p[b], p[c + 1] - p[b + 1], p[c + 2] - p[b + 2]];
      const n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
      const centre = [p[a] + p[c], p[a + 1] + p[c + 1], p[a + 2] + p[c + 2]];
      front[k] = n[0] * centre[0] + n[1] * centre[1] + n[2] * centre[2] < 0 ? 1 : 0;
    }
    const on = new Uint8Array(this.vertexCount);
    const e = this.edges;
    for (let k = 0; k < e.length; k += 4) {
      if (e[k + 3] < 0 || front[e[k + 2]] !== front[e[k + 3]]) {
        on[e[k]] = 1;
        on[e[k + 1]] = 1;
      }
    }
    const out: number[] = [];
    on.forEach((x, v) => {
      if (x) out.push(v);
    });
    return Int32Array.from(out);
  }

  private skinInto(v: number, rest: Float64Array, at: number, out: Float64Array, to = 3 * v): void {
    const M = this.skin;
    const m = 9 * v;
    const [x, y, z] = [rest[at], rest[at + 1], rest[at + 2]];
    for (let row = 0; row < 3; row++) {
      out[to + row] = this.base[3 * v + row] + M[m + 3 * row] * x + M[m + 3 * row + 1] * y + M[m + 3 * row + 2] * z;
    }
  }
}

/** `[Ed,4]` the edges of quads `faces` (each a < b) with their first and second face (−1 if none). */
function edgesOf(faces: Uint32Array, V: number): Int32Array {
  const index = new Map<number, number>();
  const out: number[] = [];
  for (let k = 0; k < faces.length / 4; k++) {
    const q = faces.subarray(4 * k, 4 * k + 4);
    const corners = q[3] === q[2] ? [q[0], q[1], q[2]] : [q[0], q[1], q[2], q[3]];
    for (let c = 0; c < corners.length; c++) {
      const [a, b] = [corners[c], corners[(c + 1) % corners.length]];
      const [lo, hi] = a < b ? [a, b] : [b, a];
      const key = lo * V + hi;
      const at = index.get(key);
      if (at === undefined) {
        index.set(key, out.length);
        out.push(lo, hi, k, -1);
      } else if (out[at + 3] < 0) out[at + 3] = k;
    }
  }
  return Int32Array.from(out);
}
