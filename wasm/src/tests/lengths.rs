//! Bone lengths spread over a segment with a twist joint (format version 2): a two-entry length moves
//! the twist joint by its share and the segment's end by the whole length, keeps the twist joint at
//! its fraction of the segment, and its Jacobian column is the sum over both entries. Bounds are ~10x
//! the largest difference measured (`cargo test`, native).

use super::{randomize, synthetic_rig};
use crate::affine::DVec3;
use crate::keypoints::KeypointSet;
use crate::rig::{Rig, RigBuffer};
use crate::skeleton::{AttributeKind, Skeleton, SkeletonDesc};
use crate::synthetic::Lcg;

fn joints(rig: &Rig) -> Vec<DVec3> {
    rig.world.iter().map(|w| w.translation).collect()
}

/// The spread lengths of a rig: `(attribute, twist joint, end joint)`.
fn spread_lengths(rig: &Rig) -> Vec<(usize, usize, usize)> {
    let sk = rig.skeleton();
    (0..sk.attribute_count())
        .filter(|&a| sk.entries_of(a).len() == 2)
        .map(|a| (a, sk.entries_of(a)[0].joint, sk.entries_of(a)[1].joint))
        .collect()
}

#[test]
fn a_straight_segment_grows_by_the_length_along_the_bone_with_the_twist_joint_at_its_share() {
    // root → start → twist → end on one line, −y in start's frame (its rest frame rotated and posed,
    // so the bone points anywhere in the world). Bones of 0.125 and 0.375 m: shares 1/4 and 3/4 and
    // ℓ = 1/16 m are exact in f32, so only f64 rounding is left.
    let rest_offsets = [0.0, 0.9, 0.0, 0.1, 0.0, 0.0, 0.0, -0.125, 0.0, 0.0, -0.375, 0.0];
    let rest_rotations = [0.0, 0.0, 0.0, 0.3, -0.2, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let (sw, se) = (0.25f32, 0.75f32);
    let desc = SkeletonDesc {
        parents: &[-1, 0, 1, 2],
        rest_rotations: &rest_rotations,
        rest_offsets: &rest_offsets,
        attribute_kinds: &[1],
        attribute_joints: &[3],
        length_start: &[0, 2],
        length_joints: &[2, 3],
        length_directions: &[0.0, -sw, 0.0, 0.0, -se, 0.0],
        component_count: 0,
        basis: &[],
        mean: &[],
    };
    let mut rig = Rig::new(Skeleton::new(&desc).unwrap()).unwrap();
    rig.buffer_mut(RigBuffer::Rotations)[..6].copy_from_slice(&[0.2, 0.1, -0.3, 0.7, -0.4, 0.9]);
    rig.update().unwrap();
    let before = joints(&rig);
    let bone = before[3] - before[1];
    let bone_unit = bone * (1.0 / bone.length());
    let ell = 0.0625;
    rig.buffer_mut(RigBuffer::AttributeOffsets)[0] = ell as f32;
    rig.update().unwrap();
    let after = joints(&rig);
    let (twist_shift, end_shift) = (after[2] - before[2], after[3] - before[3]);
    // Measured 2.6e-17 m and 6.6e-17 m.
    assert!(
        (twist_shift - bone_unit * (f64::from(sw) * ell)).length() < 3e-16,
        "twist joint: its share"
    );
    assert!(
        (end_shift - bone_unit * ell).length() < 7e-16,
        "end joint: ℓ along the bone"
    );
    assert!(
        (after[1] - before[1]).length() == 0.0,
        "the segment's start stays"
    );
    let fraction = |p: &[DVec3]| (p[2] - p[1]).length() / (p[3] - p[1]).length();
    // Measured 5.6e-17 and 1.1e-16 m: the twist joint stays at a quarter of the segment, which grows by ℓ.
    assert!((fraction(&after) - 0.25).abs() < 6e-16 && (fraction(&before) - 0.25).abs() < 6e-16);
    assert!(
        ((after[3] - after[1]).length() - 0.5 - ell).abs() < 1.2e-15,
        "the segment grows by ℓ"
    );
}

#[test]
fn spread_lengths_move_both_bones_of_the_segment_by_their_shares() {
    let (_, mut rig) = synthetic_rig(41);
    let mut rng = Lcg(42);
    randomize(&mut rig, RigBuffer::Rotations, 0.8, &mut rng);
    rig.update().unwrap();
    let before = joints(&rig);
    let sk = rig.skeleton().clone();
    let spread = spread_lengths(&rig);
    assert_eq!(spread.len(), 8, "forearm, lower arm, thigh and shin, both sides");
    for &(a, w, e) in &spread {
        assert_eq!(sk.attributes()[a].kind, AttributeKind::BoneLength);
        assert_eq!(
            (sk.parent(e), sk.attributes()[a].joint),
            (Some(w), e),
            "twist joint, then end joint"
        );
        let start = sk.parent(w).unwrap();
        let share = sk.entries_of(a)[0].direction.length();
        let shares = share + sk.entries_of(a)[1].direction.length();
        // Measured 2.9e-8: the shares are f32 inputs.
        assert!((shares - 1.0).abs() < 3e-7, "attribute {a}: shares sum to 1");
        let ell = f64::from(0.05f32);
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = ell as f32;
        rig.update().unwrap();
        let after = joints(&rig);
        let path = |p: &[DVec3]| (p[w] - p[start]).length() + (p[e] - p[w]).length();
        let fraction = |p: &[DVec3]| (p[w] - p[start]).length() / path(p);
        // Measured 6.2e-17 m, 1.5e-16 m and 1.2e-9 (the f32 shares are proportional to the bones
        // within their rounding).
        // A bent segment (posed twist joint) alike.
        assert!(
            ((after[w] - before[w]).length() - share * ell).abs() < 6e-16,
            "attribute {a}: twist joint by its share"
        );
        assert!(
            (path(&after) - path(&before) - ell * shares).abs() < 1.5e-15,
            "attribute {a}: path grows by ℓ"
        );
        assert!(
            (fraction(&after) - fraction(&before)).abs() < 1.3e-8,
            "attribute {a}: twist at its fraction"
        );
        let end_shift = after[e] - before[e];
        for j in 0..sk.joint_count() {
            let want = match (sk.is_in_subtree(j, e), sk.is_in_subtree(j, w)) {
                (true, _) => before[j] + end_shift,
                (false, true) => after[w],
                _ => before[j],
            };
            // Measured 2.5e-16 m.
            assert!((after[j] - want).length() < 2.5e-15, "attribute {a}, joint {j}");
        }
        rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = 0.0;
    }
}

#[test]
fn a_spread_length_differentiates_as_the_sum_of_its_entries() {
    let (_, mut rig) = synthetic_rig(43);
    let mut rng = Lcg(44);
    randomize(&mut rig, RigBuffer::Rotations, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::SkeletonCoefficients, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::AttributeOffsets, 0.1, &mut rng);
    rig.update().unwrap();
    let j_count = rig.skeleton().joint_count();
    let indptr: Vec<u32> = (0..=j_count as u32).collect();
    let indices: Vec<u32> = (0..j_count as u32).collect();
    let mut set = KeypointSet::new(&rig, &indptr, &indices, &vec![1.0; j_count], None).unwrap();
    set.evaluate(&rig, true).unwrap();
    let jac = set.jacobian().to_vec();
    let p_count = set.parameter_count();
    let first_attribute = p_count - rig.skeleton().attribute_count();
    let mut worst: f64 = 0.0;
    for (a, w, e) in spread_lengths(&rig) {
        let column = |j: usize| {
            let at = |c: usize| f64::from(jac[(j * 3 + c) * p_count + first_attribute + a]);
            DVec3::new(at(0), at(1), at(2))
        };
        let x0 = rig.buffer(RigBuffer::AttributeOffsets)[a];
        let h = 1e-3f32;
        let mut at = |x: f32| {
            rig.buffer_mut(RigBuffer::AttributeOffsets)[a] = x;
            rig.update().unwrap();
            joints(&rig)
        };
        let (plus, minus) = (at(x0 + h), at(x0 - h));
        at(x0);
        let step = f64::from(x0 + h) - f64::from(x0 - h);
        for j in 0..j_count {
            let fd = (plus[j] - minus[j]) * (1.0 / step);
            worst = worst.max((column(j) - fd).length());
        }
        // M_p is a rotation times the chain's uniform scale: the twist joint moves by its share of
        // the length (in scaled units), the end joint by the world sum of both entries.
        let start = rig.skeleton().parent(w).unwrap();
        let chain_scale = rig.world[start].matrix3.x_axis.length();
        let share = rig.skeleton().entries_of(a)[0].direction.length();
        // Measured 1.1e-8 (the f32 Jacobian); the end's column differs from the twist's by ≥ 0.44.
        assert!(
            (column(w).length() - share * chain_scale).abs() < 1.2e-7,
            "attribute {a}: twist column is its share"
        );
        assert!(
            (column(e) - column(w)).length() > 0.1,
            "attribute {a}: the end joint also gets its own entry"
        );
    }
    // Measured 5.0e-8: central differences through f32 inputs.
    assert!(worst < 5e-7, "worst error {worst:e}");
}
