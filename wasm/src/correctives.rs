//! Sparse non-linear pose correctives B^p (paper §3.3): for each group g (one per joint j),
//! h_g = W2_g · act(W1_g · x_g + b1_g) + b2_g with x_g the pose features R_6d(θ_a) − R_6d(0) of the
//! joints a ∈ n(j), then B^p_g = φ(A_j) ⊙ (P_j h_g) added to the vertices the group touches. The mask
//! φ(A_j) is folded into P when the model is built, so P here holds only the vertices it keeps.
//!
//! Layout (G groups, hidden width H, output width C shared by all groups):
//! * `group_joint_start` `[G+1]` u32 and `group_joints` `[Σ n_g]` u32: the neighbour joints of each group;
//! * `w1` `[Σ H·6·n_g]` f32, group g's `[H, 6·n_g]` row-major block at `H·6·group_joint_start[g]`;
//!   its input is the neighbours' `[n_g,6]` features in `group_joints` order;
//! * `b1` `[G,H]`, `w2` `[G,C,H]`, `b2` `[G,C]` f32;
//! * `group_vertex_start` `[G+1]` u32 and `group_vertices` `[Σ V_g]` u32: the vertices each group moves;
//! * `p` `[Σ V_g, 3, C]` f32: row (v, axis) of P_j, mask applied.

use crate::buffers::BufferMut;
pub use crate::buffers::CorrectiveBuffer;
use crate::error::KinematicsError;
use crate::rig::{Rig, RigBuffer};

/// The hidden layer's activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activation {
    /// max(0, x) (code 0).
    Relu,
    /// tanh x (code 1).
    Tanh,
}

impl Activation {
    /// Decodes the boundary's code.
    pub fn from_code(code: u32) -> Option<Activation> {
        match code {
            0 => Some(Activation::Relu),
            1 => Some(Activation::Tanh),
            _ => None,
        }
    }
}

/// Sizes of a corrective set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CorrectiveSizes {
    /// G
    pub group_count: usize,
    /// Σ n_g, neighbour entries over all groups.
    pub neighbour_count: usize,
    /// H
    pub hidden_width: usize,
    /// C
    pub output_width: usize,
    /// Σ V_g, vertex entries over all groups.
    pub vertex_entry_count: usize,
}

/// Corrective weights plus scratch for one evaluation.
#[derive(Debug, Clone)]
pub struct Correctives {
    sizes: CorrectiveSizes,
    activation: Activation,
    pub(crate) group_joint_start: Vec<u32>,
    pub(crate) group_joints: Vec<u32>,
    pub(crate) w1: Vec<f32>,
    pub(crate) b1: Vec<f32>,
    pub(crate) w2: Vec<f32>,
    pub(crate) b2: Vec<f32>,
    pub(crate) group_vertex_start: Vec<u32>,
    pub(crate) group_vertices: Vec<u32>,
    pub(crate) p: Vec<f32>,
    /// Scratch for one group's features, sized for the largest possible group (all entries).
    input: Vec<f32>,
    hidden: Vec<f32>,
    output: Vec<f32>,
    /// `[G,C]` every group's h_g, for a caller that applies P itself (the GPU).
    outputs: Vec<f32>,
}

impl Correctives {
    /// Zero-filled correctives of `sizes`.
    pub fn new(sizes: CorrectiveSizes, activation: Activation) -> Correctives {
        let CorrectiveSizes {
            group_count: g,
            neighbour_count: n,
            hidden_width: h,
            output_width: c,
            vertex_entry_count: v,
        } = sizes;
        Correctives {
            sizes,
            activation,
            group_joint_start: vec![0; g + 1],
            group_joints: vec![0; n],
            w1: vec![0.0; h * 6 * n],
            b1: vec![0.0; g * h],
            w2: vec![0.0; g * c * h],
            b2: vec![0.0; g * c],
            group_vertex_start: vec![0; g + 1],
            group_vertices: vec![0; v],
            p: vec![0.0; v * 3 * c],
            input: vec![0.0; 6 * n],
            hidden: vec![0.0; h],
            output: vec![0.0; c],
            outputs: vec![0.0; g * c],
        }
    }

    /// The sizes.
    pub fn sizes(&self) -> CorrectiveSizes {
        self.sizes
    }

