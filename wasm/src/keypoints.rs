//! Keypoints and their analytic Jacobians for fitting.
//!
//! A keypoint set is a sparse matrix over the points `[joints (J); vertices (V)]` (CSR: `indptr`
//! `[N+1]`, `indices`, `weights`), the same form the model file uses for its keypoint sets. Each
//! entry becomes *anchors*: a point rigidly attached to one joint's frame. A joint is one anchor at its
//! origin; a skinned vertex is one anchor per influence, at x̃ in that joint's rest frame
//! (T_j(0)^-1 x̃), weighted by its skin weight — so the LBS vertex is exactly Σ w·T_j·y.
//!
//! For an anchor q = T_j·y and an ancestor-or-self a of j (parent frame M_p, world axes ŵ):
//! * pose angle θ_ak: ∂q = ŵ_ak × (q − p_a), with ŵ_x = M_p e_x, ŵ_y = M_p Rx e_y, ŵ_z = M_p Rx Ry e_z,
//!   normalised (M_p is a rotation times a uniform scale);
//! * bone-length entry e on a (d_e): ∂q/∂ℓ += M_p d_e, summed over the length's entries on the chain;
//!   scale σ on a: ∂q = ln 2 · (q − p_a);
//! * root translation: ∂q = I;  PCA coefficient n: Σ_a ∂q/∂ℓ_a · K_{n,a}.
//!
//! Clamped angles and attributes get zero columns. Correctives and expressions are treated as constant
//! (the vertex's x̃ is whatever [`KeypointSet::set_rest_vertices`] last received).

use crate::affine::{DMat3, DVec3};
pub use crate::buffers::KeypointBuffer;
use crate::error::KinematicsError;
use crate::rig::Rig;
use crate::skin::MAX_INFLUENCES;

/// Skinning data of the vertices a keypoint set may name.
#[derive(Debug, Clone, Copy)]
pub struct VertexSkin<'a> {
    /// `[V,3]` rest vertices x̃ (template plus surface, expression and correctives).
    pub rest: &'a [f32],
    /// `[V,8]` joint per influence.
    pub joints: &'a [u8],
    /// `[V,8]` weight per influence.
    pub weights: &'a [f32],
}

const NO_VERTEX: u32 = u32::MAX;

/// Keypoints over one rig: definition, outputs `[N,3]` positions and `[N,3,P]` Jacobian.
#[derive(Debug, Clone)]
pub struct KeypointSet {
    joint_count: usize,
    vertex_count: usize,
    parameter_count: usize,
    pub(crate) anchor_start: Vec<usize>,
    pub(crate) anchor_joint: Vec<usize>,
    pub(crate) anchor_local: Vec<DVec3>,
    pub(crate) anchor_weight: Vec<f64>,
    anchor_vertex: Vec<u32>,
    /// `[N,3]` world positions.
    positions: Vec<f32>,
    /// `[N,3,P]` row-major: ∂(keypoint n, coordinate c)/∂(parameter p) at `(n·3 + c)·P + p`.
    jacobian: Vec<f32>,
    axes: Vec<[DVec3; 3]>,
    /// `[E]` world displacement per metre of every length entry, M_p d_e.
    entry_world: Vec<DVec3>,
}

/// Parameter count P = 3J + 3 + K + A, columns in that order: pose angles (joint-major, x y z), root
/// translation, skeleton PCA coefficients, attribute offsets.
pub fn parameter_count(rig: &Rig) -> usize {
    let sk = rig.skeleton();
    3 * sk.joint_count() + 3 + sk.component_count() + sk.attribute_count()
}

