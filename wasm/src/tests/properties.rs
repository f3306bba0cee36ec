//! The paper's properties of the skeleton (issue 4, item 6) and FK against the literal formula.
//! The rig computes in f64, so the joint properties hold to f64 rounding; bounds are ~10x the largest
//! difference measured (`cargo test`, native), f32 outputs within one f32 step of the literal's.

use super::literal::{self, Inputs};
use super::{max_diff, randomize, synthetic_rig};
use crate::affine::DVec3;
use crate::error::KinematicsError;
use crate::rig::{LimitMode, Rig, RigBuffer};
use crate::skeleton::AttributeKind;
use crate::synthetic::Lcg;

/// Largest |a − b| in units of one f32 step at the larger magnitude (0 where equal).
fn f32_steps(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (x.abs().max(y.abs()) * f32::EPSILON).max(f32::MIN_POSITIVE))
        .fold(0.0, f32::max)
}

fn joints(rig: &Rig) -> Vec<DVec3> {
    rig.world.iter().map(|w| w.translation).collect()
}

fn random_pose(rig: &mut Rig, seed: u64) {
    let mut rng = Lcg(seed);
    randomize(rig, RigBuffer::Rotations, 0.8, &mut rng);
    rig.update().unwrap();
}

#[test]
fn fk_matches_the_literal_product_over_the_chain() {
    let (s, mut rig) = synthetic_rig(3);
    let mut rng = Lcg(17);
    randomize(&mut rig, RigBuffer::Rotations, 1.5, &mut rng);
    randomize(&mut rig, RigBuffer::SkeletonCoefficients, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::AttributeOffsets, 0.3, &mut rng);
    rig.buffer_mut(RigBuffer::Translation)
        .copy_from_slice(&[0.2, -0.1, 0.4]);
    rig.update().unwrap();
    let x = Inputs {
        rotations: rig.buffer(RigBuffer::Rotations),
        translation: [0.2, -0.1, 0.4],
        coefficients: rig.buffer(RigBuffer::SkeletonCoefficients),
        offsets: rig.buffer(RigBuffer::AttributeOffsets),
    };
    let literal_world = literal::world(&s, &x);
    let mut worst: f64 = 0.0;
    for (w, l) in rig.world.iter().zip(&literal_world) {
        let cols = [
            w.matrix3.x_axis,
            w.matrix3.y_axis,
            w.matrix3.z_axis,
            w.translation,
        ];
        for (c, v) in cols.iter().enumerate() {
            for (r, got) in [v.x, v.y, v.z].into_iter().enumerate() {
                worst = worst.max((got - l[r][c]).abs());
            }
        }
    }
    // Measured 4.7e-16 in f64.
    assert!(worst < 5e-15, "f64 world transforms differ by {worst:e}");
    let world = literal::to_cols(&literal_world);
    let skinning = literal::to_cols(&literal::skinning(&s, &x));
    let ell: Vec<f32> = literal::attributes(&s, &x).iter().map(|&v| v as f32).collect();
    // Measured 0: both round f64 values this close to the same f32; one step where they straddle
    // a rounding boundary.
    assert!(f32_steps(rig.buffer(RigBuffer::WorldTransforms), &world) <= 1.0);
    assert!(f32_steps(rig.buffer(RigBuffer::SkinningTransforms), &skinning) <= 1.0);
    assert!(f32_steps(rig.buffer(RigBuffer::Attributes), &ell) <= 1.0);
}

#[test]
fn zero_pose_and_attributes_give_the_template() {
    let (_, rig) = synthetic_rig(4);
    let g = rig.buffer(RigBuffer::SkinningTransforms);
    let identity: Vec<f32> = (0..g.len())
        .map(|i| if i % 16 % 5 == 0 { 1.0 } else { 0.0 })
        .collect();
    // Measured 4.4e-16: T·T⁻¹ in f64, whose residue f32 keeps at that size.
    assert!(max_diff(g, &identity) < 5e-15, "G_j = I at the rest pose");
    assert!(rig.buffer(RigBuffer::PoseFeatures).iter().all(|&f| f == 0.0));
    let rest = &rig.skeleton().rest_world_inverse;
    for (w, inv) in rig.world.iter().zip(rest) {
        // Measured 3.2e-16 m.
        assert!((w.translation - inv.inverse().translation).length() < 3e-15);
    }
}

