/** Similarity Procrustes for the fitter's error measures (PA-MPJPE, the face's aligned error). */

/** Mean distance of `a` to `b` (both `[n,3]`) after the similarity transform that best maps a onto b (Umeyama). */
export function procrustesError(a: Float64Array, b: Float64Array): number {
  const d = procrustesDistances(a, b);
  return d.reduce((s, v) => s + v, 0) / d.length;
}

/** `[n]` each point's distance to `b` after the similarity transform that best maps all of `a` onto `b`. */
export function procrustesDistances(a: Float64Array, b: Float64Array): Float64Array {
  const n = a.length / 3;
  const ma = [0, 0, 0];
  const mb = [0, 0, 0];
  for (let i = 0; i < n; i++) {
    for (let c = 0; c < 3; c++) {
      ma[c] += a[3 * i + c] / n;
      mb[c] += b[3 * i + c] / n;
    }
  }
  const cov = new Float64Array(9);
  let va = 0;
  for (let i = 0; i < n; i++) {
    for (let r = 0; r < 3; r++) {
      const br = b[3 * i + r] - mb[r];
      for (let c = 0; c < 3; c++) cov[3 * r + c] += (br * (a[3 * i + c] - ma[c])) / n;
      va += (a[3 * i + r] - ma[r]) ** 2 / n;
    }
  }
  // Rotation by polar decomposition of cov (Newton iterations R ← (R + R⁻ᵀ)/2), reflection-free.
  let R = Array.from(cov);
  for (let it = 0; it < 100; it++) {
    const inv = invert3(R);
    const next = R.map((v, i) => 0.5 * (v + inv[3 * (i % 3) + Math.floor(i / 3)]));
    const change = next.reduce((s, v, i) => s + Math.abs(v - R[i]), 0);
    R = next;
    if (change < 1e-14) break;
  }
  // Scale s = tr(Rᵀ cov) / var(a).
  let tr = 0;
  for (let i = 0; i < 9; i++) tr += R[i] * cov[i];
  const s = tr / va;
  const out = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const x = [0, 1, 2].map((c) => a[3 * i + c] - ma[c]);
    let d2 = 0;
    for (let r = 0; r < 3; r++) {
      const y = s * (R[3 * r] * x[0] + R[3 * r + 1] * x[1] + R[3 * r + 2] * x[2]) + mb[r];
      d2 += (y - b[3 * i + r]) ** 2;
    }
    out[i] = Math.sqrt(d2);
  }
  return out;
}

function invert3(m: number[]): number[] {
  const [a, b, c, d, e, f, g, h, i] = m;
  const A = e * i - f * h;
  const B = -(d * i - f * g);
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  return [
    A,
    -(b * i - c * h),
    b * f - c * e,
    B,
    a * i - c * g,
    -(a * f - c * d),
    C,
    -(a * h - b * g),
    a * e - b * d,
  ].map((v) => v / det);
}