impl KeypointSet {
    /// Builds a set from its CSR rows; `skin` is needed only when an index names a vertex (≥ J).
    ///
    /// # Errors
    /// `LengthMismatch` for inconsistent CSR arrays or skin arrays, `IndexOutOfRange` for an index
    /// past `J + V`, `JointIndexOutOfRange` for a skin joint ≥ J, `NonFinite` for NaN weights.
    pub fn new(
        rig: &Rig,
        indptr: &[u32],
        indices: &[u32],
        weights: &[f32],
        skin: Option<VertexSkin>,
    ) -> Result<KeypointSet, KinematicsError> {
        let sk = rig.skeleton();
        let j_count = sk.joint_count();
        let n = indptr
            .len()
            .checked_sub(1)
            .ok_or(KinematicsError::LengthMismatch)?;
        let nnz = indices.len();
        let monotone = indptr.windows(2).all(|w| w[0] <= w[1]);
        if indptr[0] != 0 || indptr[n] as usize != nnz || weights.len() != nnz || !monotone {
            return Err(KinematicsError::LengthMismatch);
        }
        if !weights.iter().all(|w| w.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let vertex_count = match skin {
            Some(s) => {
                let v = s.rest.len() / 3;
                if s.rest.len() != v * 3
                    || s.joints.len() != v * MAX_INFLUENCES
                    || s.weights.len() != v * MAX_INFLUENCES
                {
                    return Err(KinematicsError::LengthMismatch);
                }
                if s.joints.iter().any(|&j| usize::from(j) >= j_count) {
                    return Err(KinematicsError::JointIndexOutOfRange);
                }
                v
            }
            None => 0,
        };
        let mut set = KeypointSet {
            joint_count: j_count,
            vertex_count,
            parameter_count: parameter_count(rig),
            anchor_start: Vec::with_capacity(n + 1),
            anchor_joint: Vec::new(),
            anchor_local: Vec::new(),
            anchor_weight: Vec::new(),
            anchor_vertex: Vec::new(),
            positions: vec![0.0; n * 3],
            jacobian: vec![0.0; n * 3 * parameter_count(rig)],
            axes: vec![[DVec3::ZERO; 3]; j_count],
            entry_world: vec![DVec3::ZERO; sk.length_entries().len()],
        };
        set.anchor_start.push(0);
        for row in 0..n {
            for e in indptr[row] as usize..indptr[row + 1] as usize {
                let (index, w) = (indices[e] as usize, f64::from(weights[e]));
                if index < j_count {
                    set.push_anchor(index, DVec3::ZERO, w, NO_VERTEX);
                    continue;
                }
                let (vertex, s) = match skin {
                    Some(s) if index - j_count < vertex_count => (index - j_count, s),
                    _ => return Err(KinematicsError::IndexOutOfRange),
                };
                for k in 0..MAX_INFLUENCES {
                    let wk = f64::from(s.weights[vertex * MAX_INFLUENCES + k]);
                    if wk != 0.0 {
                        let joint = usize::from(s.joints[vertex * MAX_INFLUENCES + k]);
                        set.push_anchor(joint, DVec3::ZERO, w * wk, vertex as u32);
                    }
                }
            }
            set.anchor_start.push(set.anchor_joint.len());
        }
        if let Some(s) = skin {
            set.set_rest_vertices(rig, s.rest)?;
        }
        Ok(set)
    }

    fn push_anchor(&mut self, joint: usize, local: DVec3, weight: f64, vertex: u32) {
        self.anchor_joint.push(joint);
        self.anchor_local.push(local);
        self.anchor_weight.push(weight);
        self.anchor_vertex.push(vertex);
    }

    /// Keypoint count N.
    pub fn keypoint_count(&self) -> usize {
        self.anchor_start.len() - 1
    }
    /// Parameter count P (columns of the Jacobian).
    pub fn parameter_count(&self) -> usize {
        self.parameter_count
    }
    /// `[N,3]` positions from the last evaluation.
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }
    /// `[N,3,P]` Jacobian from the last evaluation with `with_jacobian`.
    pub fn jacobian(&self) -> &[f32] {
        &self.jacobian
    }
    /// An output by its boundary id.
    pub fn buffer(&self, id: KeypointBuffer) -> &[f32] {
        match id {
            KeypointBuffer::Positions => &self.positions,
            KeypointBuffer::Jacobian => &self.jacobian,
        }
    }

