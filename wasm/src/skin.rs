//! Linear blend skinning with a fixed number of influences per vertex (supplement §C):
//! `x_i = Σ_k ω_ik G_{j(i,k)} x̃_i`.

use crate::error::KinematicsError;
use crate::simd::F32x4;

/// Influences per vertex. Vertices with fewer influences pad with weight 0.
pub const MAX_INFLUENCES: usize = 8;

/// Joints a one-byte index can name; kernels pad transforms to this many so no index can fall outside.
pub const MAX_JOINTS: usize = 256;

/// Skins `rest` into `out`.
///
/// * `rest`: `[V,3]` rest positions x̃, row-major.
/// * `joints`: `[V,8]` joint index per influence, one byte each (so at most 256 joints); on the GPU the
///   same bytes are read as `[V,2]` little-endian `u32`.
/// * `weights`: `[V,8]` weight per influence; the caller normalises them.
/// * `transforms`: `[J,4,4]` skinning transforms G_j, column-major.
/// * `out`: `[V,3]` skinned positions.
pub fn skin_positions(
    rest: &[f32],
    joints: &[u8],
    weights: &[f32],
    transforms: &[f32],
    out: &mut [f32],
) -> Result<(), KinematicsError> {
    let v = rest.len() / 3;
    if rest.len() != v * 3
        || joints.len() != v * MAX_INFLUENCES
        || weights.len() != v * MAX_INFLUENCES
        || out.len() != v * 3
        || !transforms.len().is_multiple_of(16)
    {
        return Err(KinematicsError::LengthMismatch);
    }
    let joint_count = transforms.len() / 16;
    if joints.iter().any(|&j| usize::from(j) >= joint_count) {
        return Err(KinematicsError::JointIndexOutOfRange);
    }
    if !transforms.iter().all(|x| x.is_finite()) {
        return Err(KinematicsError::NonFinite);
    }
    let mut padded = PaddedTransforms::new();
    padded.copy_from(transforms);
    skin_padded(rest, joints, weights, &padded, out);
    Ok(())
}

/// `[256,4,4]` skinning transforms, the unused tail zero, so any one-byte joint index is in bounds.
pub struct PaddedTransforms(pub Box<[f32; MAX_JOINTS * 16]>);

impl PaddedTransforms {
    /// All zero.
    pub fn new() -> PaddedTransforms {
        PaddedTransforms(Box::new([0.0; MAX_JOINTS * 16]))
    }
    /// Copies `[J,4,4]` transforms (J ≤ 256) to the front.
    pub fn copy_from(&mut self, transforms: &[f32]) {
        let n = transforms.len().min(MAX_JOINTS * 16);
        self.0[..n].copy_from_slice(&transforms[..n]);
    }
}

impl Default for PaddedTransforms {
    fn default() -> Self {
        PaddedTransforms::new()
    }
}

/// The LBS kernel: lengths checked by the caller, indices in bounds by construction. Blends the
/// four columns of the influences' G as 4-lane vectors, then applies the blend once.
pub(crate) fn skin_padded(
    rest: &[f32],
    joints: &[u8],
    weights: &[f32],
    g: &PaddedTransforms,
    out: &mut [f32],
) {
    let v = rest.len() / 3;
    for i in 0..v {
        let mut cols = [F32x4::splat(0.0); 4];
        let w8 = &weights[i * MAX_INFLUENCES..(i + 1) * MAX_INFLUENCES];
        let j8 = &joints[i * MAX_INFLUENCES..(i + 1) * MAX_INFLUENCES];
        for (&w, &j) in w8.iter().zip(j8) {
            // Most vertices have fewer than 8 influences; padding weights are exactly 0.
            if w == 0.0 {
                continue;
            }
            let m = &g.0[usize::from(j) * 16..usize::from(j) * 16 + 16];
            let wv = F32x4::splat(w);
            for (c, col) in cols.iter_mut().enumerate() {
                *col = F32x4::from_slice(&m[c * 4..]).mul_add(wv, *col);
            }
        }
        let p = &rest[i * 3..i * 3 + 3];
        let r = cols[0].mul_add(
            F32x4::splat(p[0]),
            cols[1].mul_add(F32x4::splat(p[1]), cols[2].mul_add(F32x4::splat(p[2]), cols[3])),
        );
        if i + 1 < v {
            // Four lanes into three slots: the fourth lands on the next vertex's x, rewritten next.
            r.write_to_slice(&mut out[i * 3..i * 3 + 4]);
        } else {
            out[i * 3..i * 3 + 3].copy_from_slice(&r.to_array()[..3]);
        }
    }
}

