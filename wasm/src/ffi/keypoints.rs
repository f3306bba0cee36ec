//! The keypoint-set handle: keypoints on a rig and their analytic Jacobian.

use super::{elements, free_handle, handle, into_handle, offsets, slice, status};
use crate::buffers::KeypointBuffer;
use crate::keypoints::{KeypointSet, VertexSkin};
use crate::rig::Rig;
use crate::skin::MAX_INFLUENCES;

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
        let indptr = slice(indptr, offsets(keypoint_count)?)?;
        let nnz = indptr[keypoint_count] as usize;
        let skin = match vertex_count {
            0 => None,
            v => Some(VertexSkin {
                rest: slice(rest, elements(&[v, 3])?)?,
                joints: slice(skin_joints, elements(&[v, MAX_INFLUENCES])?)?,
                weights: slice(skin_weights, elements(&[v, MAX_INFLUENCES])?)?,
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
        handle(set)?.set_rest_vertices(handle(rig)?, slice(rest, elements(&[vertex_count, 3])?)?)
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

/// Address of keypoint output `which` (`buffers::KeypointBuffer`: 0 `[N,3]` positions, 1 `[N,3,P]`
/// Jacobian, f32), or null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_output(set: *mut KeypointSet, which: u32) -> *const f32 {
    match (set.as_ref(), KeypointBuffer::from_code(which)) {
        (Some(s), Some(b)) => s.buffer(b).as_ptr(),
        _ => core::ptr::null(),
    }
}

/// Element count of keypoint output `which`, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_keypoints_output_len(set: *mut KeypointSet, which: u32) -> usize {
    match (set.as_ref(), KeypointBuffer::from_code(which)) {
        (Some(s), Some(b)) => s.buffer(b).len(),
        _ => 0,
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