    /// Re-attaches vertex anchors after the surface changed; `rest` is `[V,3]` with the V given at
    /// creation.
    ///
    /// # Errors
    /// `LengthMismatch` for another V, `NonFinite` for NaN coordinates of a named vertex.
    pub fn set_rest_vertices(&mut self, rig: &Rig, rest: &[f32]) -> Result<(), KinematicsError> {
        if rest.len() != self.vertex_count * 3 {
            return Err(KinematicsError::LengthMismatch);
        }
        let inv = &rig.skeleton().rest_world_inverse;
        for i in 0..self.anchor_joint.len() {
            let v = self.anchor_vertex[i];
            if v == NO_VERTEX {
                continue;
            }
            let x = DVec3::from_slice(&rest[v as usize * 3..]);
            if !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite()) {
                return Err(KinematicsError::NonFinite);
            }
            self.anchor_local[i] = inv[self.anchor_joint[i]].transform_point3(x);
        }
        Ok(())
    }

    /// Positions (and, with `with_jacobian`, the Jacobian) at the rig's last successful update.
    ///
    /// # Errors
    /// `LengthMismatch` when `rig` is not the rig's shape this set was built for.
    pub fn evaluate(&mut self, rig: &Rig, with_jacobian: bool) -> Result<(), KinematicsError> {
        if rig.skeleton().joint_count() != self.joint_count || parameter_count(rig) != self.parameter_count {
            return Err(KinematicsError::LengthMismatch);
        }
        if with_jacobian {
            self.jacobian.fill(0.0);
            self.prepare_axes(rig);
        }
        for n in 0..self.keypoint_count() {
            let mut position = DVec3::ZERO;
            for i in self.anchor_start[n]..self.anchor_start[n + 1] {
                let j = self.anchor_joint[i];
                let q = rig.world[j].transform_point3(self.anchor_local[i]);
                position += q * self.anchor_weight[i];
                if with_jacobian {
                    self.accumulate(rig, n, j, q, self.anchor_weight[i]);
                }
            }
            position.write_to_slice(&mut self.positions[n * 3..n * 3 + 3]);
        }
        Ok(())
    }

    /// World rotation axes of every joint and world displacement of every bone-length entry.
    fn prepare_axes(&mut self, rig: &Rig) {
        let sk = rig.skeleton();
        for j in 0..sk.joint_count() {
            let parent = sk.parent(j).map_or(DMat3::IDENTITY, |p| rig.world[p].matrix3);
            let [(sx, cx), (sy, cy), _] = rig.sin_cos[j];
            let local = [
                DVec3::X,
                DVec3::new(0.0, cx, sx),
                DVec3::new(sy, -sx * cy, cx * cy),
            ];
            self.axes[j] = local.map(|w| {
                let v = parent.mul_vec3(w);
                v * (1.0 / v.length())
            });
        }
        for (e, entry) in sk.length_entries().iter().enumerate() {
            let parent = sk
                .parent(entry.joint)
                .map_or(DMat3::IDENTITY, |p| rig.world[p].matrix3);
            self.entry_world[e] = parent.mul_vec3(entry.direction);
        }
    }

    /// Adds `weight ×` the derivatives of anchor point `q` (attached to joint `j`) to keypoint `n`'s rows.
    fn accumulate(&mut self, rig: &Rig, n: usize, j: usize, q: DVec3, weight: f64) {
        let sk = rig.skeleton();
        let p_count = self.parameter_count;
        let j_count = sk.joint_count();
        let k_count = sk.component_count();
        let (translation_col, coefficient_col) = (3 * j_count, 3 * j_count + 3);
        let attribute_col = coefficient_col + k_count;
        let rows = &mut self.jacobian[n * 3 * p_count..(n + 1) * 3 * p_count];
        let add = |rows: &mut [f32], col: usize, v: DVec3| {
            rows[col] += (v.x * weight) as f32;
            rows[p_count + col] += (v.y * weight) as f32;
            rows[2 * p_count + col] += (v.z * weight) as f32;
        };
        // An attribute's column and, through the PCA basis, the coefficients' columns.
        let add_attribute = |rows: &mut [f32], attr: usize, v: DVec3| {
            add(rows, attribute_col + attr, v);
            for (m, &b) in sk.basis_t[attr * k_count..(attr + 1) * k_count]
                .iter()
                .enumerate()
            {
                if b != 0.0 {
                    add(rows, coefficient_col + m, v * b);
                }
            }
        };
        for c in 0..3 {
            let mut e = DVec3::ZERO;
            match c {
                0 => e.x = 1.0,
                1 => e.y = 1.0,
                _ => e.z = 1.0,
            }
            add(rows, translation_col + c, e);
        }
        let mut a = Some(j);
        while let Some(ai) = a {
            let d = q - rig.world[ai].translation;
            for k in 0..3 {
                if rig.rotation_active[ai * 3 + k] {
                    add(rows, ai * 3 + k, self.axes[ai][k].cross(d));
                }
            }
            for &attr in sk.scales_of(ai) {
                if rig.attribute_active[attr] {
                    add_attribute(rows, attr, d * core::f64::consts::LN_2);
                }
            }
            for &e in sk.lengths_of(ai) {
                let attr = sk.length_entries[e].attribute;
                if rig.attribute_active[attr] {
                    add_attribute(rows, attr, self.entry_world[e]);
                }
            }
            a = sk.parent(ai);
        }
    }
}
