//! The buffer-id tables of the wasm boundary, one per handle, and the single source of every id:
//! `scripts/bufferIds.mjs` reads the `buffer_table!` invocations below and writes
//! `src/kinematics/bufferIds.ts`, and `tests/node/buffer_ids.test.ts` fails while that file is stale,
//! so TypeScript never numbers a buffer itself.
//!
//! Each handle's ids start at 0 and mean nothing to another handle's exports: rig id 12 is the joint
//! positions, mesh id 12 the rest vertices X̃, and the generated TypeScript gives each table its
//! own id type so that one cannot be passed for the other. Every entry's doc starts with its role, its
//! shape and its element type (`[J,4,4]` f32); the generator rejects a doc whose element type
//! disagrees with the declared one, and `tests` below check the declared one against the handle's
//! storage.
//!
//! Sizes: J joints, A skeletal attributes, K skeleton components; V vertices, S surface and E
//! expression components over Ve vertices, F quads, nnz stencil entries; G corrective groups with H
//! hidden and C output units, Σn_g neighbour entries, ΣV_g vertex entries; N keypoints, P parameters.

/// Element type of a boundary buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    /// `f32`
    F32,
    /// `u32`
    U32,
    /// `u8`
    U8,
}

/// A buffer of any element type, for the boundary.
pub enum BufferMut<'a> {
    /// `f32` elements.
    F32(&'a mut [f32]),
    /// `u32` elements.
    U32(&'a mut [u32]),
    /// `u8` elements.
    U8(&'a mut [u8]),
}

impl BufferMut<'_> {
    /// The element type.
    pub fn element(&self) -> Element {
        match self {
            BufferMut::F32(_) => Element::F32,
            BufferMut::U32(_) => Element::U32,
            BufferMut::U8(_) => Element::U8,
        }
    }

    /// `(address, element count)`, for JavaScript to view.
    pub fn raw_parts(self) -> (*mut u8, usize) {
        match self {
            BufferMut::F32(s) => (s.as_mut_ptr().cast(), s.len()),
            BufferMut::U32(s) => (s.as_mut_ptr().cast(), s.len()),
            BufferMut::U8(s) => (s.as_mut_ptr(), s.len()),
        }
    }
}

/// One table: a `#[repr(u32)]` enum whose discriminants are the boundary ids, with its decoder and
/// each entry's element type. `scripts/bufferIds.mjs` parses this form, one entry per
/// `Variant(Element) = id,` line under its `///` doc.
macro_rules! buffer_table {
    (
        $(#[doc = $doc:literal])*
        $name:ident {
            $( $(#[doc = $entry_doc:literal])* $variant:ident($element:ident) = $code:literal, )*
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[repr(u32)]
        pub enum $name {
            $( $(#[doc = $entry_doc])* $variant = $code, )*
        }

        impl $name {
            /// Every entry, in id order.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            /// Decodes a boundary id; `None` for an id this table does not have.
            pub fn from_code(code: u32) -> Option<$name> {
                match code {
                    $( $code => Some($name::$variant), )*
                    _ => None,
                }
            }

            /// The boundary id.
            pub fn code(self) -> u32 {
                self as u32
            }

            /// The element type.
            pub fn element(self) -> Element {
                match self {
                    $( $name::$variant => Element::$element, )*
                }
            }
        }
    };
}

buffer_table! {
    /// The rig's buffers (`atlas_rig_buffer`): inputs a frame writes, limits, and the outputs of
    /// `Rig::update`.
    RigBuffer {
        /// Input `[J,3]` f32: Euler angles θ per joint, XYZ (R = Rx·Ry·Rz), radians.
        Rotations(F32) = 0,
        /// Input `[3]` f32: root translation τ, metres.
        Translation(F32) = 1,
        /// Input `[K]` f32: skeleton PCA coefficients β^k.
        SkeletonCoefficients(F32) = 2,
        /// Input `[A]` f32: direct attribute offsets δℓ.
        AttributeOffsets(F32) = 3,
        /// Input `[J,3]` f32: lower pose limits, radians (−∞ unless set).
        RotationMin(F32) = 4,
        /// Input `[J,3]` f32: upper pose limits, radians (+∞ unless set).
        RotationMax(F32) = 5,
        /// Input `[A]` f32: lower attribute limits (−∞ unless set).
        AttributeMin(F32) = 6,
        /// Input `[A]` f32: upper attribute limits (+∞ unless set).
        AttributeMax(F32) = 7,
        /// Output `[J,3]` f32: the angles used, after clamping.
        EffectiveRotations(F32) = 8,
        /// Output `[A]` f32: ℓ = mean + basis·β^k + δℓ, after clamping.
        Attributes(F32) = 9,
        /// Output `[J,4,4]` f32 column-major: world transforms T_j.
        WorldTransforms(F32) = 10,
        /// Output `[J,4,4]` f32 column-major: skinning transforms G_j = T_j·T_j(0)^-1.
        SkinningTransforms(F32) = 11,
        /// Output `[J,3]` f32: joint world positions, metres.
        JointPositions(F32) = 12,
        /// Output `[J,6]` f32: pose features R_6d(θ_j) − R_6d(0), R(θ_j)'s first two columns minus
        /// the identity's.
        PoseFeatures(F32) = 13,
    }
}

buffer_table! {
    /// One level of detail's buffers (`atlas_mesh_buffer`): data filled once, per-frame inputs and
    /// the outputs of `Mesh::evaluate`. Its pose correctives have their own table,
    /// [`CorrectiveBuffer`] (`atlas_mesh_correctives_buffer`).
    MeshBuffer {
        /// Data `[V,3]` f32: template X̄ (base level; empty on a finer one).
        Template(F32) = 0,
        /// Data `[S,V,3]` f32 component-major: surface basis.
        SurfaceBasis(F32) = 1,
        /// Data `[E,Ve,3]` f32: expression basis over the expression vertices.
        ExpressionBasis(F32) = 2,
        /// Data `[Ve]` u32: vertex index of each expression vertex.
        ExpressionIndices(U32) = 3,
        /// Data `[V,8]` u8: joint per influence.
        SkinJoints(U8) = 4,
        /// Data `[V,8]` f32: weight per influence.
        SkinWeights(F32) = 5,
        /// Data `[F,4]` u32: quad corners, counter-clockwise seen from outside (a triangle is
        /// (a, b, c, c)).
        Faces(U32) = 6,
        /// Data `[V+1]` u32: stencil row offsets (finer level; empty on the base one).
        StencilRowOffsets(U32) = 7,
        /// Data `[nnz]` u32: coarse vertex of each stencil entry.
        StencilCols(U32) = 8,
        /// Data `[nnz]` f32: weight of each stencil entry.
        StencilWeights(F32) = 9,
        /// Input `[S]` f32: surface coefficients β^s.
        SurfaceCoefficients(F32) = 10,
        /// Input `[E]` f32: expression coefficients β^f.
        ExpressionCoefficients(F32) = 11,
        /// Output `[V,3]` f32: X̃, before skinning.
        RestVertices(F32) = 12,
        /// Output `[V,3]` f32: posed vertices X, metres.
        Positions(F32) = 13,
        /// Output `[V,3]` f32: unit normals of X (+Y where no face has area).
        Normals(F32) = 14,
    }
}

buffer_table! {
    /// A pose-corrective set's buffers (`atlas_correctives_buffer` on a standalone set,
    /// `atlas_mesh_correctives_buffer` on a mesh's); the layout is in the `correctives` module.
    CorrectiveBuffer {
        /// Data `[G+1]` u32: start of each group's neighbour joints.
        GroupJointStart(U32) = 0,
        /// Data `[Σn_g]` u32: the neighbour joints of every group.
        GroupJoints(U32) = 1,
        /// Data `[H·6·Σn_g]` f32: group g's `[H,6·n_g]` row-major W1 block at `H·6·group_joint_start[g]`.
        W1(F32) = 2,
        /// Data `[G,H]` f32: hidden biases b1.
        B1(F32) = 3,
        /// Data `[G,C,H]` f32: output weights W2.
        W2(F32) = 4,
        /// Data `[G,C]` f32: output biases b2.
        B2(F32) = 5,
        /// Data `[G+1]` u32: start of each group's vertices.
        GroupVertexStart(U32) = 6,
        /// Data `[ΣV_g]` u32: the vertices each group moves.
        GroupVertices(U32) = 7,
        /// Data `[ΣV_g,3,C]` f32: row (v, axis) of P_j, mask φ(A_j) applied.
        P(F32) = 8,
        /// Output `[G,C]` f32: each group's MLP output h_g after `atlas_correctives_evaluate_mlp`.
        Outputs(F32) = 9,
    }
}

buffer_table! {
    /// A keypoint set's outputs (`atlas_keypoints_output`), written by `KeypointSet::evaluate`.
    KeypointBuffer {
        /// Output `[N,3]` f32: keypoint world positions, metres.
        Positions(F32) = 0,
        /// Output `[N,3,P]` f32 row-major: ∂(keypoint n, axis c)/∂(parameter p) at `(n·3 + c)·P + p`.
        Jacobian(F32) = 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::correctives::{Activation, CorrectiveSizes, Correctives};
    use crate::mesh::{Mesh, MeshSizes};

    macro_rules! assert_dense {
        ($table:ident) => {
            for (i, &b) in $table::ALL.iter().enumerate() {
                assert_eq!(b.code(), i as u32, "{b:?}");
                assert_eq!($table::from_code(i as u32), Some(b));
            }
            assert_eq!($table::from_code($table::ALL.len() as u32), None);
        };
    }

    #[test]
    fn every_table_numbers_its_entries_densely_from_zero() {
        assert_dense!(RigBuffer);
        assert_dense!(MeshBuffer);
        assert_dense!(CorrectiveBuffer);
        assert_dense!(KeypointBuffer);
    }

    #[test]
    fn declared_element_types_match_the_storage() {
        // The rig's and the keypoints' buffers are `&[f32]` by type.
        assert!(RigBuffer::ALL.iter().all(|b| b.element() == Element::F32));
        assert!(KeypointBuffer::ALL.iter().all(|b| b.element() == Element::F32));
        let sizes = MeshSizes {
            vertex_count: 4,
            surface_count: 1,
            expression_count: 1,
            expression_vertex_count: 1,
            face_count: 1,
            stencil_entry_count: 0,
        };
        let mut mesh = Mesh::new(sizes);
        for &b in MeshBuffer::ALL {
            assert_eq!(mesh.buffer_mut(b).element(), b.element(), "{b:?}");
        }
        let sizes = CorrectiveSizes {
            group_count: 1,
            neighbour_count: 1,
            hidden_width: 1,
            output_width: 1,
            vertex_entry_count: 1,
        };
        let mut set = Correctives::new(sizes, Activation::Relu);
        for &b in CorrectiveBuffer::ALL {
            assert_eq!(set.buffer_mut(b).element(), b.element(), "{b:?}");
        }
    }
}
