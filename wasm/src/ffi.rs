//! The `extern "C"` boundary, the crate's only exports. Each export turns pointers into slices
//! (checking for null) and calls the safe core; every function returns 0 on success or a
//! `KinematicsError::code()`, and constructors write that status through their last argument.
//! Handles (`*mut Rig`, `*mut Mesh`, `*mut KeypointSet`) own their buffers: JavaScript asks for a
//! buffer's address once, keeps a typed-array view on it, and every per-frame call allocates nothing.
//!
//! # Safety
//! Every handle must come from its `*_new` and not have been freed; every pointer must address at least
//! as many elements as its documented shape.

use crate::correctives::{Activation, CorrectiveSizes, Correctives};
use crate::error::KinematicsError;
use crate::ffi_support::{
    correctives_buffer, free_handle, handle, into_handle, mesh_buffer, slice, slice_mut, status,
};
use crate::keypoints::{KeypointSet, VertexSkin};
use crate::mesh::{Mesh, MeshSizes, Stages};
use crate::rig::{LimitMode, Rig, RigBuffer};
use crate::skeleton::{Skeleton, SkeletonDesc};
use crate::skin;
use std::alloc::{alloc_zeroed, dealloc, Layout};

/// Alignment of every buffer handed to JavaScript: enough for `f32`, `u32` and 128-bit SIMD loads.
const ALIGN: usize = 16;

/// Bumped whenever an export's signature or meaning changes; the TS wrapper checks it.
pub const ABI_VERSION: u32 = 3;

/// The ABI version this module implements.
#[no_mangle]
pub extern "C" fn atlas_abi_version() -> u32 {
    ABI_VERSION
}

/// Allocates `bytes` zeroed bytes aligned to 16; returns null on failure or for 0 bytes.
#[no_mangle]
pub extern "C" fn atlas_alloc(bytes: usize) -> *mut u8 {
    match Layout::from_size_align(bytes, ALIGN) {
        // SAFETY: the layout has a non-zero size.
        Ok(layout) if bytes > 0 => unsafe { alloc_zeroed(layout) },
        _ => core::ptr::null_mut(),
    }
}

/// Frees a buffer from `atlas_alloc` with the same `bytes`.
///
/// # Safety
/// `ptr` must come from `atlas_alloc(bytes)` and not have been freed.
#[no_mangle]
pub unsafe extern "C" fn atlas_free(ptr: *mut u8, bytes: usize) {
    if ptr.is_null() || bytes == 0 {
        return;
    }
    if let Ok(layout) = Layout::from_size_align(bytes, ALIGN) {
        dealloc(ptr, layout);
    }
}

/// Linear blend skinning of `vertex_count` points with 8 influences each; see `skin::skin_positions`
/// for the layouts (`rest`/`out` `[V,3]` f32, `joints` `[V,8]` u8, `weights` `[V,8]` f32,
/// `transforms` `[J,4,4]` f32 column-major).
///
/// # Safety
/// Each pointer must address at least as many elements as its shape says, and `out` must not
/// overlap the inputs.
#[no_mangle]
pub unsafe extern "C" fn atlas_skin_positions(
    rest: *const f32,
    joints: *const u8,
    weights: *const f32,
    vertex_count: usize,
    transforms: *const f32,
    joint_count: usize,
    out: *mut f32,
) -> i32 {
    let n = skin::MAX_INFLUENCES;
    status((|| {
        skin::skin_positions(
            slice(rest, vertex_count * 3)?,
            slice(joints, vertex_count * n)?,
            slice(weights, vertex_count * n)?,
            slice(transforms, joint_count * 16)?,
            slice_mut(out, vertex_count * 3)?,
        )
    })())
}

