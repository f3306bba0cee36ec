//! A posable skeleton: the inputs a frame changes, forward kinematics exactly as supplement §C writes it,
//! and the outputs every later stage reads, all in buffers allocated once.
//!
//! L_a = [ 2^σ(a) R(θ_a) R(θ̄_a) | t̄_a + Σ_e ℓ_{b(e)}·d_e (+ τ at the root) ],  T_j = Π_{a∈K(j)} L_a,
//! G_j = T_j(θ̄, t̄, θ, σ, ℓ) · T_j(θ̄, t̄, 0, 0, 0)^-1, with R(θ) = Rx(θx)·Ry(θy)·Rz(θz); the sum runs
//! over the length entries e that name joint a, b(e) the bone length owning e (the paper's t̄ + ℓ·t_e is
//! the one-entry case).
//!
//! Limits: every pose angle and every attribute ℓ_a has a `[min, max]` (±∞ unless set). In
//! [`LimitMode::Clamp`] (the default) values outside are clamped, counted, and their derivatives are
//! zero; in [`LimitMode::Error`] the update fails with `OutOfRange` and changes nothing.

use crate::affine::{DAffine3, DMat3, DVec3};
pub use crate::buffers::RigBuffer;
use crate::error::KinematicsError;
use crate::skeleton::Skeleton;
use crate::trig::sin_cos;

/// Bound on transform entries: leaves room for G = T·T0^-1 to stay finite in `f32`.
const LARGEST: f64 = 1e30;

/// What to do with a pose angle or attribute outside its limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitMode {
    /// Clamp it into range and report it in the clamped count (code 0).
    Clamp,
    /// Reject the whole update with `OutOfRange` (code 1).
    Error,
}

/// A skeleton with its per-frame inputs, outputs and the state the Jacobians read.
#[derive(Debug, Clone)]
pub struct Rig {
    pub(crate) skeleton: Skeleton,
    limit_mode: LimitMode,
    rotations: Vec<f32>,
    translation: Vec<f32>,
    skeleton_coefficients: Vec<f32>,
    attribute_offsets: Vec<f32>,
    rotation_min: Vec<f32>,
    rotation_max: Vec<f32>,
    attribute_min: Vec<f32>,
    attribute_max: Vec<f32>,
    effective_rotations: Vec<f32>,
    attributes: Vec<f32>,
    world_transforms: Vec<f32>,
    skinning_transforms: Vec<f32>,
    joint_positions: Vec<f32>,
    pose_features: Vec<f32>,
    /// T_j in `f64`, for the Jacobians.
    pub(crate) world: Vec<DAffine3>,
    /// `(sin, cos)` of each effective angle, `[J][3]`.
    pub(crate) sin_cos: Vec<[(f64, f64); 3]>,
    /// First two columns of R(θ_j), for the pose features.
    rotation: Vec<[DVec3; 2]>,
    /// Whether each pose angle is inside its limits (a clamped one has zero derivative).
    pub(crate) rotation_active: Vec<bool>,
    /// Whether each attribute is inside its limits.
    pub(crate) attribute_active: Vec<bool>,
    clamped: usize,
    scratch_attributes: Vec<f64>,
    next: Pending,
}