#[cfg(test)]
use crate::mat4::Mat4;

/// Reference formulation, kept literal for tests: transform by each joint, then blend the points.
#[cfg(test)]
fn skin_positions_literal(rest: &[f32], joints: &[u8], weights: &[f32], transforms: &[f32]) -> Vec<f32> {
    let v = rest.len() / 3;
    let mut out = vec![0.0; v * 3];
    for i in 0..v {
        let p = [rest[i * 3], rest[i * 3 + 1], rest[i * 3 + 2]];
        for k in 0..MAX_INFLUENCES {
            let j = usize::from(joints[i * MAX_INFLUENCES + k]);
            let q = Mat4::from_slice(&transforms[j * 16..]).transform_point3(p);
            for r in 0..3 {
                out[i * 3 + r] += weights[i * MAX_INFLUENCES + k] * q[r];
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Small deterministic generator so the tests need no crates.
    struct Lcg(u64);
    impl Lcg {
        fn next_f32(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / ((1u64 << 24) as f32)
        }
    }

    fn random_case(v: usize, j: usize, seed: u64) -> (Vec<f32>, Vec<u8>, Vec<f32>, Vec<f32>) {
        let mut rng = Lcg(seed);
        let rest: Vec<f32> = (0..v * 3).map(|_| rng.next_f32() * 2.0 - 1.0).collect();
        let joints: Vec<u8> = (0..v * MAX_INFLUENCES)
            .map(|_| (rng.next_f32() * j as f32) as u8)
            .collect();
        let mut weights: Vec<f32> = (0..v * MAX_INFLUENCES).map(|_| rng.next_f32()).collect();
        for w in weights.chunks_mut(MAX_INFLUENCES) {
            let s: f32 = w.iter().sum();
            w.iter_mut().for_each(|x| *x /= s);
        }
        let transforms: Vec<f32> = (0..j)
            .flat_map(|_| {
                let mut m = [0.0f32; 16];
                for (c, col) in m.chunks_mut(4).enumerate() {
                    for (r, x) in col.iter_mut().enumerate() {
                        *x = if r == 3 {
                            if c == 3 {
                                1.0
                            } else {
                                0.0
                            }
                        } else {
                            rng.next_f32() - 0.5
                        };
                    }
                }
                m
            })
            .collect();
        (rest, joints, weights, transforms)
    }

    #[test]
    fn matches_literal_formula() {
        let (rest, joints, weights, transforms) = random_case(257, 77, 7);
        let mut out = vec![0.0; rest.len()];
        skin_positions(&rest, &joints, &weights, &transforms, &mut out).unwrap();
        let want = skin_positions_literal(&rest, &joints, &weights, &transforms);
        for (a, b) in out.iter().zip(&want) {
            // Measured 6.0e-8: another f32 summation order.
            assert!((a - b).abs() < 6e-7, "{a} vs {b}");
        }
    }

    #[test]
    fn identity_transforms_keep_rest_pose() {
        let (rest, joints, weights, _) = random_case(64, 5, 3);
        let transforms: Vec<f32> = (0..5).flat_map(|_| Mat4::IDENTITY.0).collect();
        let mut out = vec![0.0; rest.len()];
        skin_positions(&rest, &joints, &weights, &transforms, &mut out).unwrap();
        // Measured 1.2e-7: Σ w = 1 only to f32 rounding.
        for (a, b) in out.iter().zip(&rest) {
            assert!((a - b).abs() < 1e-6);
        }
    }

    #[test]
    fn rejects_bad_input() {
        let (rest, mut joints, weights, mut transforms) = random_case(4, 3, 1);
        let mut out = vec![0.0; rest.len()];
        assert_eq!(
            skin_positions(&rest[..6], &joints, &weights, &transforms, &mut out),
            Err(KinematicsError::LengthMismatch)
        );
        joints[5] = 3;
        assert_eq!(
            skin_positions(&rest, &joints, &weights, &transforms, &mut out),
            Err(KinematicsError::JointIndexOutOfRange)
        );
        joints[5] = 0;
        transforms[2] = f32::NAN;
        assert_eq!(
            skin_positions(&rest, &joints, &weights, &transforms, &mut out),
            Err(KinematicsError::NonFinite)
        );
    }
}
