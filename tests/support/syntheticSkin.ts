/**
 * Deterministic synthetic skinning problems for tests and benchmarks: random points, 8 random
 * influences per vertex, random affine joint transforms. Not a body; only the sizes are realistic.
 */

/** mulberry32: small, fast, deterministic. Returns floats in [0, 1). */
export function makeRandom(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A synthetic skinning problem. */
export interface SkinProblem {
  /** `[V,3]` rest positions. */
  rest: Float32Array;
  /** `[V,8]` joint indices. */
  joints: Uint8Array;
  /** `[V,8]` weights summing to 1, some exactly 0. */
  weights: Float32Array;
  /** `[J,4,4]` column-major affine transforms. */
  transforms: Float32Array;
  /** Joint count J. */
  jointCount: number;
}

/** Column-major affine transform from a random rotation (unit quaternion), scale and translation. */
function randomTransform(rnd: () => number, out: Float32Array, offset: number): void {
  let [x, y, z, w] = [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5, rnd() - 0.5];
  const n = Math.hypot(x, y, z, w);
  [x, y, z, w] = [x / n, y / n, z / n, w / n];
  const s = 0.8 + 0.4 * rnd();
  const r = [
    1 - 2 * (y * y + z * z),
    2 * (x * y + z * w),
    2 * (x * z - y * w),
    2 * (x * y - z * w),
    1 - 2 * (x * x + z * z),
    2 * (y * z + x * w),
    2 * (x * z + y * w),
    2 * (y * z - x * w),
    1 - 2 * (x * x + y * y),
  ];
  for (let c = 0; c < 3; c++) {
    for (let row = 0; row < 3; row++) out[offset + c * 4 + row] = s * r[c * 3 + row];
    out[offset + c * 4 + 3] = 0;
  }
  out[offset + 12] = rnd() - 0.5;
  out[offset + 13] = rnd() - 0.5;
  out[offset + 14] = rnd() - 0.5;
  out[offset + 15] = 1;
}

/** Builds a problem of `vertexCount` vertices and `jointCount` joints from `seed`. */
export function makeSkinProblem(vertexCount: number, jointCount: number, seed = 1): SkinProblem {
  const rnd = makeRandom(seed);
  const rest = new Float32Array(vertexCount * 3);
  for (let i = 0; i < rest.length; i++) rest[i] = 2 * rnd() - 1;
  const joints = new Uint8Array(vertexCount * 8);
  const weights = new Float32Array(vertexCount * 8);
  for (let v = 0; v < vertexCount; v++) {
    let sum = 0;
    for (let k = 0; k < 8; k++) {
      joints[v * 8 + k] = Math.floor(rnd() * jointCount);
      // Roughly a third of the slots unused, as in real meshes.
      const w = rnd() < 0.35 ? 0 : rnd();
      weights[v * 8 + k] = w;
      sum += w;
    }
    if (sum === 0) {
      weights[v * 8] = 1;
      sum = 1;
    }
    for (let k = 0; k < 8; k++) weights[v * 8 + k] /= sum;
  }
  const transforms = new Float32Array(jointCount * 16);
  for (let j = 0; j < jointCount; j++) randomTransform(rnd, transforms, j * 16);
  return { rest, joints, weights, transforms, jointCount };
}

/** The LBS formula taken literally, in float64: x_i = Σ_k w_ik (G_{j_ik} x̃_i). `[V,3]`. */
export function referenceSkin(p: SkinProblem): Float64Array {
  const v = p.rest.length / 3;
  const out = new Float64Array(v * 3);
  for (let i = 0; i < v; i++) {
    const [x, y, z] = [p.rest[i * 3], p.rest[i * 3 + 1], p.rest[i * 3 + 2]];
    for (let k = 0; k < 8; k++) {
      const w = p.weights[i * 8 + k];
      const g = p.joints[i * 8 + k] * 16;
      const m = p.transforms;
      for (let r = 0; r < 3; r++) {
        out[i * 3 + r] += w * (m[g + r] * x + m[g + 4 + r] * y + m[g + 8 + r] * z + m[g + 12 + r]);
      }
    }
  }
  return out;
}

/** Largest absolute difference between two equally long arrays. */
export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  if (a.length !== b.length) throw new Error(`maxAbsDiff: lengths ${a.length} and ${b.length} differ`);
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}
