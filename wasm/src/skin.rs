//! Linear blend skinning with a fixed number of influences per vertex (supplement §C):
//! `x_i = Σ_k ω_ik G_{j(i,k)} x̃_i`.

use crate::error::KinematicsError;

/// Influences per vertex. Vertices with fewer influences pad with weight 0.
pub const MAX_INFLUENCES: usize = 8;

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
    for i in 0..v {
        let mut blended = [0.0f32; 12];
        for k in 0..MAX_INFLUENCES {
            let w = weights[i * MAX_INFLUENCES + k];
            if w == 0.0 {
                continue;
            }
            let j = usize::from(joints[i * MAX_INFLUENCES + k]);
            let g = &transforms[j * 16..j * 16 + 16];
            // Only the affine 3x4 part matters; blend it once, then apply it once.
            for c in 0..4 {
                for r in 0..3 {
                    blended[c * 3 + r] += w * g[c * 4 + r];
                }
            }
        }
        let p = &rest[i * 3..i * 3 + 3];
        for r in 0..3 {
            out[i * 3 + r] =
                blended[r] * p[0] + blended[3 + r] * p[1] + blended[6 + r] * p[2] + blended[9 + r];
        }
    }
    Ok(())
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
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        }
    }

    #[test]
    fn identity_transforms_keep_rest_pose() {
        let (rest, joints, weights, _) = random_case(64, 5, 3);
        let transforms: Vec<f32> = (0..5).flat_map(|_| Mat4::IDENTITY.0).collect();
        let mut out = vec![0.0; rest.len()];
        skin_positions(&rest, &joints, &weights, &transforms, &mut out).unwrap();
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
