//! The CPU reference evaluator of one level of detail (paper eq. 1–2), stage for stage as the GPU's
//! `BodyEvaluator` chains them:
//!
//!   base level:   X̃ = X̄ + Σ β^s_n S_n + Σ β^f_n F_n + B^p(θ)
//!   finer levels: X̃_l = stencil_l × X̃_{l−1}   (Catmull–Clark is linear in the control points)
//!   every level:  X = LBS(X̃, G(θ, ℓ)) with 8 influences, then area-weighted quad normals.
//!
//! It is the truth the GPU path is tested against and the fallback renderer. All arrays live in the
//! mesh and are filled once (the model loader writes straight into them); an evaluation allocates
//! nothing.

use crate::blend::{add_sparse_blend, apply_stencil, blend_surface};
pub use crate::buffers::{BufferMut, MeshBuffer};
use crate::correctives::Correctives;
use crate::error::KinematicsError;
use crate::normals::vertex_normals;
use crate::rig::{Rig, RigBuffer};
use crate::skin::{skin_padded, PaddedTransforms, MAX_INFLUENCES, MAX_JOINTS};

/// Sizes of one level of detail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshSizes {
    /// V
    pub vertex_count: usize,
    /// S, surface components.
    pub surface_count: usize,
    /// E, expression components.
    pub expression_count: usize,
    /// Ve, vertices the expression basis covers.
    pub expression_vertex_count: usize,
    /// F, quads (a triangle is the quad (a, b, c, c)).
    pub face_count: usize,
    /// Entries of the subdivision stencil; 0 for the base level, which blends instead.
    pub stencil_entry_count: usize,
}

/// Which stages an evaluation runs: X̃ unless kept, then as asked skinning and normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stages {
    /// Skin X̃ into X (off for a level only used as the source of a finer one).
    pub skin: bool,
    /// Compute X's normals (needs `skin`).
    pub normals: bool,
    /// Keep X̃ as the last evaluation left it: after an edit of the skeleton or the translation only,
    /// which X̃ does not read (blend shapes, correctives and subdivision are skipped).
    pub keep_rest: bool,
}

impl Stages {
    /// Skinning and normals: what a drawn level needs.
    pub const ALL: Stages = Stages {
        skin: true,
        normals: true,
        keep_rest: false,
    };
    /// Skinning only.
    pub const SKIN: Stages = Stages {
        skin: true,
        normals: false,
        keep_rest: false,
    };
    /// X̃ only.
    pub const REST: Stages = Stages {
        skin: false,
        normals: false,
        keep_rest: false,
    };
}

/// One level of detail with its data, inputs and outputs.
pub struct Mesh {
    sizes: MeshSizes,
    template: Vec<f32>,
    surface_basis: Vec<f32>,
    expression_basis: Vec<f32>,
    expression_indices: Vec<u32>,
    skin_joints: Vec<u8>,
    skin_weights: Vec<f32>,
    faces: Vec<u32>,
    stencil_row_offsets: Vec<u32>,
    stencil_cols: Vec<u32>,
    stencil_weights: Vec<f32>,
    surface: Vec<f32>,
    expression: Vec<f32>,
    rest: Vec<f32>,
    positions: Vec<f32>,
    normals: Vec<f32>,
    expression_delta: Vec<f32>,
    transforms: PaddedTransforms,
    /// Pose correctives B^p, when the model has them.
    pub correctives: Option<Correctives>,
}

impl Mesh {
    /// A zero-filled mesh of `sizes`; fill its data buffers, then [`Mesh::validate`].
    pub fn new(sizes: MeshSizes) -> Mesh {
        let MeshSizes {
            vertex_count: v,
            surface_count: s,
            expression_count: e,
            expression_vertex_count: ve,
            face_count: f,
            stencil_entry_count: nnz,
        } = sizes;
        let base = nnz == 0;
        Mesh {
            sizes,
            template: vec![0.0; if base { v * 3 } else { 0 }],
            surface_basis: vec![0.0; s * v * 3],
            expression_basis: vec![0.0; e * ve * 3],
            expression_indices: vec![0; ve],
            skin_joints: vec![0; v * MAX_INFLUENCES],
            skin_weights: vec![0.0; v * MAX_INFLUENCES],
            faces: vec![0; f * 4],
            stencil_row_offsets: vec![0; if base { 0 } else { v + 1 }],
            stencil_cols: vec![0; nnz],
            stencil_weights: vec![0.0; nnz],
            surface: vec![0.0; s],
            expression: vec![0.0; e],
            rest: vec![0.0; v * 3],
            positions: vec![0.0; v * 3],
            normals: vec![0.0; v * 3],
            expression_delta: vec![0.0; ve * 3],
            transforms: PaddedTransforms::new(),
            correctives: None,
        }
    }

    /// The sizes.
    pub fn sizes(&self) -> MeshSizes {
        self.sizes
    }

