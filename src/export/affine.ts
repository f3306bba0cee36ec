// Small 4×4 helpers for the export: column-major matrices acting on column vectors, as the rig writes
// them and glTF reads them. Only similarity transforms (rotation · uniform scale + translation) occur.

/** A node's local transform as glTF writes it. */
export interface Trs {
  /** `[3]` translation, metres. */
  translation: [number, number, number];
  /** `[4]` unit quaternion x, y, z, w. */
  rotation: [number, number, number, number];
  /** `[3]` scale (uniform here: the rig's part scales are uniform). */
  scale: [number, number, number];
}

/** `[16]` column-major a·b. */
export function multiply(a: ArrayLike<number>, b: ArrayLike<number>): Float64Array {
  const out = new Float64Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

/** `[16]` column-major inverse of an affine matrix (last row 0 0 0 1). */
export function invertAffine(m: ArrayLike<number>): Float64Array {
  const [a, b, c, d, e, f, g, h, i] = [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]];
  const det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  if (!(Math.abs(det) > 1e-30)) throw new Error('export: a joint transform is not invertible');
  // Rows of the inverse 3×3 (cofactors over the determinant), stored column-major.
  const inv = [
    (e * i - f * h) / det,
    (c * h - b * i) / det,
    (b * f - c * e) / det,
    (f * g - d * i) / det,
    (a * i - c * g) / det,
    (c * d - a * f) / det,
    (d * h - e * g) / det,
    (b * g - a * h) / det,
    (a * e - b * d) / det,
  ];
  const out = new Float64Array(16);
  for (let r = 0; r < 3; r++) for (let col = 0; col < 3; col++) out[col * 4 + r] = inv[r * 3 + col];
  for (let r = 0; r < 3; r++) {
    out[12 + r] = -(out[r] * m[12] + out[4 + r] * m[13] + out[8 + r] * m[14]);
  }
  out[15] = 1;
  return out;
}

/** Splits a similarity transform into translation, rotation (quaternion) and uniform scale. */
export function decompose(m: ArrayLike<number>): Trs {
  const s = Math.cbrt(
    m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]),
  );
  const [m00, m10, m20, m01, m11, m21, m02, m12, m22] = [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]].map(
    (v) => v / s,
  );
  // Shepperd's method: divide by the largest of the four candidates, for accuracy near 180°.
  const trace = m00 + m11 + m22;
  let x: number;
  let y: number;
  let z: number;
  let w: number;
  if (trace > 0) {
    const k = 0.5 / Math.sqrt(trace + 1);
    w = 0.25 / k;
    x = (m21 - m12) * k;
    y = (m02 - m20) * k;
    z = (m10 - m01) * k;
  } else if (m00 > m11 && m00 > m22) {
    const k = 2 * Math.sqrt(1 + m00 - m11 - m22);
    w = (m21 - m12) / k;
    x = 0.25 * k;
    y = (m01 + m10) / k;
    z = (m02 + m20) / k;
  } else if (m11 > m22) {
    const k = 2 * Math.sqrt(1 + m11 - m00 - m22);
    w = (m02 - m20) / k;
    x = (m01 + m10) / k;
    y = 0.25 * k;
    z = (m12 + m21) / k;
  } else {
    const k = 2 * Math.sqrt(1 + m22 - m00 - m11);
    w = (m10 - m01) / k;
    x = (m02 + m20) / k;
    y = (m12 + m21) / k;
    z = 0.25 * k;
  }
  const n = Math.hypot(x, y, z, w) * (w < 0 ? -1 : 1);
  return { translation: [m[12], m[13], m[14]], rotation: [x / n, y / n, z / n, w / n], scale: [s, s, s] };
}