#[test]
fn a_scale_scales_exactly_its_subtree_by_two_to_the_sigma() {
    let (_, mut rig) = synthetic_rig(5);
    random_pose(&mut rig, 8);
    let before = joints(&rig);
    let sk = rig.skeleton().clone();
    for (a, at) in sk.attributes().iter().enumerate() {
        if at.kind != AttributeKind::Scale {
            continue;
        }
        let sigma = 0.37f32;
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = sigma;
        rig.update().unwrap();
        let after = joints(&rig);
        let pivot = before[at.joint];
        for j in 0..sk.joint_count() {
            let want = if sk.is_in_subtree(j, at.joint) {
                pivot + (before[j] - pivot) * f64::from(sigma).exp2()
            } else {
                before[j]
            };
            // Measured 6.3e-16 m.
            assert!((after[j] - want).length() < 6e-15, "attribute {a}, joint {j}");
        }
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = 0.0;
    }
}

/// Lengths with one entry; the two-entry ones (spread over a twist joint) are in `lengths`.
#[test]
fn a_bone_length_moves_exactly_its_joint_and_descendants_rigidly() {
    let (_, mut rig) = synthetic_rig(6);
    random_pose(&mut rig, 9);
    let before = joints(&rig);
    let sk = rig.skeleton().clone();
    let mut checked = 0;
    for (a, at) in sk.attributes().iter().enumerate() {
        if at.kind != AttributeKind::BoneLength || sk.entries_of(a).len() != 1 {
            continue;
        }
        assert_eq!(
            sk.entries_of(a)[0].joint,
            at.joint,
            "a one-entry length moves its own joint"
        );
        checked += 1;
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = 0.05;
        rig.update().unwrap();
        let after = joints(&rig);
        let shift = after[at.joint] - before[at.joint];
        // Measured 2.2e-9 m: 0.05 and the direction are f32 inputs.
        assert!(
            (shift.length() - 0.05).abs() < 2e-8,
            "unit direction, no scale: moves 5 cm"
        );
        for j in 0..sk.joint_count() {
            let want = if sk.is_in_subtree(j, at.joint) {
                before[j] + shift
            } else {
                before[j]
            };
            // Measured 3.3e-16 m.
            assert!((after[j] - want).length() < 3e-15, "attribute {a}, joint {j}");
        }
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = 0.0;
    }
    assert_eq!(checked, 60 - 8, "all lengths but the four spread pairs");
}

fn mirror(v: DVec3) -> DVec3 {
    DVec3::new(-v.x, v.y, v.z)
}

/// Mirrors a pose: joint j's angles go to its twin as (x, -y, -z).
fn mirrored_pose(pose: &[f32], twin: &[usize]) -> Vec<f32> {
    let mut out = vec![0.0; pose.len()];
    for (j, &t) in twin.iter().enumerate() {
        out[t * 3..t * 3 + 3].copy_from_slice(&[pose[j * 3], -pose[j * 3 + 1], -pose[j * 3 + 2]]);
    }
    out
}

#[test]
fn left_and_right_attributes_mirror() {
    let (s, mut rig) = synthetic_rig(7);
    let mut rng = Lcg(10);
    let pose: Vec<f32> = (0..s.parents.len() * 3).map(|_| rng.symmetric(0.6)).collect();
    let pose_m = mirrored_pose(&pose, &s.joint_mirror);
    let mut paired = 0;
    for (a, &twin) in s.attribute_mirror.iter().enumerate() {
        if twin == a {
            continue;
        }
        paired += 1;
        let mut run = |attr: usize, pose: &[f32]| {
            rig.buffer_mut(RigBuffer::AttributeOffsets).fill(0.0);
            rig.buffer_mut(RigBuffer::AttributeOffsets)[attr] = 0.2;
            rig.buffer_mut(RigBuffer::Rotations).copy_from_slice(pose);
            rig.update().unwrap();
            joints(&rig)
        };
        let left = run(a, &pose);
        let right = run(twin, &pose_m);
        // Measured 0: negation is exact and sin_cos is odd; 1e-15 m (~5 f64 steps at 1 m) allows
        // a rounding that is not.
        for (j, &tj) in s.joint_mirror.iter().enumerate() {
            assert!(
                (right[tj] - mirror(left[j])).length() < 1e-15,
                "attribute {a}, joint {j}"
            );
        }
    }
    assert_eq!(
        paired, 66,
        "76 attributes, 10 of them (body, head, spine, neck) on the midline"
    );
}

