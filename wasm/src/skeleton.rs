//! The template skeleton and its skeletal attributes (paper §3.2, supplement §B–C), validated once.
//!
//! A skeleton of J joints lists the root first and every parent before its children. Joint `a` has a
//! rest rotation θ̄_a (XYZ Euler, radians) and a rest offset t̄_a (metres, in the parent's frame; the
//! root's in world space). Each of the A attributes is either a *scale* σ, which multiplies its
//! joint's local space (and so the subtree and the skin it drives) by 2^σ, or a *bone length* t,
//! which moves its joint by t·t_e along a fixed direction t_e given in the parent's frame. Several
//! attributes may act on one joint; their effects add. ℓ = mean + Σ_n β^k_n K_n + δℓ.

use crate::affine::{DAffine3, DMat3, DVec3};
use crate::error::KinematicsError;

/// What a skeletal attribute changes. The numeric values cross the wasm boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttributeKind {
    /// log2 scale of the joint's local space (code 0).
    Scale,
    /// Metres along the attribute's direction, added to the joint's rest offset (code 1).
    BoneLength,
}

impl AttributeKind {
    /// Decodes the boundary's numeric kind.
    pub fn from_code(code: u32) -> Option<AttributeKind> {
        match code {
            0 => Some(AttributeKind::Scale),
            1 => Some(AttributeKind::BoneLength),
            _ => None,
        }
    }
}

/// One skeletal attribute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attribute {
    /// Scale or bone length.
    pub kind: AttributeKind,
    /// The joint it acts on.
    pub joint: usize,
    /// t_e in the parent's frame (bone lengths; zero for scales).
    pub direction: DVec3,
}

/// The arrays that describe a skeleton, as the model file stores them.
#[derive(Debug, Clone, Copy)]
pub struct SkeletonDesc<'a> {
    /// `[J]` parent of each joint: -1 for joint 0 (the root), else an index below the joint's own.
    pub parents: &'a [i32],
    /// `[J,3]` rest rotations θ̄ (XYZ Euler, radians).
    pub rest_rotations: &'a [f32],
    /// `[J,3]` rest offsets t̄ in the parent's frame, metres.
    pub rest_offsets: &'a [f32],
    /// `[A]` attribute kinds: 0 scale, 1 bone length.
    pub attribute_kinds: &'a [u32],
    /// `[A]` joint each attribute acts on.
    pub attribute_joints: &'a [u32],
    /// `[A,3]` bone-length directions t_e in the parent's frame (ignored for scales).
    pub attribute_directions: &'a [f32],
    /// K, the number of skeleton PCA components.
    pub component_count: usize,
    /// `[K,A]` PCA basis: row n is K_n.
    pub basis: &'a [f32],
    /// `[A]` mean attributes, or empty for zero.
    pub mean: &'a [f32],
}

/// A validated skeleton with what every evaluation reuses precomputed.
#[derive(Debug, Clone)]
pub struct Skeleton {
    pub(crate) parents: Vec<i32>,
    pub(crate) rest_rotations: Vec<DMat3>,
    pub(crate) rest_offsets: Vec<DVec3>,
    pub(crate) attributes: Vec<Attribute>,
    /// `[K,A]`: the PCA basis, row n = K_n.
    pub(crate) basis: Vec<f64>,
    /// `[A,K]`: the basis transposed, so one attribute's K coefficients are contiguous.
    pub(crate) basis_t: Vec<f64>,
    pub(crate) mean: Vec<f64>,
    pub(crate) component_count: usize,
    /// CSR of the attributes acting on each joint: `joint_attributes[start[j]..start[j + 1]]`.
    pub(crate) joint_attribute_start: Vec<usize>,
    pub(crate) joint_attributes: Vec<usize>,
    /// T_j(θ̄, t̄, 0, 0, 0)^-1: world to joint j's rest frame.
    pub(crate) rest_world_inverse: Vec<DAffine3>,
}

fn all_finite(s: &[f32]) -> bool {
    s.iter().all(|x| x.is_finite())
}

