//! The rig handle: a skeleton with its inputs and the outputs of forward kinematics.

use super::{elements, free_handle, handle, into_handle, offsets, slice, status};
use crate::buffers::RigBuffer;
use crate::error::KinematicsError;
use crate::rig::{LimitMode, Rig};
use crate::skeleton::{Skeleton, SkeletonDesc};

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
            rest_rotations: slice(rest_rotations, elements(&[j, 3])?)?,
            rest_offsets: slice(rest_offsets, elements(&[j, 3])?)?,
            attribute_kinds: slice(kinds, a)?,
            attribute_joints: slice(attribute_joints, a)?,
            length_start: slice(length_start, offsets(a)?)?,
            length_joints: slice(length_joints, e)?,
            length_directions: slice(length_directions, elements(&[e, 3])?)?,
            component_count: k,
            basis: slice(basis, elements(&[k, a])?)?,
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

/// Address of rig buffer `id` (`buffers::RigBuffer`: inputs 0–7, outputs 8–13, all f32), or null for
/// an unknown id. Valid until the rig is freed.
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
    match (rig.as_ref(), RigBuffer::from_code(id)) {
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
