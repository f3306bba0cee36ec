//! The template skeleton and its skeletal attributes (paper §3.2, supplement §B–C), validated once.
//!
//! A skeleton of J joints lists the root first and every parent before its children. Joint `a` has a
//! rest rotation θ̄_a (XYZ Euler, radians) and a rest offset t̄_a (metres, in the parent's frame; the
//! root's in world space). Each of the A attributes is either a *scale* σ, which multiplies its
//! joint's local space (and so the subtree and the skin it drives) by 2^σ, or a *bone length* ℓ,
//! which moves one or more joints through its *length entries*: entry e moves joint j_e's rest offset
//! by ℓ·d_e, d_e fixed and given in j_e's parent frame (t̄_j ← t̄_j + Σ_e ℓ_a d_e). A length spread
//! over a segment with a twist joint has two entries, one per bone, whose shares sum to 1 (format
//! version 2, docs/kinematics.md). Several attributes may act on one joint; their effects add.
//! ℓ = mean + Σ_n β^k_n K_n + δℓ.

use crate::affine::{DAffine3, DMat3, DVec3};
use crate::error::KinematicsError;

/// What a skeletal attribute changes. The numeric values cross the wasm boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttributeKind {
    /// log2 scale of the joint's local space (code 0).
    Scale,
    /// Metres, moving its entries' joints' rest offsets by ℓ·d_e (code 1).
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
    /// The joint it names: the joint a scale scales; a length's segment end joint (for the UI; the
    /// joints a length moves are its entries').
    pub joint: usize,
}

/// One entry of a bone length: the joint whose rest offset it moves, and by how much per metre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthEntry {
    /// The bone-length attribute it belongs to.
    pub attribute: usize,
    /// The joint whose rest offset t̄ it moves (never the root).
    pub joint: usize,
    /// d_e: displacement per metre of the attribute, in the joint's parent frame.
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
    /// `[A]` joint each attribute names (a scale's joint; a length's segment end joint).
    pub attribute_joints: &'a [u32],
    /// `[A+1]` CSR starts of the length entries: attribute a owns entries
    /// `length_start[a]..length_start[a + 1]`; 0 first, non-decreasing, E last; scales own none.
    pub length_start: &'a [u32],
    /// `[E]` joint each length entry moves (0 < joint < J).
    pub length_joints: &'a [u32],
    /// `[E,3]` d_e per entry: displacement per metre of its attribute, in the joint's parent frame.
    pub length_directions: &'a [f32],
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
    /// `[E]` every length entry, in attribute order (attribute a's are `length_start[a]..[a + 1]`).
    pub(crate) length_entries: Vec<LengthEntry>,
    /// `[A+1]` the CSR starts of `length_entries`.
    pub(crate) length_start: Vec<usize>,
    /// `[K,A]`: the PCA basis, row n = K_n.
    pub(crate) basis: Vec<f64>,
    /// `[A,K]`: the basis transposed, so one attribute's K coefficients are contiguous.
    pub(crate) basis_t: Vec<f64>,
    pub(crate) mean: Vec<f64>,
    pub(crate) component_count: usize,
    /// CSR of the scale attributes on each joint: `joint_scales[joint_scale_start[j]..[j + 1]]`.
    pub(crate) joint_scale_start: Vec<usize>,
    pub(crate) joint_scales: Vec<usize>,
    /// CSR of the length entries moving each joint: `joint_lengths[joint_length_start[j]..[j + 1]]`
    /// holds indices into `length_entries`.
    pub(crate) joint_length_start: Vec<usize>,
    pub(crate) joint_lengths: Vec<usize>,
    /// T_j(θ̄, t̄, 0, 0, 0)^-1: world to joint j's rest frame.
    pub(crate) rest_world_inverse: Vec<DAffine3>,
}

fn all_finite(s: &[f32]) -> bool {
    s.iter().all(|x| x.is_finite())
}

/// CSR of `items` grouped by `key(item)` over `0..groups`: `(start [groups+1], indices)`, each
/// group's indices in ascending order.
fn group_by(count: usize, groups: usize, key: impl Fn(usize) -> usize) -> (Vec<usize>, Vec<usize>) {
    let mut start = vec![0usize; groups + 1];
    for i in 0..count {
        start[key(i) + 1] += 1;
    }
    for g in 0..groups {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; count];
    for i in 0..count {
        members[fill[key(i)]] = i;
        fill[key(i)] += 1;
    }
    (start, members)
}