impl Rig {
    /// A rig in the zero pose with zero attributes, unlimited, already updated (its outputs are the
    /// template skeleton).
    ///
    /// # Errors
    /// `NonFinite` when the template skeleton itself is too large for `f32` transforms.
    pub fn new(skeleton: Skeleton) -> Result<Rig, KinematicsError> {
        let (j, a, k) = (
            skeleton.joint_count(),
            skeleton.attribute_count(),
            skeleton.component_count(),
        );
        let mut rig = Rig {
            skeleton,
            limit_mode: LimitMode::Clamp,
            rotations: vec![0.0; j * 3],
            translation: vec![0.0; 3],
            skeleton_coefficients: vec![0.0; k],
            attribute_offsets: vec![0.0; a],
            rotation_min: vec![f32::NEG_INFINITY; j * 3],
            rotation_max: vec![f32::INFINITY; j * 3],
            attribute_min: vec![f32::NEG_INFINITY; a],
            attribute_max: vec![f32::INFINITY; a],
            effective_rotations: vec![0.0; j * 3],
            attributes: vec![0.0; a],
            world_transforms: vec![0.0; j * 16],
            skinning_transforms: vec![0.0; j * 16],
            joint_positions: vec![0.0; j * 3],
            pose_features: vec![0.0; j * 6],
            world: vec![DAffine3::IDENTITY; j],
            sin_cos: vec![[(0.0, 1.0); 3]; j],
            rotation: vec![[DVec3::X, DVec3::new(0.0, 1.0, 0.0)]; j],
            rotation_active: vec![true; j * 3],
            attribute_active: vec![true; a],
            clamped: 0,
            scratch_attributes: vec![0.0; a],
            next: Pending {
                rotations: vec![0.0; j * 3],
                world: vec![DAffine3::IDENTITY; j],
                sin_cos: vec![[(0.0, 1.0); 3]; j],
                rotation: vec![[DVec3::X, DVec3::new(0.0, 1.0, 0.0)]; j],
                scale: vec![1.0; j],
                rotation_active: vec![true; j * 3],
                attribute_active: vec![true; a],
            },
        };
        rig.update()?;
        Ok(rig)
    }

    /// The skeleton.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }
    /// The limit policy.
    pub fn limit_mode(&self) -> LimitMode {
        self.limit_mode
    }
    /// Sets the limit policy for later updates.
    pub fn set_limit_mode(&mut self, mode: LimitMode) {
        self.limit_mode = mode;
    }
    /// Values clamped by the last successful update.
    pub fn clamped_count(&self) -> usize {
        self.clamped
    }

    /// A buffer, to read or (inputs) write.
    pub fn buffer(&self, id: RigBuffer) -> &[f32] {
        use RigBuffer::*;
        match id {
            Rotations => &self.rotations,
            Translation => &self.translation,
            SkeletonCoefficients => &self.skeleton_coefficients,
            AttributeOffsets => &self.attribute_offsets,
            RotationMin => &self.rotation_min,
            RotationMax => &self.rotation_max,
            AttributeMin => &self.attribute_min,
            AttributeMax => &self.attribute_max,
            EffectiveRotations => &self.effective_rotations,
            Attributes => &self.attributes,
            WorldTransforms => &self.world_transforms,
            SkinningTransforms => &self.skinning_transforms,
            JointPositions => &self.joint_positions,
            PoseFeatures => &self.pose_features,
        }
    }

    /// A buffer, mutably. Writing an output is allowed but the next update overwrites it.
    pub fn buffer_mut(&mut self, id: RigBuffer) -> &mut [f32] {
        use RigBuffer::*;
        match id {
            Rotations => &mut self.rotations,
            Translation => &mut self.translation,
            SkeletonCoefficients => &mut self.skeleton_coefficients,
            AttributeOffsets => &mut self.attribute_offsets,
            RotationMin => &mut self.rotation_min,
            RotationMax => &mut self.rotation_max,
            AttributeMin => &mut self.attribute_min,
            AttributeMax => &mut self.attribute_max,
            EffectiveRotations => &mut self.effective_rotations,
            Attributes => &mut self.attributes,
            WorldTransforms => &mut self.world_transforms,
            SkinningTransforms => &mut self.skinning_transforms,
            JointPositions => &mut self.joint_positions,
            PoseFeatures => &mut self.pose_features,
        }
    }

    /// Validates the inputs, computes ℓ, applies the limits, runs forward kinematics and writes the
    /// skinning transforms and pose features. Returns how many values were clamped. Allocates nothing.
    ///
    /// # Errors
    /// `NonFinite` for NaN or ±∞ in an input (or NaN in a limit), or inputs so large the transforms
    /// overflow; `InvalidLimits` when a minimum exceeds its maximum; `OutOfRange` in
    /// [`LimitMode::Error`]. On error no output and no Jacobian state changes.
    pub fn update(&mut self) -> Result<usize, KinematicsError> {
        self.check_inputs()?;
        self.skeletal_attributes();
        let clamped = self.clamp_inputs()?;
        if !self.forward_kinematics() {
            return Err(KinematicsError::NonFinite);
        }
        self.commit(clamped);
        self.skinning_transforms();
        self.pose_features();
        Ok(clamped)
    }

