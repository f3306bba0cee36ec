/**
 * Rotation helpers in the model's convention (model.json `conventions.euler`): XYZ Euler,
 * R(θ) = Rx(θx)·Ry(θy)·Rz(θz). Matrices are `[3,3]` row-major, float64.
 */

/** `[3,3]` row-major R(θ) = Rx·Ry·Rz for XYZ Euler angles `θ` `[3]`, radians. */
export function eulerToMatrix(x: number, y: number, z: number, out = new Float64Array(9)): Float64Array {
  const [ca, sa, cb, sb, cc, sc] = [Math.cos(x), Math.sin(x), Math.cos(y), Math.sin(y), Math.cos(z), Math.sin(z)];
  out[0] = cb * cc;
  out[1] = -cb * sc;
  out[2] = sb;
  out[3] = ca * sc + sa * sb * cc;
  out[4] = ca * cc - sa * sb * sc;
  out[5] = -sa * cb;
  out[6] = sa * sc - ca * sb * cc;
  out[7] = sa * cc + ca * sb * sc;
  out[8] = ca * cb;
  return out;
}

/** XYZ Euler angles `[3]` of the `[3,3]` row-major rotation `m` (θy in [−π/2, π/2]). */
export function matrixToEuler(m: ArrayLike<number>, out = new Float64Array(3)): Float64Array {
  const sb = Math.min(1, Math.max(-1, m[2]));
  out[1] = Math.asin(sb);
  if (Math.abs(sb) < 1 - 1e-12) {
    out[0] = Math.atan2(-m[5], m[8]);
    out[2] = Math.atan2(-m[1], m[0]);
  } else {
    // Gimbal lock: only θx ± θz is defined; put it all in θx.
    out[0] = Math.atan2(m[7], m[4]);
    out[2] = 0;
  }
  return out;
}

/**
 * `[3,3]` row-major inverse of E(θ), whose columns are the axes of the three Euler rotations in the
 * parent frame (e_x, Rx e_y, Rx Ry e_z): an angular velocity ω there is θ̇ = E⁻¹ ω. Singular at
 * θy = ±π/2 (gimbal lock); the caller's joints stay inside limits far from it.
 */
export function eulerRateInverse(x: number, y: number): Float64Array {
  const [ca, sa, cb, sb] = [Math.cos(x), Math.sin(x), Math.cos(y), Math.sin(y)];
  // E = [[1, 0, sb], [0, ca, -sa·cb], [0, sa, ca·cb]], det E = cb.
  return Float64Array.of(1, (sa * sb) / cb, (-ca * sb) / cb, 0, ca, sa, 0, -sa / cb, ca / cb);
}

/** `[3,3]` row-major exp([w]×), Rodrigues' formula, for a rotation vector `w` `[3]`, radians. */
export function rotationVectorToMatrix(w: ArrayLike<number>, out = new Float64Array(9)): Float64Array {
  const t = Math.hypot(w[0], w[1], w[2]);
  const [a, b] = t < 1e-8 ? [1 - (t * t) / 6, 0.5 - (t * t) / 24] : [Math.sin(t) / t, (1 - Math.cos(t)) / (t * t)];
  const [x, y, z] = [w[0], w[1], w[2]];
  out[0] = 1 - b * (y * y + z * z);
  out[1] = -a * z + b * x * y;
  out[2] = a * y + b * x * z;
  out[3] = a * z + b * x * y;
  out[4] = 1 - b * (x * x + z * z);
  out[5] = -a * x + b * y * z;
  out[6] = -a * y + b * x * z;
  out[7] = a * x + b * y * z;
  out[8] = 1 - b * (x * x + y * y);
  return out;
}

/** `[3,3]` row-major product a·b. */
export function multiply3(a: ArrayLike<number>, b: ArrayLike<number>, out = new Float64Array(9)): Float64Array {
  const r = new Float64Array(9);
  for (let i = 0; i < 3; i++)
    for (let j = 0; j < 3; j++) r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  out.set(r);
  return out;
}