#[test]
fn skeleton_components_keep_a_symmetric_body_symmetric() {
    let (s, mut rig) = synthetic_rig(11);
    let mut rng = Lcg(12);
    randomize(&mut rig, RigBuffer::SkeletonCoefficients, 2.0, &mut rng);
    rig.update().unwrap();
    let p = joints(&rig);
    // Measured 0, as for the mirrored attributes above.
    for (j, &t) in s.joint_mirror.iter().enumerate() {
        assert!((p[t] - mirror(p[j])).length() < 1e-15, "joint {j}");
    }
}

#[test]
fn pose_features_are_the_first_two_columns_minus_identity() {
    let (_, mut rig) = synthetic_rig(13);
    random_pose(&mut rig, 14);
    let theta = rig.buffer(RigBuffer::Rotations).to_vec();
    let f = rig.buffer(RigBuffer::PoseFeatures);
    for j in 0..theta.len() / 3 {
        let r = literal::euler([0, 1, 2].map(|c| f64::from(theta[j * 3 + c])));
        let want = [r[0][0] - 1.0, r[1][0], r[2][0], r[0][1], r[1][1] - 1.0, r[2][1]];
        for c in 0..6 {
            // Measured 2.9e-8: the features are f32.
            assert!((f64::from(f[j * 6 + c]) - want[c]).abs() < 3e-7);
        }
    }
}

#[test]
fn limits_clamp_and_report_or_reject() {
    let (_, mut rig) = synthetic_rig(15);
    rig.buffer_mut(RigBuffer::RotationMax)[4] = 0.5;
    rig.buffer_mut(RigBuffer::AttributeMin)[2] = -0.1;
    rig.buffer_mut(RigBuffer::Rotations)[4] = 0.9;
    rig.buffer_mut(RigBuffer::AttributeOffsets)[2] = -0.4;
    assert_eq!(rig.update(), Ok(2));
    assert_eq!(rig.clamped_count(), 2);
    assert_eq!(rig.buffer(RigBuffer::EffectiveRotations)[4], 0.5);
    assert_eq!(rig.buffer(RigBuffer::Attributes)[2], -0.1);
    let clamped = rig.buffer(RigBuffer::WorldTransforms).to_vec();
    rig.set_limit_mode(LimitMode::Error);
    rig.buffer_mut(RigBuffer::Rotations)[7] = 0.3;
    assert_eq!(rig.update(), Err(KinematicsError::OutOfRange));
    assert_eq!(
        rig.buffer(RigBuffer::WorldTransforms),
        &clamped[..],
        "a rejected update changes nothing"
    );
    rig.buffer_mut(RigBuffer::Rotations)[4] = 0.5;
    rig.buffer_mut(RigBuffer::AttributeOffsets)[2] = -0.1;
    assert_eq!(rig.update(), Ok(0), "values on the limit are inside");
    rig.buffer_mut(RigBuffer::RotationMin)[0] = 1.0;
    rig.buffer_mut(RigBuffer::RotationMax)[0] = -1.0;
    assert_eq!(rig.update(), Err(KinematicsError::InvalidLimits));
}

#[test]
fn non_finite_inputs_are_rejected_and_change_nothing() {
    let (_, mut rig) = synthetic_rig(16);
    random_pose(&mut rig, 17);
    let before = rig.buffer(RigBuffer::SkinningTransforms).to_vec();
    for (id, value) in [
        (RigBuffer::Rotations, f32::NAN),
        (RigBuffer::Translation, f32::INFINITY),
        (RigBuffer::SkeletonCoefficients, f32::NEG_INFINITY),
        (RigBuffer::AttributeOffsets, f32::NAN),
        (RigBuffer::RotationMin, f32::NAN),
    ] {
        let keep = rig.buffer(id)[0];
        rig.buffer_mut(id)[0] = value;
        assert_eq!(rig.update(), Err(KinematicsError::NonFinite), "{id:?}");
        assert_eq!(rig.buffer(RigBuffer::SkinningTransforms), &before[..]);
        rig.buffer_mut(id)[0] = keep;
    }
    // Finite inputs whose attribute sum overflows are caught too.
    rig.buffer_mut(RigBuffer::SkeletonCoefficients).fill(f32::MAX);
    rig.buffer_mut(RigBuffer::AttributeOffsets).fill(f32::MAX);
    assert!(rig.update().is_err());
}

#[test]
fn a_skeleton_too_large_for_f32_is_rejected_at_creation() {
    let mut s = crate::synthetic::skeleton(18);
    s.rest_offsets[4] = 1e31;
    let skeleton = crate::skeleton::Skeleton::new(&s.desc()).unwrap();
    assert_eq!(Rig::new(skeleton).unwrap_err(), KinematicsError::NonFinite);
}
