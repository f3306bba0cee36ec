//! The linear stages before skinning: blend shapes (paper eq. 1) and subdivision stencils
//! (Catmull–Clark is linear in the control points, so a finer level's rest mesh is a sparse product).

use crate::simd::axpy;

/// Floats per blend block: 8 KiB of X̃ stays in L1 while every component's slice streams past it.
const BLEND_BLOCK: usize = 2048;

/// `out = template + Σ_n coefficients[n] · basis[n]` over `[V,3]`, basis `[S,V,3]` component-major.
/// Zero coefficients (sliders at rest) cost nothing.
pub fn blend_surface(out: &mut [f32], template: &[f32], basis: &[f32], coefficients: &[f32]) {
    let n = out.len();
    let mut start = 0;
    while start < n {
        let end = (start + BLEND_BLOCK).min(n);
        let block = &mut out[start..end];
        block.copy_from_slice(&template[start..end]);
        for (c, &beta) in coefficients.iter().enumerate() {
            if beta != 0.0 {
                axpy(block, beta, &basis[c * n + start..c * n + end]);
            }
        }
        start = end;
    }
}

/// Adds `Σ_n coefficients[n] · basis[n]` (basis `[E,R,3]` over the vertices `rows` `[R]`) into
/// `out` `[V,3]`, summing densely into `scratch` `[R,3]` first. Rows must be below V.
pub fn add_sparse_blend(
    out: &mut [f32],
    rows: &[u32],
    basis: &[f32],
    coefficients: &[f32],
    scratch: &mut [f32],
) {
    if coefficients.iter().all(|&b| b == 0.0) {
        return;
    }
    let r3 = scratch.len();
    scratch.fill(0.0);
    for (c, &beta) in coefficients.iter().enumerate() {
        if beta != 0.0 {
            axpy(scratch, beta, &basis[c * r3..(c + 1) * r3]);
        }
    }
    for (k, &v) in rows.iter().enumerate() {
        let v = v as usize * 3;
        for c in 0..3 {
            out[v + c] += scratch[k * 3 + c];
        }
    }
}

/// `out_r = Σ_{k ∈ row r} weights[k] · coarse[cols[k]]` (CSR, `row_offsets` `[R+1]`), `[R,3]` from
/// `[C,3]`. Offsets and columns must be in range.
pub fn apply_stencil(row_offsets: &[u32], cols: &[u32], weights: &[f32], coarse: &[f32], out: &mut [f32]) {
    for (r, p) in out.chunks_exact_mut(3).enumerate() {
        let (k0, k1) = (row_offsets[r] as usize, row_offsets[r + 1] as usize);
        let mut sum = [0.0f32; 3];
        for (&c, &w) in cols[k0..k1].iter().zip(&weights[k0..k1]) {
            let c = c as usize * 3;
            sum[0] += w * coarse[c];
            sum[1] += w * coarse[c + 1];
            sum[2] += w * coarse[c + 2];
        }
        p.copy_from_slice(&sum);
    }
}