impl Skeleton {
    /// Validates `desc` and precomputes the rest pose.
    ///
    /// # Errors
    /// `LengthMismatch` when an array's length disagrees with J, A or K; `NonFinite` for NaN or
    /// infinity; `InvalidParents` unless joint 0 is the only root and parents precede children;
    /// `InvalidAttribute` for an unknown kind or a joint index ≥ J.
    pub fn new(desc: &SkeletonDesc) -> Result<Skeleton, KinematicsError> {
        let j_count = desc.parents.len();
        let a_count = desc.attribute_kinds.len();
        let k_count = desc.component_count;
        if j_count == 0
            || desc.rest_rotations.len() != j_count * 3
            || desc.rest_offsets.len() != j_count * 3
            || desc.attribute_joints.len() != a_count
            || desc.attribute_directions.len() != a_count * 3
            || desc.basis.len() != k_count * a_count
            || !(desc.mean.is_empty() || desc.mean.len() == a_count)
        {
            return Err(KinematicsError::LengthMismatch);
        }
        for s in [
            desc.rest_rotations,
            desc.rest_offsets,
            desc.attribute_directions,
            desc.basis,
            desc.mean,
        ] {
            if !all_finite(s) {
                return Err(KinematicsError::NonFinite);
            }
        }
        let tree_ok = desc.parents.iter().enumerate().all(|(j, &p)| {
            if j == 0 {
                p == -1
            } else {
                p >= 0 && (p as usize) < j
            }
        });
        if !tree_ok {
            return Err(KinematicsError::InvalidParents);
        }
        let mut attributes = Vec::with_capacity(a_count);
        for a in 0..a_count {
            let kind =
                AttributeKind::from_code(desc.attribute_kinds[a]).ok_or(KinematicsError::InvalidAttribute)?;
            let joint = desc.attribute_joints[a] as usize;
            if joint >= j_count {
                return Err(KinematicsError::InvalidAttribute);
            }
            let direction = match kind {
                AttributeKind::Scale => DVec3::ZERO,
                AttributeKind::BoneLength => DVec3::from_slice(&desc.attribute_directions[a * 3..]),
            };
            attributes.push(Attribute {
                kind,
                joint,
                direction,
            });
        }
        let mut joint_attribute_start = vec![0usize; j_count + 1];
        for at in &attributes {
            joint_attribute_start[at.joint + 1] += 1;
        }
        for j in 0..j_count {
            joint_attribute_start[j + 1] += joint_attribute_start[j];
        }
        let mut fill = joint_attribute_start.clone();
        let mut joint_attributes = vec![0usize; a_count];
        for (a, at) in attributes.iter().enumerate() {
            joint_attributes[fill[at.joint]] = a;
            fill[at.joint] += 1;
        }
        let mut basis_t = vec![0.0; a_count * k_count];
        for n in 0..k_count {
            for a in 0..a_count {
                basis_t[a * k_count + n] = f64::from(desc.basis[n * a_count + a]);
            }
        }
        let rest_rotations: Vec<DMat3> = (0..j_count)
            .map(|j| DMat3::from_euler_xyz(DVec3::from_slice(&desc.rest_rotations[j * 3..])))
            .collect();
        let rest_offsets: Vec<DVec3> = (0..j_count)
            .map(|j| DVec3::from_slice(&desc.rest_offsets[j * 3..]))
            .collect();
        let mut rest_world: Vec<DAffine3> = Vec::with_capacity(j_count);
        for j in 0..j_count {
            let local = DAffine3 {
                matrix3: rest_rotations[j],
                translation: rest_offsets[j],
            };
            let world = match desc.parents[j] {
                p if p < 0 => local,
                p => rest_world[p as usize].mul_affine(&local),
            };
            rest_world.push(world);
        }
        Ok(Skeleton {
            parents: desc.parents.to_vec(),
            rest_rotations,
            rest_offsets,
            attributes,
            basis: desc.basis.iter().map(|&x| f64::from(x)).collect(),
            basis_t,
            mean: if desc.mean.is_empty() {
                vec![0.0; a_count]
            } else {
                desc.mean.iter().map(|&x| f64::from(x)).collect()
            },
            component_count: k_count,
            joint_attribute_start,
            joint_attributes,
            rest_world_inverse: rest_world.iter().map(DAffine3::inverse).collect(),
        })
    }

