//! The formulas written out literally, in `f64` with row-major 4x4 matrices and library trigonometry,
//! sharing no code with the fast paths: supplement §C's product over the kinematic chain, an explicit
//! 4x4 inverse, eq. 1's sums, LBS as a blend of transformed points, normals per face.

use crate::synthetic::{SyntheticMesh, SyntheticSkeleton};

pub type M4 = [[f64; 4]; 4];

pub fn mul(a: &M4, b: &M4) -> M4 {
    let mut out = [[0.0; 4]; 4];
    for r in 0..4 {
        for c in 0..4 {
            out[r][c] = (0..4).map(|k| a[r][k] * b[k][c]).sum();
        }
    }
    out
}

fn rotation(axis: usize, t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    let mut m = [[0.0; 4]; 4];
    m[3][3] = 1.0;
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    m[axis][axis] = 1.0;
    m[i][i] = c;
    m[i][j] = -s;
    m[j][i] = s;
    m[j][j] = c;
    m
}

/// Rx(θx)·Ry(θy)·Rz(θz).
pub fn euler(t: [f64; 3]) -> M4 {
    mul(&mul(&rotation(0, t[0]), &rotation(1, t[1])), &rotation(2, t[2]))
}

/// Gauss–Jordan inverse with partial pivoting.
pub fn inverse(m: &M4) -> M4 {
    let mut a = *m;
    let mut inv = [[0.0; 4]; 4];
    (0..4).for_each(|i| inv[i][i] = 1.0);
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for k in 0..4 {
            a[col][k] /= d;
            inv[col][k] /= d;
        }
        for r in (0..4).filter(|&r| r != col) {
            let f = a[r][col];
            for k in 0..4 {
                a[r][k] -= f * a[col][k];
                inv[r][k] -= f * inv[col][k];
            }
        }
    }
    inv
}

/// The inputs of one evaluation.
pub struct Inputs<'a> {
    pub rotations: &'a [f32],
    pub translation: [f32; 3],
    pub coefficients: &'a [f32],
    pub offsets: &'a [f32],
}

/// ℓ = mean + Σ_n β_n K_n + δ.
pub fn attributes(s: &SyntheticSkeleton, x: &Inputs) -> Vec<f64> {
    let a_count = s.attribute_kinds.len();
    (0..a_count)
        .map(|a| {
            let pca: f64 = (0..x.coefficients.len())
                .map(|n| f64::from(x.coefficients[n]) * f64::from(s.basis[n * a_count + a]))
                .sum();
            f64::from(s.mean[a]) + pca + f64::from(x.offsets[a])
        })
        .collect()
}

/// T_j for every joint: the product of the chain's local matrices, root first.
pub fn world(s: &SyntheticSkeleton, x: &Inputs) -> Vec<M4> {
    let ell = attributes(s, x);
    let j_count = s.parents.len();
    let local: Vec<M4> = (0..j_count)
        .map(|a| {
            let f = |v: &[f32], i: usize| [0, 1, 2].map(|c| f64::from(v[i * 3 + c]));
            let mut sigma = 0.0;
            let mut t = f(&s.rest_offsets, a);
            for (k, &joint) in s.attribute_joints.iter().enumerate() {
                if s.attribute_kinds[k] == 0 && joint as usize == a {
                    sigma += ell[k];
                }
                // t̄_a + Σ_e ℓ_k d_e over attribute k's length entries that name joint a.
                for e in s.length_start[k] as usize..s.length_start[k + 1] as usize {
                    if s.length_joints[e] as usize == a {
                        let d = f(&s.length_directions, e);
                        (0..3).for_each(|c| t[c] += ell[k] * d[c]);
                    }
                }
            }
            if a == 0 {
                (0..3).for_each(|c| t[c] += f64::from(x.translation[c]));
            }
            let mut m = mul(&euler(f(x.rotations, a)), &euler(f(&s.rest_rotations, a)));
            for row in m.iter_mut().take(3) {
                row.iter_mut().take(3).for_each(|v| *v *= 2f64.powf(sigma));
            }
            (0..3).for_each(|r| m[r][3] = t[r]);
            m
        })
        .collect();
    (0..j_count)
        .map(|j| {
            let mut chain = vec![j];
            while s.parents[*chain.last().unwrap()] >= 0 {
                chain.push(s.parents[*chain.last().unwrap()] as usize);
            }
            chain
                .iter()
                .rev()
                .fold(euler([0.0; 3]), |acc, &a| mul(&acc, &local[a]))
        })
        .collect()
}