impl Skeleton {
    /// Validates `desc` and precomputes the rest pose.
    ///
    /// # Errors
    /// `LengthMismatch` when an array's length disagrees with J, A, E or K, or `length_start` is not a
    /// CSR table (0 first, non-decreasing, E last); `NonFinite` for NaN or infinity; `InvalidParents`
    /// unless joint 0 is the only root and parents precede children; `InvalidAttribute` for an unknown
    /// kind, an attribute joint ≥ J, a length entry's joint outside 1..J, a scale with length entries
    /// or a length without any.
    pub fn new(desc: &SkeletonDesc) -> Result<Skeleton, KinematicsError> {
        let j_count = desc.parents.len();
        let a_count = desc.attribute_kinds.len();
        let e_count = desc.length_joints.len();
        let k_count = desc.component_count;
        if j_count == 0
            || desc.rest_rotations.len() != j_count * 3
            || desc.rest_offsets.len() != j_count * 3
            || desc.attribute_joints.len() != a_count
            || desc.length_start.len() != a_count + 1
            || desc.length_directions.len() != e_count * 3
            || desc.basis.len() != k_count * a_count
            || !(desc.mean.is_empty() || desc.mean.len() == a_count)
        {
            return Err(KinematicsError::LengthMismatch);
        }
        let csr_ok = desc.length_start[0] == 0
            && desc.length_start[a_count] as usize == e_count
            && desc.length_start.windows(2).all(|w| w[0] <= w[1]);
        if !csr_ok {
            return Err(KinematicsError::LengthMismatch);
        }
        for s in [
            desc.rest_rotations,
            desc.rest_offsets,
            desc.length_directions,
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
        let mut length_entries = Vec::with_capacity(e_count);
        for a in 0..a_count {
            let kind =
                AttributeKind::from_code(desc.attribute_kinds[a]).ok_or(KinematicsError::InvalidAttribute)?;
            let joint = desc.attribute_joints[a] as usize;
            let entries = desc.length_start[a] as usize..desc.length_start[a + 1] as usize;
            // A scale that also moved joints, or a length that moved none, is a corrupt table.
            if joint >= j_count || (kind == AttributeKind::Scale) != entries.is_empty() {
                return Err(KinematicsError::InvalidAttribute);
            }
            for e in entries {
                let entry_joint = desc.length_joints[e] as usize;
                // The root's offset is in world space, not a parent's frame: no entry may move it.
                if entry_joint == 0 || entry_joint >= j_count {
                    return Err(KinematicsError::InvalidAttribute);
                }
                length_entries.push(LengthEntry {
                    attribute: a,
                    joint: entry_joint,
                    direction: DVec3::from_slice(&desc.length_directions[e * 3..]),
                });
            }
            attributes.push(Attribute { kind, joint });
        }
        let scales: Vec<usize> = (0..a_count)
            .filter(|&a| attributes[a].kind == AttributeKind::Scale)
            .collect();
        let (joint_scale_start, scale_members) =
            group_by(scales.len(), j_count, |i| attributes[scales[i]].joint);
        let joint_scales = scale_members.iter().map(|&i| scales[i]).collect();
        let (joint_length_start, joint_lengths) = group_by(e_count, j_count, |e| length_entries[e].joint);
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
            length_entries,
            length_start: desc.length_start.iter().map(|&x| x as usize).collect(),
            basis: desc.basis.iter().map(|&x| f64::from(x)).collect(),
            basis_t,
            mean: if desc.mean.is_empty() {
                vec![0.0; a_count]
            } else {
                desc.mean.iter().map(|&x| f64::from(x)).collect()
            },
            component_count: k_count,
            joint_scale_start,
            joint_scales,
            joint_length_start,
            joint_lengths,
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
    /// The scale attributes scaling joint `j` (attribute indices, ascending).
    pub fn scales_of(&self, j: usize) -> &[usize] {
        &self.joint_scales[self.joint_scale_start[j]..self.joint_scale_start[j + 1]]
    }
    /// The length entries moving joint `j` (indices into [`Skeleton::length_entries`], ascending).
    pub fn lengths_of(&self, j: usize) -> &[usize] {
        &self.joint_lengths[self.joint_length_start[j]..self.joint_length_start[j + 1]]
    }
    /// The attribute table.
    pub fn attributes(&self) -> &[Attribute] {
        &self.attributes
    }
    /// Every length entry, in attribute order.
    pub fn length_entries(&self) -> &[LengthEntry] {
        &self.length_entries
    }
    /// The length entries of attribute `a` (none for a scale).
    pub fn entries_of(&self, a: usize) -> &[LengthEntry] {
        &self.length_entries[self.length_start[a]..self.length_start[a + 1]]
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
