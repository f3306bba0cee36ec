import { eulerRateInverse, matrixToEuler } from './rotation';

/**
 * One joint's 6D rotation features (R's first two columns minus the identity's, the model's
 * `R_6d(θ) − R_6d(0)`) to XYZ Euler angles by Gram-Schmidt, with the forward-mode Jacobian: the
 * features' tangents ∂f/∂p give ∂θ/∂p = E(θ)⁻¹ ω, ω the axial vector of ∂R/∂p·Rᵀ.
 * @param f features; this joint's six at `offset`
 * @param tangents `[rows of f, L]` row-major ∂f/∂p, or null for no Jacobian
 * @param L parameter count of the tangents
 * @param angles out: θ `[3]` at `angleOffset`
 * @param jacobian out (with tangents): rows `angleOffset + c` of `[·, L]` row-major
 * @param rotation out (optional) `[3,3]` row-major R (columns x, y, z)
 */
export function sixDToEuler(
  f: ArrayLike<number>,
  offset: number,
  tangents: Float64Array | null,
  L: number,
  angles: Float64Array,
  angleOffset: number,
  jacobian: Float64Array | null,
  rotation?: Float64Array,
): void {
  const a = [f[offset] + 1, f[offset + 1], f[offset + 2]];
  const b = [f[offset + 3], f[offset + 4] + 1, f[offset + 5]];
  const an = Math.hypot(a[0], a[1], a[2]);
  const x = a.map((v) => v / an);
  const p = x[0] * b[0] + x[1] * b[1] + x[2] * b[2];
  const yu = b.map((v, i) => v - p * x[i]);
  const yn = Math.hypot(yu[0], yu[1], yu[2]);
  const y = yu.map((v) => v / yn);
  const z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
  const R = new Float64Array(9);
  for (let r = 0; r < 3; r++) {
    R[3 * r] = x[r];
    R[3 * r + 1] = y[r];
    R[3 * r + 2] = z[r];
  }
  if (rotation) rotation.set(R);
  const theta = matrixToEuler(R);
  angles.set(theta, angleOffset);
  if (!tangents || !jacobian) return;
  const Einv = eulerRateInverse(theta[0], theta[1]);
  const da = [0, 0, 0];
  const db = [0, 0, 0];
  for (let k = 0; k < L; k++) {
    for (let c = 0; c < 3; c++) {
      da[c] = tangents[(offset + c) * L + k];
      db[c] = tangents[(offset + 3 + c) * L + k];
    }
    const xa = x[0] * da[0] + x[1] * da[1] + x[2] * da[2];
    const dx = [0, 1, 2].map((c) => (da[c] - x[c] * xa) / an);
    const dp = dx[0] * b[0] + dx[1] * b[1] + dx[2] * b[2] + x[0] * db[0] + x[1] * db[1] + x[2] * db[2];
    const dyu = [0, 1, 2].map((c) => db[c] - dp * x[c] - p * dx[c]);
    const yd = y[0] * dyu[0] + y[1] * dyu[1] + y[2] * dyu[2];
    const dy = [0, 1, 2].map((c) => (dyu[c] - y[c] * yd) / yn);
    const dz = [
      dx[1] * y[2] - dx[2] * y[1] + x[1] * dy[2] - x[2] * dy[1],
      dx[2] * y[0] - dx[0] * y[2] + x[2] * dy[0] - x[0] * dy[2],
      dx[0] * y[1] - dx[1] * y[0] + x[0] * dy[1] - x[1] * dy[0],
    ];
    // dR·Rᵀ = Σ_c dR[:,c] R[:,c]ᵀ is skew; its axial vector is the angular velocity (parent frame).
    const cols = [dx, dy, dz];
    const cr = [x, y, z];
    const S = (r: number, s: number) => cols[0][r] * cr[0][s] + cols[1][r] * cr[1][s] + cols[2][r] * cr[2][s];
    const w0 = 0.5 * (S(2, 1) - S(1, 2));
    const w1 = 0.5 * (S(0, 2) - S(2, 0));
    const w2 = 0.5 * (S(1, 0) - S(0, 1));
    for (let c = 0; c < 3; c++) {
      jacobian[(angleOffset + c) * L + k] = Einv[3 * c] * w0 + Einv[3 * c + 1] * w1 + Einv[3 * c + 2] * w2;
    }
  }
}