    /// Joint count J.
    pub fn joint_count(&self) -> usize {
        self.parents.len()
    }
    /// Attribute count A.
    pub fn attribute_count(&self) -> usize {
        self.attributes.len()
    }
    /// Skeleton PCA component count K.
    pub fn component_count(&self) -> usize {
        self.component_count
    }
    /// Parent of joint `j` (`None` for the root).
    pub fn parent(&self, j: usize) -> Option<usize> {
        usize::try_from(self.parents[j]).ok()
    }
    /// The attributes acting on joint `j`.
    pub fn attributes_of(&self, j: usize) -> &[usize] {
        &self.joint_attributes[self.joint_attribute_start[j]..self.joint_attribute_start[j + 1]]
    }
    /// The attribute table.
    pub fn attributes(&self) -> &[Attribute] {
        &self.attributes
    }
    /// Whether `j` is `ancestor` or lies below it.
    pub fn is_in_subtree(&self, j: usize, ancestor: usize) -> bool {
        let mut k = Some(j);
        while let Some(i) = k {
            if i == ancestor {
                return true;
            }
            k = self.parent(i);
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn desc<'a>(
        parents: &'a [i32],
        zeros: &'a [f32],
        kinds: &'a [u32],
        joints: &'a [u32],
    ) -> SkeletonDesc<'a> {
        SkeletonDesc {
            parents,
            rest_rotations: &zeros[..parents.len() * 3],
            rest_offsets: &zeros[..parents.len() * 3],
            attribute_kinds: kinds,
            attribute_joints: joints,
            attribute_directions: &zeros[..kinds.len() * 3],
            component_count: 0,
            basis: &[],
            mean: &[],
        }
    }

    #[test]
    fn rejects_bad_trees_kinds_and_lengths() {
        let z = [0.0f32; 30];
        assert!(Skeleton::new(&desc(&[-1, 0, 1], &z, &[0, 1], &[0, 2])).is_ok());
        for parents in [&[0, 0, 1][..], &[-1, 2, 0], &[-1, -1, 1], &[-1, 0, 2]] {
            let e = Skeleton::new(&desc(parents, &z, &[], &[])).unwrap_err();
            assert_eq!(e, KinematicsError::InvalidParents, "{parents:?}");
        }
        let e = Skeleton::new(&desc(&[-1, 0], &z, &[2], &[0])).unwrap_err();
        assert_eq!(e, KinematicsError::InvalidAttribute);
        let e = Skeleton::new(&desc(&[-1, 0], &z, &[0], &[2])).unwrap_err();
        assert_eq!(e, KinematicsError::InvalidAttribute);
        let mut d = desc(&[-1, 0], &z, &[0], &[1]);
        d.rest_offsets = &z[..5];
        assert_eq!(Skeleton::new(&d).unwrap_err(), KinematicsError::LengthMismatch);
        let mut bad = [0.0f32; 6];
        bad[4] = f32::INFINITY;
        let mut d = desc(&[-1, 0], &z, &[0], &[1]);
        d.rest_offsets = &bad;
        assert_eq!(Skeleton::new(&d).unwrap_err(), KinematicsError::NonFinite);
    }

    #[test]
    fn groups_attributes_by_joint() {
        let z = [0.0f32; 30];
        let s = Skeleton::new(&desc(&[-1, 0, 1], &z, &[0, 1, 1], &[2, 0, 2])).unwrap();
        assert_eq!(s.attributes_of(0), &[1]);
        assert_eq!(s.attributes_of(1), &[] as &[usize]);
        assert_eq!(s.attributes_of(2), &[0, 2]);
        assert!(s.is_in_subtree(2, 1) && s.is_in_subtree(1, 1) && !s.is_in_subtree(0, 1));
    }
}
