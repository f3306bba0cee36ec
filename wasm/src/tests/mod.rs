//! Crate-level tests: the paper's properties, finite-difference checks of the Jacobians, and the fast
//! paths against a literal implementation of the formulas (`literal`).

mod evaluator;
mod jacobian;
mod lengths;
mod literal;
mod properties;
mod skeleton;

use crate::rig::{Rig, RigBuffer};
use crate::skeleton::Skeleton;
use crate::synthetic::{self, Lcg, SyntheticSkeleton};

/// The synthetic skeleton and a rig on it.
pub(crate) fn synthetic_rig(seed: u64) -> (SyntheticSkeleton, Rig) {
    let s = synthetic::skeleton(seed);
    let rig = Rig::new(Skeleton::new(&s.desc()).unwrap()).unwrap();
    (s, rig)
}

/// Fills `id` with uniform values in [-a, a).
pub(crate) fn randomize(rig: &mut Rig, id: RigBuffer, a: f32, rng: &mut Lcg) {
    for x in rig.buffer_mut(id) {
        *x = rng.symmetric(a);
    }
}

/// Largest absolute difference.
pub(crate) fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}