    /// Finite inputs, limits without NaN and each minimum at most its maximum.
    fn check_inputs(&self) -> Result<(), KinematicsError> {
        let inputs = [
            &self.rotations,
            &self.translation,
            &self.skeleton_coefficients,
            &self.attribute_offsets,
        ];
        // Folds rather than short-circuiting `all`, so the checks vectorise.
        if !inputs
            .iter()
            .all(|s| s.iter().fold(true, |ok, x| ok & x.is_finite()))
        {
            return Err(KinematicsError::NonFinite);
        }
        check_limits(&self.rotation_min, &self.rotation_max)?;
        check_limits(&self.attribute_min, &self.attribute_max)
    }

    /// ℓ = mean + basis·β^k + δℓ into the scratch attributes, before the limits.
    fn skeletal_attributes(&mut self) {
        let sk = &self.skeleton;
        let a_count = sk.attribute_count();
        // One component at a time: the A sums are independent, where a dot product per attribute
        // would be a chain of dependent additions.
        for (a, out) in self.scratch_attributes.iter_mut().enumerate() {
            *out = sk.mean[a] + f64::from(self.attribute_offsets[a]);
        }
        for (n, &beta) in self.skeleton_coefficients.iter().enumerate() {
            if beta != 0.0 {
                let row = &sk.basis[n * a_count..(n + 1) * a_count];
                for (out, &k) in self.scratch_attributes.iter_mut().zip(row) {
                    *out += f64::from(beta) * k;
                }
            }
        }
    }

    /// Applies the limits to ℓ and θ (θ into `next`), recording which values stay active; returns how
    /// many were clamped. In [`LimitMode::Error`] any value outside fails before anything is clamped.
    fn clamp_inputs(&mut self) -> Result<usize, KinematicsError> {
        if self.limit_mode == LimitMode::Error {
            let attrs_ok = self.scratch_attributes.iter().enumerate().all(|(a, &l)| {
                l >= f64::from(self.attribute_min[a]) && l <= f64::from(self.attribute_max[a])
            });
            let pose_ok = self
                .rotations
                .iter()
                .enumerate()
                .all(|(i, &t)| t >= self.rotation_min[i] && t <= self.rotation_max[i]);
            if !(attrs_ok && pose_ok) {
                return Err(KinematicsError::OutOfRange);
            }
        }
        let mut clamped = 0;
        for (a, l) in self.scratch_attributes.iter_mut().enumerate() {
            let (lo, hi) = (f64::from(self.attribute_min[a]), f64::from(self.attribute_max[a]));
            let inside = *l >= lo && *l <= hi;
            *l = l.clamp(lo, hi);
            self.next.attribute_active[a] = inside;
            clamped += usize::from(!inside);
        }
        for (i, &t) in self.rotations.iter().enumerate() {
            let inside = t >= self.rotation_min[i] && t <= self.rotation_max[i];
            self.next.rotations[i] = t.clamp(self.rotation_min[i], self.rotation_max[i]);
            self.next.rotation_active[i] = inside;
            clamped += usize::from(!inside);
        }
        Ok(clamped)
    }

