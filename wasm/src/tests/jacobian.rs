//! The analytic Jacobians against central finite differences of the rig itself, for keypoints on
//! joints and on skinned vertices, over every parameter block, with and without clamped values.
//! Bounds are ~10x the worst error measured (`cargo test`, native): central differences with a 1e-3
//! step in f32 inputs err by ~1e-7 relative, while a wrong column is off by O(1).

use super::{randomize, synthetic_rig};
use crate::affine::DVec3;
use crate::keypoints::{KeypointSet, VertexSkin};
use crate::mesh::Stages;
use crate::rig::{Rig, RigBuffer};
use crate::synthetic::{self, Lcg};

/// The input buffer and index behind Jacobian column `p`.
fn parameter(rig: &Rig, p: usize) -> (RigBuffer, usize) {
    let sk = rig.skeleton();
    let (j, k) = (sk.joint_count(), sk.component_count());
    match p {
        p if p < 3 * j => (RigBuffer::Rotations, p),
        p if p < 3 * j + 3 => (RigBuffer::Translation, p - 3 * j),
        p if p < 3 * j + 3 + k => (RigBuffer::SkeletonCoefficients, p - 3 * j - 3),
        p => (RigBuffer::AttributeOffsets, p - 3 * j - 3 - k),
    }
}

/// Keypoint positions in `f64` straight from the rig's world transforms (what `evaluate` rounds).
fn positions(set: &KeypointSet, rig: &Rig) -> Vec<DVec3> {
    (0..set.keypoint_count())
        .map(|n| {
            (set.anchor_start[n]..set.anchor_start[n + 1]).fold(DVec3::ZERO, |acc, i| {
                acc + rig.world[set.anchor_joint[i]].transform_point3(set.anchor_local[i])
                    * set.anchor_weight[i]
            })
        })
        .collect()
}

/// Checks every column of `set`'s Jacobian against central differences; returns the worst error.
fn check_against_finite_differences(rig: &mut Rig, set: &mut KeypointSet) -> f64 {
    rig.update().unwrap();
    set.evaluate(rig, true).unwrap();
    let jac = set.jacobian().to_vec();
    let p_count = set.parameter_count();
    let mut worst: f64 = 0.0;
    for p in 0..p_count {
        let (id, i) = parameter(rig, p);
        let x0 = rig.buffer(id)[i];
        let h = 1e-3f32;
        rig.buffer_mut(id)[i] = x0 + h;
        rig.update().unwrap();
        let plus = positions(set, rig);
        rig.buffer_mut(id)[i] = x0 - h;
        rig.update().unwrap();
        let minus = positions(set, rig);
        // The step actually taken, after rounding to f32.
        let step = f64::from(x0 + h) - f64::from(x0 - h);
        rig.buffer_mut(id)[i] = x0;
        for n in 0..set.keypoint_count() {
            let fd = (plus[n] - minus[n]) * (1.0 / step);
            for (c, want) in [fd.x, fd.y, fd.z].into_iter().enumerate() {
                let got = f64::from(jac[(n * 3 + c) * p_count + p]);
                worst = worst.max((got - want).abs() / (1.0 + want.abs()));
            }
        }
    }
    rig.update().unwrap();
    worst
}

fn posed_rig(seed: u64) -> Rig {
    let (_, mut rig) = synthetic_rig(seed);
    let mut rng = Lcg(seed + 100);
    randomize(&mut rig, RigBuffer::Rotations, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::SkeletonCoefficients, 1.0, &mut rng);
    randomize(&mut rig, RigBuffer::AttributeOffsets, 0.3, &mut rng);
    randomize(&mut rig, RigBuffer::Translation, 0.5, &mut rng);
    rig.update().unwrap();
    rig
}

#[test]
fn joint_jacobian_matches_finite_differences() {
    let mut rig = posed_rig(21);
    let j = rig.skeleton().joint_count() as u32;
    let indptr: Vec<u32> = (0..=j).collect();
    let indices: Vec<u32> = (0..j).collect();
    let mut set = KeypointSet::new(&rig, &indptr, &indices, &vec![1.0; j as usize], None).unwrap();
    assert_eq!(set.parameter_count(), 3 * 79 + 3 + 16 + 76);
    let worst = check_against_finite_differences(&mut rig, &mut set);
    // Measured 1.2e-7.
    assert!(worst < 1e-6, "worst relative error {worst:e}");
}

