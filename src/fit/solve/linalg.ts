/** Dense linear algebra of the solver: small symmetric systems (P ≤ ~100), float64, row-major. */

/**
 * Solves A x = b for a symmetric positive-definite `a` `[n,n]` row-major by Cholesky; `a` and `b`
 * are left unchanged.
 * @returns x `[n]`, or null when `a` is not positive definite (a pivot ≤ 0)
 */
export function solveCholesky(a: Float64Array, b: Float64Array, n: number): Float64Array | null {
  const l = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let j = 0; j <= i; j++) {
      let s = a[i * n + j];
      for (let k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
      if (i === j) {
        if (!(s > 0)) return null;
        l[i * n + i] = Math.sqrt(s);
      } else l[i * n + j] = s / l[j * n + j];
    }
  }
  const y = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    let s = b[i];
    for (let k = 0; k < i; k++) s -= l[i * n + k] * y[k];
    y[i] = s / l[i * n + i];
  }
  const x = new Float64Array(n);
  for (let i = n - 1; i >= 0; i--) {
    let s = y[i];
    for (let k = i + 1; k < n; k++) s -= l[k * n + i] * x[k];
    x[i] = s / l[i * n + i];
  }
  return x;
}

/**
 * The Gauss–Newton pieces of residuals `r` `[m]` with Jacobian `jac` `[m,p]` row-major, restricted
 * to the columns `free` `[q]`: H = JᵀJ `[q,q]` and g = Jᵀr `[q]`.
 */
export function normalEquations(
  r: Float64Array,
  jac: Float64Array,
  m: number,
  p: number,
  free: readonly number[],
): { h: Float64Array; g: Float64Array } {
  const q = free.length;
  const h = new Float64Array(q * q);
  const g = new Float64Array(q);
  const row = new Float64Array(q);
  for (let i = 0; i < m; i++) {
    const base = i * p;
    let any = false;
    for (let a = 0; a < q; a++) {
      row[a] = jac[base + free[a]];
      if (row[a] !== 0) any = true;
    }
    if (!any) continue;
    const ri = r[i];
    for (let a = 0; a < q; a++) {
      const va = row[a];
      if (va === 0) continue;
      g[a] += va * ri;
      for (let b = a; b < q; b++) h[a * q + b] += va * row[b];
    }
  }
  for (let a = 0; a < q; a++) for (let b = 0; b < a; b++) h[a * q + b] = h[b * q + a];
  return { h, g };
}

/**
 * Eigen-decomposition of a symmetric `a` `[n,n]` row-major by cyclic Jacobi rotations (`a` is left
 * unchanged), for the small Gram matrices of a PCA (n ≤ a few hundred).
 * @returns `values` `[n]` in decreasing order and `vectors` `[n,n]` row-major whose column i is the
 *   unit eigenvector of `values[i]`
 */
export function symmetricEigen(a: Float64Array, n: number): { values: Float64Array; vectors: Float64Array } {
  const m = Float64Array.from(a);
  const v = new Float64Array(n * n);
  for (let i = 0; i < n; i++) v[i * n + i] = 1;
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    let total = 0;
    for (let i = 0; i < n * n; i++) total += m[i] * m[i];
    for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) off += m[p * n + q] ** 2;
    if (off <= 1e-30 * total) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        const apq = m[p * n + q];
        if (apq === 0) continue;
        const theta = (m[q * n + q] - m[p * n + p]) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const [mkp, mkq] = [m[k * n + p], m[k * n + q]];
          m[k * n + p] = c * mkp - s * mkq;
          m[k * n + q] = s * mkp + c * mkq;
        }
        for (let k = 0; k < n; k++) {
          const [mpk, mqk] = [m[p * n + k], m[q * n + k]];
          m[p * n + k] = c * mpk - s * mqk;
          m[q * n + k] = s * mpk + c * mqk;
        }
        for (let k = 0; k < n; k++) {
          const [vkp, vkq] = [v[k * n + p], v[k * n + q]];
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  const order = Array.from({ length: n }, (_, i) => i).sort((x, y) => m[y * n + y] - m[x * n + x]);
  const values = Float64Array.from(order, (i) => m[i * n + i]);
  const vectors = new Float64Array(n * n);
  order.forEach((src, dst) => {
    for (let k = 0; k < n; k++) vectors[k * n + dst] = v[k * n + src];
  });
  return { values, vectors };
}