    /// A buffer, to fill (data, inputs) or read (outputs).
    pub fn buffer_mut(&mut self, id: MeshBuffer) -> BufferMut<'_> {
        use MeshBuffer::*;
        match id {
            Template => BufferMut::F32(&mut self.template),
            SurfaceBasis => BufferMut::F32(&mut self.surface_basis),
            ExpressionBasis => BufferMut::F32(&mut self.expression_basis),
            ExpressionIndices => BufferMut::U32(&mut self.expression_indices),
            SkinJoints => BufferMut::U8(&mut self.skin_joints),
            SkinWeights => BufferMut::F32(&mut self.skin_weights),
            Faces => BufferMut::U32(&mut self.faces),
            SurfaceCoefficients => BufferMut::F32(&mut self.surface),
            ExpressionCoefficients => BufferMut::F32(&mut self.expression),
            RestVertices => BufferMut::F32(&mut self.rest),
            Positions => BufferMut::F32(&mut self.positions),
            Normals => BufferMut::F32(&mut self.normals),
            StencilRowOffsets => BufferMut::U32(&mut self.stencil_row_offsets),
            StencilCols => BufferMut::U32(&mut self.stencil_cols),
            StencilWeights => BufferMut::F32(&mut self.stencil_weights),
        }
    }

    /// Input `[S]` surface coefficients.
    pub fn surface_mut(&mut self) -> &mut [f32] {
        &mut self.surface
    }
    /// Input `[E]` expression coefficients.
    pub fn expression_mut(&mut self) -> &mut [f32] {
        &mut self.expression
    }
    /// `[V,3]` X̃ of the last evaluation.
    pub fn rest_vertices(&self) -> &[f32] {
        &self.rest
    }
    /// `[V,3]` posed vertices of the last evaluation.
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }
    /// `[V,3]` normals of the last evaluation with normals on.
    pub fn normals(&self) -> &[f32] {
        &self.normals
    }
    /// `[V,8]` skin joints and weights.
    pub fn skin(&self) -> (&[u8], &[f32]) {
        (&self.skin_joints, &self.skin_weights)
    }

    /// Checks the data once after loading: every float finite, every index in range.
    ///
    /// # Errors
    /// `NonFinite`, `IndexOutOfRange`.
    pub fn validate(&self) -> Result<(), KinematicsError> {
        let floats = [
            &self.template,
            &self.surface_basis,
            &self.expression_basis,
            &self.skin_weights,
            &self.stencil_weights,
        ];
        for s in floats {
            if !s.iter().all(|x| x.is_finite()) {
                return Err(KinematicsError::NonFinite);
            }
        }
        self.check_indices()
    }

    /// Indices are checked on every evaluation too (cheaply, as a max), so that data rewritten after
    /// loading can give a wrong mesh but never an out-of-bounds access.
    fn check_indices(&self) -> Result<(), KinematicsError> {
        let v = self.sizes.vertex_count as u32;
        let max = |s: &[u32]| s.iter().copied().fold(0u32, u32::max);
        let in_range = |s: &[u32]| s.is_empty() || max(s) < v;
        if !in_range(&self.faces) || !in_range(&self.expression_indices) {
            return Err(KinematicsError::IndexOutOfRange);
        }
        let rows = &self.stencil_row_offsets;
        let nnz = self.stencil_cols.len();
        let table_ok = rows.is_empty()
            || (rows[0] == 0
                && rows[rows.len() - 1] as usize == nnz
                && rows.windows(2).all(|w| w[0] <= w[1]));
        if !table_ok {
            return Err(KinematicsError::LengthMismatch);
        }
        Ok(())
    }

    /// Evaluates X̃ (unless `stages` keeps it) and, as `stages` asks, X and its normals, at the rig's last update. A finer level
    /// reads X̃ of `source`, the level below it, as that level's last evaluation left it.
    ///
    /// # Errors
    /// `TooManyJoints` for a rig of more than 256 joints, `NonFinite` for NaN or ±∞ coefficients,
    /// `JointIndexOutOfRange` for a skin joint ≥ J, `IndexOutOfRange` for a face, expression or stencil
    /// index out of range, `InvalidArgument` for a finer level without `source` (or a base level with
    /// one), or the correctives' errors. On error no output changes.
    pub fn evaluate(
        &mut self,
        rig: &Rig,
        source: Option<&Mesh>,
        stages: Stages,
    ) -> Result<(), KinematicsError> {
        let j_count = rig.skeleton().joint_count();
        if j_count > MAX_JOINTS {
            return Err(KinematicsError::TooManyJoints);
        }
        if !self.surface.iter().chain(&self.expression).all(|x| x.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let max_joint = self.skin_joints.iter().copied().fold(0u8, u8::max);
        if !self.skin_joints.is_empty() && usize::from(max_joint) >= j_count {
            return Err(KinematicsError::JointIndexOutOfRange);
        }
        self.check_indices()?;
        let subdivided = self.sizes.stencil_entry_count > 0;
        match source {
            Some(src) if subdivided => {
                let max_col = self.stencil_cols.iter().copied().fold(0u32, u32::max);
                if max_col as usize >= src.sizes.vertex_count {
                    return Err(KinematicsError::IndexOutOfRange);
                }
            }
            None if !subdivided => {}
            _ => return Err(KinematicsError::InvalidArgument),
        }
        if let Some(c) = &self.correctives {
            c.check(rig, self.sizes.vertex_count)?;
        }
        match source {
            _ if stages.keep_rest => {}
            Some(src) => apply_stencil(
                &self.stencil_row_offsets,
                &self.stencil_cols,
                &self.stencil_weights,
                &src.rest,
                &mut self.rest,
            ),
            None => {
                blend_surface(&mut self.rest, &self.template, &self.surface_basis, &self.surface);
                add_sparse_blend(
                    &mut self.rest,
                    &self.expression_indices,
                    &self.expression_basis,
                    &self.expression,
                    &mut self.expression_delta,
                );
                if let Some(c) = &mut self.correctives {
                    c.apply(rig, &mut self.rest);
                }
            }
        }
        if stages.skin {
            self.transforms
                .copy_from(rig.buffer(RigBuffer::SkinningTransforms));
            skin_padded(
                &self.rest,
                &self.skin_joints,
                &self.skin_weights,
                &self.transforms,
                &mut self.positions,
            );
            if stages.normals {
                vertex_normals(&self.positions, &self.faces, &mut self.normals);
            }
        }
        Ok(())
    }
}