/// Creates a rig from a skeleton description (layouts in `skeleton::SkeletonDesc`): `parents` `[J]`
/// i32, `rest_rotations` and `rest_offsets` `[J,3]` f32, `kinds` and `attribute_joints` `[A]` u32,
/// `length_start` `[A+1]` u32, `length_joints` `[E]` u32, `length_directions` `[E,3]` f32, `basis`
/// `[K,A]` f32, `mean` `[A]` f32 or null for zero. The inputs are copied; the rig starts in the zero
/// pose, unlimited, in clamp mode.
///
/// # Safety
/// See the module docs; `status` may be null.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_new(
    joint_count: usize,
    parents: *const i32,
    rest_rotations: *const f32,
    rest_offsets: *const f32,
    attribute_count: usize,
    kinds: *const u32,
    attribute_joints: *const u32,
    length_start: *const u32,
    length_entry_count: usize,
    length_joints: *const u32,
    length_directions: *const f32,
    component_count: usize,
    basis: *const f32,
    mean: *const f32,
    status: *mut i32,
) -> *mut Rig {
    let (j, a, e, k) = (joint_count, attribute_count, length_entry_count, component_count);
    let built = (|| {
        let desc = SkeletonDesc {
            parents: slice(parents, j)?,
            rest_rotations: slice(rest_rotations, j * 3)?,
            rest_offsets: slice(rest_offsets, j * 3)?,
            attribute_kinds: slice(kinds, a)?,
            attribute_joints: slice(attribute_joints, a)?,
            length_start: slice(length_start, a + 1)?,
            length_joints: slice(length_joints, e)?,
            length_directions: slice(length_directions, e * 3)?,
            component_count: k,
            basis: slice(basis, k * a)?,
            mean: if mean.is_null() { &[] } else { slice(mean, a)? },
        };
        Rig::new(Skeleton::new(&desc)?)
    })();
    into_handle(built, status)
}

/// Frees a rig.
///
/// # Safety
/// See the module docs; null is ignored.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_free(rig: *mut Rig) {
    free_handle(rig);
}

/// Address of rig buffer `id` (`rig::RigBuffer` codes: inputs 0–7, outputs 8–13), or null for an
/// unknown id. Valid until the rig is freed.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_buffer(rig: *mut Rig, id: u32) -> *mut f32 {
    match (rig.as_mut(), RigBuffer::from_code(id)) {
        (Some(r), Some(b)) => r.buffer_mut(b).as_mut_ptr(),
        _ => core::ptr::null_mut(),
    }
}

/// Element count of rig buffer `id` (0 for an unknown id).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_buffer_len(rig: *mut Rig, id: u32) -> usize {
    match (rig.as_mut(), RigBuffer::from_code(id)) {
        (Some(r), Some(b)) => r.buffer(b).len(),
        _ => 0,
    }
}

/// Sets the limit policy: 0 clamp (default), 1 error.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_set_limit_mode(rig: *mut Rig, mode: u32) -> i32 {
    status((|| {
        let mode = match mode {
            0 => LimitMode::Clamp,
            1 => LimitMode::Error,
            _ => return Err(KinematicsError::InvalidArgument),
        };
        handle(rig)?.set_limit_mode(mode);
        Ok(())
    })())
}

/// Forward kinematics at the rig's inputs (see `Rig::update`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_update(rig: *mut Rig) -> i32 {
    status((|| handle(rig)?.update().map(|_| ()))())
}

/// Values the last successful update clamped.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_rig_clamped_count(rig: *mut Rig) -> usize {
    rig.as_ref().map_or(0, Rig::clamped_count)
}

/// Creates a keypoint set on `rig` from CSR rows over `[joints; vertices]` (`indptr` `[N+1]`,
/// `indices` and `weights` `[nnz]`, nnz = indptr[N]). `rest` `[V,3]`, `skin_joints` `[V,8]` u8 and
/// `skin_weights` `[V,8]` may be null when no index names a vertex (V = 0).
///
/// # Safety
/// See the module docs; `status` may be null.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_new(
    rig: *mut Rig,
    keypoint_count: usize,
    indptr: *const u32,
    indices: *const u32,
    weights: *const f32,
    vertex_count: usize,
    rest: *const f32,
    skin_joints: *const u8,
    skin_weights: *const f32,
    status: *mut i32,
) -> *mut KeypointSet {
    let built = (|| {
        let rig = handle(rig)?;
        let indptr = slice(indptr, keypoint_count + 1)?;
        let nnz = indptr[keypoint_count] as usize;
        let skin = match vertex_count {
            0 => None,
            v => Some(VertexSkin {
                rest: slice(rest, v * 3)?,
                joints: slice(skin_joints, v * skin::MAX_INFLUENCES)?,
                weights: slice(skin_weights, v * skin::MAX_INFLUENCES)?,
            }),
        };
        KeypointSet::new(rig, indptr, slice(indices, nnz)?, slice(weights, nnz)?, skin)
    })();
    into_handle(built, status)
}

