import type { MeshSource } from '../model/ModelSource';

/** Fraction of the template's height, from its lowest vertex up, whose vertices are all candidates. */
const FEET_FRACTION = 0.15;
/** Above the feet, one vertex in this many is a candidate (enough to find a seat or a knee). */
const BODY_STRIDE = 4;

/**
 * The lowest point of a body, on the CPU, from what its rig gives (the skinning transforms G) and the
 * surface coefficients: a subset of the base mesh's vertices (every vertex of the feet, one in
 * {@link BODY_STRIDE} above them) blended with the surface basis and skinned by the same 8-influence
 * LBS the GPU runs, of which only the height is computed. Nothing is read back from the GPU.
 *
 * What it leaves out, and how far that moves the answer (docs/viewer.md, "Standing on the floor"): the
 * pose correctives, and subdivision, whose finer levels lie inside the base mesh's hull (a finer
 * vertex is a convex combination of coarser ones), so a finer level can only float above the floor.
 */
export class FloorContact {
  /** Candidate vertex count. */
  readonly candidateCount: number;
  /** `[C]` base-mesh index of each candidate. */
  readonly candidates: Uint32Array;
  /** `[C]` the joint of each candidate's largest skin weight. */
  private readonly dominant: Int32Array;
  private readonly template: Float32Array;
  private readonly source: Pick<MeshSource, 'surface' | 'influences'>;
  /** `[C,3]` the candidates' rest positions X̃ for {@link FloorContact.blended}'s coefficients. */
  private readonly rest: Float32Array;
  /** `[S]` the surface coefficients `rest` was blended with. */
  private readonly blended: Float32Array;

  /** @param source the model's template `[V,3]`, surface basis and base skin weights */
  constructor(source: Pick<MeshSource, 'template' | 'surface' | 'influences'>) {
    const t = source.template;
    const V = t.length / 3;
    const { rows, componentCount, basis } = source.surface;
    if (rows.length !== V || basis.length !== componentCount * V * 3) {
      throw new Error(
        `FloorContact: the surface basis must cover all ${V} vertices (it has ${rows.length} rows, ${basis.length} values)`,
      );
    }
    let low = Infinity;
    let high = -Infinity;
    for (let v = 0; v < V; v++) {
      low = Math.min(low, t[v * 3 + 1]);
      high = Math.max(high, t[v * 3 + 1]);
    }
    const feet = low + FEET_FRACTION * (high - low);
    const picked: number[] = [];
    for (let v = 0; v < V; v++) if (t[v * 3 + 1] <= feet || v % BODY_STRIDE === 0) picked.push(v);
    this.candidates = Uint32Array.from(picked);
    this.candidateCount = picked.length;
    const { joints, weights } = source.influences;
    this.dominant = Int32Array.from(picked, (v) => {
      let best = 0;
      for (let k = 1; k < 8; k++) if (weights[v * 8 + k] > weights[v * 8 + best]) best = k;
      return joints[v * 8 + best];
    });
    this.template = t;
    this.source = source;
    this.rest = new Float32Array(picked.length * 3);
    this.blended = new Float32Array(source.surface.componentCount);
    this.blend(this.blended);
  }

  /**
   * The lowest height of the skinned candidates, metres, in the body's own frame.
   * @param transforms `[J,4,4]` skinning transforms G, column-major (the rig's `skinningTransforms`)
   * @param surface `[S]` surface coefficients β^s (shorter: the rest are zero)
   */
  lowestPoint(transforms: Float32Array, surface: ArrayLike<number>): number {
    return this.lowest(transforms, surface, null).height;
  }

  /**
   * The lowest skinned candidate among those whose largest skin weight is on a joint `joints` marks
   * (the seat: the pelvis and thighs), metres in the body's own frame: its height and where it is.
   * @param transforms `[J,4,4]` skinning transforms G, column-major
   * @param surface `[S]` surface coefficients β^s
   * @param joints `[J]` 1 for each joint whose vertices count
   * @returns height `Infinity` and x, z NaN where no candidate counts
   */
  lowestPointOf(
    transforms: Float32Array,
    surface: ArrayLike<number>,
    joints: Uint8Array,
  ): { height: number; x: number; z: number } {
    const { height, candidate } = this.lowest(transforms, surface, joints);
    if (candidate < 0) return { height, x: Number.NaN, z: Number.NaN };
    const { joints: influence, weights } = this.source.influences;
    const v = this.candidates[candidate];
    const [x, y, z] = [this.rest[candidate * 3], this.rest[candidate * 3 + 1], this.rest[candidate * 3 + 2]];
    let px = 0;
    let pz = 0;
    for (let k = 0; k < 8; k++) {
      const w = weights[v * 8 + k];
      const m = influence[v * 8 + k] * 16;
      px += w * (transforms[m] * x + transforms[m + 4] * y + transforms[m + 8] * z + transforms[m + 12]);
      pz += w * (transforms[m + 2] * x + transforms[m + 6] * y + transforms[m + 10] * z + transforms[m + 14]);
    }
    return { height, x: px, z: pz };
  }

  /** The lowest candidate (among those whose dominant joint `mask` marks, or all) and its height. */
  private lowest(
    transforms: Float32Array,
    surface: ArrayLike<number>,
    mask: Uint8Array | null,
  ): { height: number; candidate: number } {
    if (!this.sameSurface(surface)) this.blend(surface);
    const { joints, weights } = this.source.influences;
    const rest = this.rest;
    let lowest = Infinity;
    let candidate = -1;
    for (let c = 0; c < this.candidateCount; c++) {
      if (mask && !mask[this.dominant[c]]) continue;
      const v = this.candidates[c];
      const x = rest[c * 3];
      const y = rest[c * 3 + 1];
      const z = rest[c * 3 + 2];
      let h = 0;
      for (let k = 0; k < 8; k++) {
        const w = weights[v * 8 + k];
        if (w === 0) continue;
        // Row 1 of the column-major 4×4: the height of G·[x y z 1].
        const m = joints[v * 8 + k] * 16;
        h += w * (transforms[m + 1] * x + transforms[m + 5] * y + transforms[m + 9] * z + transforms[m + 13]);
      }
      if (h < lowest) {
        lowest = h;
        candidate = c;
      }
    }
    return { height: lowest, candidate };
  }

  private sameSurface(surface: ArrayLike<number>): boolean {
    const b = this.blended;
    for (let n = 0; n < b.length; n++) if (b[n] !== (n < surface.length ? surface[n] : 0)) return false;
    return true;
  }

  /** X̃ = X̄ + Σ_n β_n S_n at the candidates (the surface basis covers every vertex, rows 0..V−1). */
  private blend(surface: ArrayLike<number>): void {
    const { basis, rows, componentCount: N } = this.source.surface;
    const K = rows.length;
    for (let n = 0; n < N; n++) this.blended[n] = n < surface.length ? surface[n] : 0;
    for (let c = 0; c < this.candidateCount; c++) {
      const v = this.candidates[c];
      for (let i = 0; i < 3; i++) this.rest[c * 3 + i] = this.template[v * 3 + i];
    }
    for (let n = 0; n < N; n++) {
      const beta = this.blended[n];
      if (beta === 0) continue;
      const base = n * K * 3;
      for (let c = 0; c < this.candidateCount; c++) {
        const at = base + this.candidates[c] * 3;
        this.rest[c * 3] += beta * basis[at];
        this.rest[c * 3 + 1] += beta * basis[at + 1];
        this.rest[c * 3 + 2] += beta * basis[at + 2];
      }
    }
  }
}