    /// A buffer, to fill (data) or read (outputs).
    pub fn buffer_mut(&mut self, id: CorrectiveBuffer) -> BufferMut<'_> {
        use CorrectiveBuffer::*;
        match id {
            GroupJointStart => BufferMut::U32(&mut self.group_joint_start),
            GroupJoints => BufferMut::U32(&mut self.group_joints),
            W1 => BufferMut::F32(&mut self.w1),
            B1 => BufferMut::F32(&mut self.b1),
            W2 => BufferMut::F32(&mut self.w2),
            B2 => BufferMut::F32(&mut self.b2),
            GroupVertexStart => BufferMut::U32(&mut self.group_vertex_start),
            GroupVertices => BufferMut::U32(&mut self.group_vertices),
            P => BufferMut::F32(&mut self.p),
            Outputs => BufferMut::F32(&mut self.outputs),
        }
    }

    /// Checks the tables against a rig and a vertex count (every evaluation, so rewritten data can
    /// never index out of bounds).
    ///
    /// # Errors
    /// `LengthMismatch` for start tables that are not monotone from 0 to their totals,
    /// `IndexOutOfRange` for a joint ≥ J or a vertex ≥ V.
    pub fn check(&self, rig: &Rig, vertex_count: usize) -> Result<(), KinematicsError> {
        let table_ok = |start: &[u32], total: usize| {
            start[0] == 0
                && start[start.len() - 1] as usize == total
                && start.windows(2).all(|w| w[0] <= w[1])
        };
        if !table_ok(&self.group_joint_start, self.group_joints.len())
            || !table_ok(&self.group_vertex_start, self.group_vertices.len())
        {
            return Err(KinematicsError::LengthMismatch);
        }
        let j_count = rig.skeleton().joint_count();
        if self.group_joints.iter().any(|&j| j as usize >= j_count)
            || self.group_vertices.iter().any(|&v| v as usize >= vertex_count)
        {
            return Err(KinematicsError::IndexOutOfRange);
        }
        Ok(())
    }

    /// Adds B^p(θ) at the rig's last update to `rest` (`[V,3]`). Call [`Correctives::check`] first.
    pub fn apply(&mut self, rig: &Rig, rest: &mut [f32]) {
        let c = self.sizes.output_width;
        for g in 0..self.sizes.group_count {
            self.group_output(rig, g);
            let (v0, v1) = (
                self.group_vertex_start[g] as usize,
                self.group_vertex_start[g + 1] as usize,
            );
            for e in v0..v1 {
                let v = self.group_vertices[e] as usize;
                for axis in 0..3 {
                    let row = &self.p[(e * 3 + axis) * c..(e * 3 + axis + 1) * c];
                    rest[v * 3 + axis] += dot(row, &self.output);
                }
            }
        }
    }

    /// The MLP stage alone: every group's h_g at the rig's last update into the `[G,C]` outputs, for
    /// a caller that applies the sparse P itself (the GPU pass).
    ///
    /// # Errors
    /// As [`Correctives::check`] for the joint tables (vertex indices are the caller's to check).
    pub fn evaluate_mlp(&mut self, rig: &Rig) -> Result<(), KinematicsError> {
        self.check(rig, usize::MAX)?;
        let c = self.sizes.output_width;
        for g in 0..self.sizes.group_count {
            self.group_output(rig, g);
            self.outputs[g * c..(g + 1) * c].copy_from_slice(&self.output);
        }
        Ok(())
    }

    /// h_g = W2_g · act(W1_g · x_g + b1_g) + b2_g into `self.output`.
    fn group_output(&mut self, rig: &Rig, g: usize) {
        let features = rig.buffer(RigBuffer::PoseFeatures);
        let (h, c) = (self.sizes.hidden_width, self.sizes.output_width);
        let (j0, j1) = (
            self.group_joint_start[g] as usize,
            self.group_joint_start[g + 1] as usize,
        );
        let inputs = 6 * (j1 - j0);
        for (k, &joint) in self.group_joints[j0..j1].iter().enumerate() {
            let j = joint as usize;
            self.input[k * 6..k * 6 + 6].copy_from_slice(&features[j * 6..j * 6 + 6]);
        }
        let w1 = &self.w1[h * 6 * j0..h * 6 * j1];
        for (r, out) in self.hidden.iter_mut().enumerate() {
            let row = &w1[r * inputs..(r + 1) * inputs];
            let z = self.b1[g * h + r] + dot(row, &self.input[..inputs]);
            *out = match self.activation {
                Activation::Relu => z.max(0.0),
                Activation::Tanh => z.tanh(),
            };
        }
        for (r, out) in self.output.iter_mut().enumerate() {
            let row = &self.w2[(g * c + r) * h..(g * c + r + 1) * h];
            *out = self.b2[g * c + r] + dot(row, &self.hidden);
        }
    }
}

fn dot(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
