//! Validation of skeleton descriptions and the per-joint tables `Skeleton::new` builds.

use crate::error::KinematicsError;
use crate::skeleton::{Skeleton, SkeletonDesc};

/// A description with zero rest frames and one length entry per length, on its own joint.
fn desc<'a>(
    parents: &'a [i32],
    zeros: &'a [f32],
    kinds: &'a [u32],
    joints: &'a [u32],
    start: &'a [u32],
    entry_joints: &'a [u32],
) -> SkeletonDesc<'a> {
    SkeletonDesc {
        parents,
        rest_rotations: &zeros[..parents.len() * 3],
        rest_offsets: &zeros[..parents.len() * 3],
        attribute_kinds: kinds,
        attribute_joints: joints,
        length_start: start,
        length_joints: entry_joints,
        length_directions: &zeros[..entry_joints.len() * 3],
        component_count: 0,
        basis: &[],
        mean: &[],
    }
}

#[test]
fn rejects_bad_trees_kinds_and_lengths() {
    let z = [0.0f32; 30];
    assert!(Skeleton::new(&desc(&[-1, 0, 1], &z, &[0, 1], &[0, 2], &[0, 0, 1], &[2])).is_ok());
    for parents in [&[0, 0, 1][..], &[-1, 2, 0], &[-1, -1, 1], &[-1, 0, 2]] {
        let e = Skeleton::new(&desc(parents, &z, &[], &[], &[0], &[])).unwrap_err();
        assert_eq!(e, KinematicsError::InvalidParents, "{parents:?}");
    }
    let e = Skeleton::new(&desc(&[-1, 0], &z, &[2], &[0], &[0, 0], &[])).unwrap_err();
    assert_eq!(e, KinematicsError::InvalidAttribute);
    let e = Skeleton::new(&desc(&[-1, 0], &z, &[0], &[2], &[0, 0], &[])).unwrap_err();
    assert_eq!(e, KinematicsError::InvalidAttribute);
    let mut d = desc(&[-1, 0], &z, &[0], &[1], &[0, 0], &[]);
    d.rest_offsets = &z[..5];
    assert_eq!(Skeleton::new(&d).unwrap_err(), KinematicsError::LengthMismatch);
    let mut bad = [0.0f32; 6];
    bad[4] = f32::INFINITY;
    let mut d = desc(&[-1, 0], &z, &[0], &[1], &[0, 0], &[]);
    d.rest_offsets = &bad;
    assert_eq!(Skeleton::new(&d).unwrap_err(), KinematicsError::NonFinite);
    let mut d = desc(&[-1, 0], &z, &[1], &[1], &[0, 1], &[1]);
    d.length_directions = &bad[3..];
    assert_eq!(Skeleton::new(&d).unwrap_err(), KinematicsError::NonFinite);
}

#[test]
fn rejects_bad_length_entries() {
    let z = [0.0f32; 30];
    let (parents, kinds, joints) = (&[-1, 0, 1][..], &[1, 0][..], &[2, 1][..]);
    let new = |start: &[u32], entry_joints: &[u32]| {
        Skeleton::new(&desc(parents, &z, kinds, joints, start, entry_joints)).map(|_| ())
    };
    assert_eq!(new(&[0, 2, 2], &[1, 2]), Ok(()));
    use KinematicsError::{InvalidAttribute, LengthMismatch};
    assert_eq!(new(&[0, 2], &[1, 2]), Err(LengthMismatch), "A+1 starts");
    assert_eq!(new(&[1, 2, 2], &[1, 2]), Err(LengthMismatch), "starts at 0");
    assert_eq!(
        new(&[0, 2, 1], &[1, 2]),
        Err(LengthMismatch),
        "non-decreasing, E last"
    );
    assert_eq!(new(&[0, 2, 3], &[1, 2]), Err(LengthMismatch), "E last");
    let mut d = desc(parents, &z, kinds, joints, &[0, 2, 2], &[1, 2]);
    d.length_directions = &z[..3];
    assert_eq!(Skeleton::new(&d).unwrap_err(), LengthMismatch, "[E,3] directions");
    assert_eq!(
        new(&[0, 2, 2], &[1, 3]),
        Err(InvalidAttribute),
        "an entry's joint < J"
    );
    assert_eq!(
        new(&[0, 2, 2], &[0, 2]),
        Err(InvalidAttribute),
        "no entry moves the root"
    );
    assert_eq!(
        new(&[0, 1, 2], &[1, 2]),
        Err(InvalidAttribute),
        "a scale with an entry"
    );
    assert_eq!(
        new(&[0, 0, 0], &[]),
        Err(InvalidAttribute),
        "a length without entries"
    );
}

#[test]
fn groups_scales_and_entries_by_joint() {
    let z = [0.0f32; 30];
    let d = desc(
        &[-1, 0, 1],
        &z,
        &[0, 1, 1, 0],
        &[2, 2, 1, 0],
        &[0, 0, 2, 3, 3],
        &[1, 2, 2],
    );
    let s = Skeleton::new(&d).unwrap();
    assert_eq!(s.scales_of(0), &[3]);
    assert_eq!(s.scales_of(1), &[] as &[usize]);
    assert_eq!(s.scales_of(2), &[0]);
    assert_eq!(s.lengths_of(0), &[] as &[usize]);
    assert_eq!(s.lengths_of(1), &[0]);
    assert_eq!(s.lengths_of(2), &[1, 2]);
    let owners: Vec<usize> = s.length_entries().iter().map(|e| e.attribute).collect();
    assert_eq!(owners, [1, 1, 2]);
    assert_eq!(s.entries_of(1).len(), 2);
    assert!(s.entries_of(0).is_empty() && s.entries_of(3).is_empty());
    assert!(s.is_in_subtree(2, 1) && s.is_in_subtree(1, 1) && !s.is_in_subtree(0, 1));
}