/// G_j = T_j(θ, ℓ) · T_j(0, 0)^-1.
pub fn skinning(s: &SyntheticSkeleton, x: &Inputs) -> Vec<M4> {
    let zeros = vec![0.0; x.rotations.len().max(x.offsets.len()).max(x.coefficients.len())];
    let rest = Inputs {
        rotations: &zeros[..x.rotations.len()],
        translation: [0.0; 3],
        coefficients: &zeros[..x.coefficients.len()],
        offsets: &zeros[..x.offsets.len()],
    };
    let t0 = world(s, &rest);
    world(s, x)
        .iter()
        .zip(&t0)
        .map(|(t, r)| mul(t, &inverse(r)))
        .collect()
}

/// Column-major f32 `[J,4,4]`, as the rig outputs it.
pub fn to_cols(m: &[M4]) -> Vec<f32> {
    m.iter()
        .flat_map(|m| (0..16).map(move |i| m[i % 4][i / 4] as f32))
        .collect()
}

/// Eq. 1 without correctives: X̄ + Σ β^s S + scattered Σ β^f F.
pub fn rest_vertices(m: &SyntheticMesh, surface: &[f32], expression: &[f32]) -> Vec<f64> {
    let n = m.template.len();
    let mut x: Vec<f64> = m.template.iter().map(|&v| f64::from(v)).collect();
    for (c, &b) in surface.iter().enumerate() {
        (0..n).for_each(|i| x[i] += f64::from(b) * f64::from(m.surface_basis[c * n + i]));
    }
    let ne = m.expression_indices.len() * 3;
    for (c, &b) in expression.iter().enumerate() {
        for (k, &v) in m.expression_indices.iter().enumerate() {
            for d in 0..3 {
                x[v as usize * 3 + d] += f64::from(b) * f64::from(m.expression_basis[c * ne + k * 3 + d]);
            }
        }
    }
    x
}

/// x_i = Σ_k w_ik (G_{j_ik} x̃_i).
pub fn lbs(m: &SyntheticMesh, g: &[M4], rest: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; rest.len()];
    for i in 0..rest.len() / 3 {
        for k in 0..8 {
            let (j, w) = (
                usize::from(m.skin_joints[i * 8 + k]),
                f64::from(m.skin_weights[i * 8 + k]),
            );
            for r in 0..3 {
                let p: f64 = (0..3).map(|c| g[j][r][c] * rest[i * 3 + c]).sum::<f64>() + g[j][r][3];
                out[i * 3 + r] += w * p;
            }
        }
    }
    out
}

/// Σ over incident quads of (c − a) × (d − b), normalised; +Y where that sum vanishes.
pub fn normals(positions: &[f64], quads: &[u32]) -> Vec<f64> {
    let mut n = vec![0.0; positions.len()];
    for q in quads.chunks(4) {
        let p = |k: usize| [0, 1, 2].map(|c| positions[q[k] as usize * 3 + c]);
        let (u, v) = (
            [0, 1, 2].map(|i| p(2)[i] - p(0)[i]),
            [0, 1, 2].map(|i| p(3)[i] - p(1)[i]),
        );
        let cross = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        for &vi in q {
            (0..3).for_each(|d| n[vi as usize * 3 + d] += cross[d]);
        }
    }
    for v in n.chunks_mut(3) {
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if len > 0.0 {
            v.iter_mut().for_each(|x| *x /= len);
        } else {
            v.copy_from_slice(&[0.0, 1.0, 0.0]);
        }
    }
    n
}

/// fine_r = Σ_k w_k coarse_{col_k}.
pub fn subdivide(m: &SyntheticMesh, coarse: &[f64]) -> Vec<f64> {
    let rows = &m.stencil_row_offsets;
    (0..rows.len() - 1)
        .flat_map(|r| {
            let entries = rows[r] as usize..rows[r + 1] as usize;
            let p = |c: usize| -> f64 {
                entries
                    .clone()
                    .map(|k| f64::from(m.stencil_weights[k]) * coarse[m.stencil_cols[k] as usize * 3 + c])
                    .sum()
            };
            [p(0), p(1), p(2)]
        })
        .collect()
}