#[test]
fn vertex_and_mixed_keypoints_match_finite_differences_and_lbs() {
    let mut rig = posed_rig(22);
    let m = synthetic::mesh(
        rig.buffer(RigBuffer::JointPositions),
        &rig.skeleton().parents,
        400,
        0,
        0,
        5,
    );
    let skin = VertexSkin {
        rest: &m.template,
        joints: &m.skin_joints,
        weights: &m.skin_weights,
    };
    let j = rig.skeleton().joint_count() as u32;
    // Keypoint 0: vertex 10; 1: a blend of two vertices and a joint; 2: vertex 399.
    let indptr = [0, 1, 4, 5];
    let indices = [j + 10, j + 20, j + 21, 40, j + 399];
    let weights = [1.0, 0.25, 0.25, 0.5, 1.0];
    let mut set = KeypointSet::new(&rig, &indptr, &indices, &weights, Some(skin)).unwrap();
    let worst = check_against_finite_differences(&mut rig, &mut set);
    // Measured 7.3e-8.
    assert!(worst < 7e-7, "worst relative error {worst:e}");

    let mut mesh = m.to_mesh();
    mesh.evaluate(&rig, None, Stages::SKIN).unwrap();
    set.evaluate(&rig, false).unwrap();
    let x = mesh.positions();
    // Measured 6.0e-8 m: one f32 rounding of either side.
    for c in 0..3 {
        assert!(
            (set.positions()[c] - x[10 * 3 + c]).abs() < 6e-7,
            "a vertex keypoint is the LBS vertex"
        );
        assert!((set.positions()[6 + c] - x[399 * 3 + c]).abs() < 6e-7);
    }
}

#[test]
fn clamped_values_have_zero_columns() {
    let mut rig = posed_rig(23);
    let theta = rig.buffer(RigBuffer::Rotations)[30];
    rig.buffer_mut(RigBuffer::RotationMax)[30] = theta - 0.2;
    let ell = rig.buffer(RigBuffer::Attributes)[50];
    rig.buffer_mut(RigBuffer::AttributeMin)[50] = ell + 0.1;
    assert_eq!(rig.update(), Ok(2));
    let j = rig.skeleton().joint_count() as u32;
    let indptr: Vec<u32> = (0..=j).collect();
    let indices: Vec<u32> = (0..j).collect();
    let mut set = KeypointSet::new(&rig, &indptr, &indices, &vec![1.0; j as usize], None).unwrap();
    let worst = check_against_finite_differences(&mut rig, &mut set);
    // Measured 8.6e-8.
    assert!(worst < 1e-6, "worst relative error {worst:e}");
    set.evaluate(&rig, true).unwrap();
    let p = set.parameter_count();
    let column = |c: usize| (0..3 * j as usize).map(move |r| r * p + c);
    assert!(column(30).all(|i| set.jacobian()[i] == 0.0));
    assert!(column(3 * 79 + 3 + 16 + 50).all(|i| set.jacobian()[i] == 0.0));
}

#[test]
fn rejects_bad_keypoint_definitions() {
    use crate::error::KinematicsError as E;
    let rig = posed_rig(24);
    let new = |indptr: &[u32], indices: &[u32], weights: &[f32]| {
        KeypointSet::new(&rig, indptr, indices, weights, None).map(|_| ())
    };
    assert_eq!(
        new(&[0, 1], &[79], &[1.0]),
        Err(E::IndexOutOfRange),
        "a vertex without skin data"
    );
    assert_eq!(new(&[0, 2], &[1], &[1.0]), Err(E::LengthMismatch));
    assert_eq!(new(&[0, 1], &[1], &[f32::NAN]), Err(E::NonFinite));
    assert_eq!(new(&[], &[], &[]), Err(E::LengthMismatch));
    assert_eq!(
        new(&[0, 1, 0], &[1], &[1.0]),
        Err(E::LengthMismatch),
        "indptr must not decrease"
    );
}