/// Frees a keypoint set.
///
/// # Safety
/// See the module docs; null is ignored.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_free(set: *mut KeypointSet) {
    free_handle(set);
}

/// Re-attaches the set's vertex keypoints to new rest vertices `[V,3]`.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_set_rest_vertices(
    set: *mut KeypointSet,
    rig: *mut Rig,
    rest: *const f32,
    vertex_count: usize,
) -> i32 {
    status((|| {
        handle(set)?.set_rest_vertices(handle(rig)?, slice(rest, vertex_count * 3)?)
    })())
}

/// Keypoint positions and, when `with_jacobian` is non-zero, the `[N,3,P]` Jacobian at the rig's last
/// update.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_evaluate(
    set: *mut KeypointSet,
    rig: *mut Rig,
    with_jacobian: u32,
) -> i32 {
    status((|| handle(set)?.evaluate(handle(rig)?, with_jacobian != 0))())
}

/// `[N,3]` positions, `[N,3,P]` Jacobian (`which` 0 or 1), or null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_output(set: *mut KeypointSet, which: u32) -> *const f32 {
    match (set.as_ref(), which) {
        (Some(s), 0) => s.positions().as_ptr(),
        (Some(s), 1) => s.jacobian().as_ptr(),
        _ => core::ptr::null(),
    }
}

/// Keypoint count N (`which` 0) or parameter count P (`which` 1).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_size(set: *mut KeypointSet, which: u32) -> usize {
    match (set.as_ref(), which) {
        (Some(s), 0) => s.keypoint_count(),
        (Some(s), 1) => s.parameter_count(),
        _ => 0,
    }
}

/// Creates a zero-filled mesh (one level of detail); fill its buffers, then `atlas_mesh_validate`.
/// `stencil_entry_count` > 0 makes a finer level whose X̃ is its stencil times the level below's.
///
/// # Safety
/// `status` may be null.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_new(
    vertex_count: usize,
    shape_count: usize,
    expression_count: usize,
    expression_vertex_count: usize,
    face_count: usize,
    stencil_entry_count: usize,
    status: *mut i32,
) -> *mut Mesh {
    let sizes = MeshSizes {
        vertex_count,
        shape_count,
        expression_count,
        expression_vertex_count,
        face_count,
        stencil_entry_count,
    };
    into_handle(Ok(Mesh::new(sizes)), status)
}

/// Frees a mesh.
///
/// # Safety
/// See the module docs; null is ignored.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_free(mesh: *mut Mesh) {
    free_handle(mesh);
}

/// Gives the mesh pose correctives of the given sizes (zero-filled; `correctives` module for the
/// layout); `activation` 0 ReLU, 1 tanh. Their buffers take ids 12–20.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_add_correctives(
    mesh: *mut Mesh,
    group_count: usize,
    neighbour_count: usize,
    hidden_width: usize,
    output_width: usize,
    vertex_entry_count: usize,
    activation: u32,
) -> i32 {
    status((|| {
        let activation = Activation::from_code(activation).ok_or(KinematicsError::InvalidArgument)?;
        let sizes = CorrectiveSizes {
            group_count,
            neighbour_count,
            hidden_width,
            output_width,
            vertex_entry_count,
        };
        handle(mesh)?.correctives = Some(Correctives::new(sizes, activation));
        Ok(())
    })())
}