    /// FK into `next`; false when a transform is too large for `f32` (absurd scales or lengths).
    fn forward_kinematics(&mut self) -> bool {
        let sk = &self.skeleton;
        let next = &mut self.next;
        let tau = DVec3::from_slice(&self.translation);
        // Rotation entries are bounded by the cumulative scale, so it and the translations bound
        // every entry of T_j.
        let mut bounded = true;
        for j in 0..sk.joint_count() {
            let theta = &next.rotations[j * 3..j * 3 + 3];
            let sc = [0, 1, 2].map(|i| match theta[i] {
                // Most joints of a typical pose leave some axes at zero; skip their trigonometry.
                0.0 => (0.0, 1.0),
                t => sin_cos(f64::from(t)),
            });
            next.sin_cos[j] = sc;
            let rotation = DMat3::from_euler_sin_cos(sc[0], sc[1], sc[2]);
            let mut log_scale = 0.0;
            let mut offset = sk.rest_offsets[j];
            for &a in sk.scales_of(j) {
                log_scale += self.scratch_attributes[a];
            }
            for &e in sk.lengths_of(j) {
                let entry = &sk.length_entries[e];
                offset += entry.direction * self.scratch_attributes[entry.attribute];
            }
            let parent = sk.parent(j);
            if parent.is_none() {
                offset += tau;
            }
            next.rotation[j] = [rotation.x_axis, rotation.y_axis];
            let mut matrix3 = rotation.mul_mat3(&sk.rest_rotations[j]);
            let mut scale = 1.0;
            if log_scale != 0.0 {
                scale = log_scale.exp2();
                matrix3 = matrix3.mul_scalar(scale);
            }
            let local = DAffine3 {
                matrix3,
                translation: offset,
            };
            let (world, cumulative) = match parent {
                Some(p) => (next.world[p].mul_affine(&local), next.scale[p] * scale),
                None => (local, scale),
            };
            let t = world.translation;
            // Comparisons, not f64::max: NaN fails them, and they are cheap in wasm.
            bounded &=
                cumulative < LARGEST && t.x.abs() < LARGEST && t.y.abs() < LARGEST && t.z.abs() < LARGEST;
            next.scale[j] = cumulative;
            next.world[j] = world;
        }
        bounded
    }

    /// The update is valid: swaps the pending state in (the Jacobians read it) and writes ℓ, T_j and
    /// the joint positions.
    fn commit(&mut self, clamped: usize) {
        core::mem::swap(&mut self.world, &mut self.next.world);
        core::mem::swap(&mut self.sin_cos, &mut self.next.sin_cos);
        core::mem::swap(&mut self.rotation, &mut self.next.rotation);
        core::mem::swap(&mut self.rotation_active, &mut self.next.rotation_active);
        core::mem::swap(&mut self.attribute_active, &mut self.next.attribute_active);
        // Copied, not swapped: JavaScript holds a view on this output's address.
        self.effective_rotations.copy_from_slice(&self.next.rotations);
        self.clamped = clamped;
        for (out, &l) in self.attributes.iter_mut().zip(&self.scratch_attributes) {
            *out = l as f32;
        }
        for (j, world) in self.world.iter().enumerate() {
            world.write_cols_mat4(&mut self.world_transforms[j * 16..j * 16 + 16]);
            world
                .translation
                .write_to_slice(&mut self.joint_positions[j * 3..j * 3 + 3]);
        }
    }

    /// G_j = T_j · T_j(θ̄, t̄, 0, 0, 0)^-1, what LBS applies to the rest vertices.
    fn skinning_transforms(&mut self) {
        let rest_inverse = &self.skeleton.rest_world_inverse;
        for (j, world) in self.world.iter().enumerate() {
            world
                .mul_affine(&rest_inverse[j])
                .write_cols_mat4(&mut self.skinning_transforms[j * 16..j * 16 + 16]);
        }
    }

    /// R_6d(θ_j) − R_6d(0), the correctives' input: R(θ_j)'s first two columns minus the identity's.
    fn pose_features(&mut self) {
        for (j, [x_axis, y_axis]) in self.rotation.iter().enumerate() {
            let f = &mut self.pose_features[j * 6..j * 6 + 6];
            (*x_axis - DVec3::X).write_to_slice(&mut f[0..3]);
            (*y_axis - DVec3::new(0.0, 1.0, 0.0)).write_to_slice(&mut f[3..6]);
        }
    }
}

/// The state an update builds before it is known to be valid.
#[derive(Debug, Clone)]
struct Pending {
    rotations: Vec<f32>,
    world: Vec<DAffine3>,
    sin_cos: Vec<[(f64, f64); 3]>,
    rotation: Vec<[DVec3; 2]>,
    scale: Vec<f64>,
    rotation_active: Vec<bool>,
    attribute_active: Vec<bool>,
}

fn check_limits(min: &[f32], max: &[f32]) -> Result<(), KinematicsError> {
    let (mut finite, mut ordered) = (true, true);
    for (lo, hi) in min.iter().zip(max) {
        finite &= !(lo.is_nan() | hi.is_nan());
        ordered &= lo <= hi;
    }
    match (finite, ordered) {
        (false, _) => Err(KinematicsError::NonFinite),
        (true, false) => Err(KinematicsError::InvalidLimits),
        _ => Ok(()),
    }
}