/// A standalone corrective set (`correctives` module for the layout; `activation` 0 ReLU, 1 tanh)
/// whose MLP stage the GPU path runs here and whose sparse stage it runs in WGSL; buffers ids 12–21.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_new(
    group_count: usize,
    neighbour_count: usize,
    hidden_width: usize,
    output_width: usize,
    vertex_entry_count: usize,
    activation: u32,
    status: *mut i32,
) -> *mut Correctives {
    let made = Activation::from_code(activation)
        .ok_or(KinematicsError::InvalidArgument)
        .map(|activation| {
            let sizes = CorrectiveSizes {
                group_count,
                neighbour_count,
                hidden_width,
                output_width,
                vertex_entry_count,
            };
            Correctives::new(sizes, activation)
        });
    into_handle(made, status)
}

/// Frees a corrective set; null is ignored.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_free(set: *mut Correctives) {
    free_handle(set);
}

/// Address of corrective buffer `id` (12–21, `correctives::CorrectiveBuffer`), or null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_buffer(set: *mut Correctives, id: u32) -> *mut u8 {
    correctives_buffer(set, id).0
}

/// Element count of corrective buffer `id`, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_buffer_len(set: *mut Correctives, id: u32) -> usize {
    correctives_buffer(set, id).1
}

/// Every group's MLP output h_g at the rig's last update into buffer 21 (`Correctives::evaluate_mlp`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_evaluate_mlp(set: *mut Correctives, rig: *mut Rig) -> i32 {
    status((|| handle(set)?.evaluate_mlp(handle(rig)?))())
}

/// Address of mesh buffer `id` (element type per id in `mesh::MeshBuffer`), or null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_buffer(mesh: *mut Mesh, id: u32) -> *mut u8 {
    mesh_buffer(mesh, id).0
}

/// Element count of mesh buffer `id`, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_buffer_len(mesh: *mut Mesh, id: u32) -> usize {
    mesh_buffer(mesh, id).1
}

/// Checks a filled mesh (finite data, indices in range).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_validate(mesh: *mut Mesh) -> i32 {
    status((|| handle(mesh)?.validate())())
}

/// Evaluates the mesh at the rig's last update (`Mesh::evaluate`). `source` is the level below for a
/// finer level, else null; `flags` bit 0: skin, bit 1: normals too, bit 2: keep X̃ (`Stages::keep_rest`).
///
/// # Safety
/// See the module docs; `source` must not be `mesh`.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_evaluate(
    mesh: *mut Mesh,
    rig: *mut Rig,
    source: *mut Mesh,
    flags: u32,
) -> i32 {
    let stages = Stages {
        skin: flags & 1 != 0,
        normals: flags & 3 == 3,
        keep_rest: flags & 4 != 0,
    };
    status((|| {
        if core::ptr::eq(mesh, source) {
            return Err(KinematicsError::InvalidArgument);
        }
        handle(mesh)?.evaluate(handle(rig)?, source.as_ref(), stages)
    })())
}

/// The benchmark's synthetic rig (`bench::rig`); only in the `synthetic` build.
#[cfg(feature = "synthetic")]
#[no_mangle]
pub extern "C" fn atlas_synthetic_rig(seed: u32) -> *mut Rig {
    Box::into_raw(Box::new(crate::bench::rig(u64::from(seed))))
}

/// The benchmark's synthetic levels base ..= `level` on `rig` (`bench::levels`), written as handles
/// to `out` (`[level + 1]`); returns how many. Only in the `synthetic` build.
///
/// # Safety
/// See the module docs.
#[cfg(feature = "synthetic")]
#[no_mangle]
pub unsafe extern "C" fn atlas_synthetic_levels(
    rig: *mut Rig,
    level: usize,
    seed: u32,
    out: *mut *mut Mesh,
) -> usize {
    let (Some(r), Ok(out)) = (rig.as_ref(), slice_mut(out, level + 1)) else {
        return 0;
    };
    let levels = crate::bench::levels(r, level.min(crate::bench::LEVELS.len() - 1), u64::from(seed));
    for (slot, m) in out.iter_mut().zip(levels) {
        *slot = Box::into_raw(Box::new(m));
    }
    level + 1
}
