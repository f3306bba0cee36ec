//! The standalone corrective-set handle: the MLP stage of the pose correctives, for the GPU path,
//! which applies the sparse P_j in WGSL.

use super::{free_handle, handle, into_handle, status};
use crate::buffers::CorrectiveBuffer;
use crate::correctives::{Activation, CorrectiveSizes, Correctives};
use crate::error::KinematicsError;
use crate::rig::Rig;

/// Zero-filled correctives of the given sizes; `activation` 0 ReLU, 1 tanh, else `InvalidArgument`.
pub(super) fn zeroed(
    group_count: usize,
    neighbour_count: usize,
    hidden_width: usize,
    output_width: usize,
    vertex_entry_count: usize,
    activation: u32,
) -> Result<Correctives, KinematicsError> {
    let activation = Activation::from_code(activation).ok_or(KinematicsError::InvalidArgument)?;
    let sizes = CorrectiveSizes {
        group_count,
        neighbour_count,
        hidden_width,
        output_width,
        vertex_entry_count,
    };
    Ok(Correctives::new(sizes, activation))
}

/// `(address, element count)` of corrective buffer `id`; null and 0 for an unknown id or no set.
pub(super) fn buffer_parts(set: Option<&mut Correctives>, id: u32) -> (*mut u8, usize) {
    match (set, CorrectiveBuffer::from_code(id)) {
        (Some(c), Some(b)) => c.buffer_mut(b).raw_parts(),
        _ => (core::ptr::null_mut(), 0),
    }
}

/// A standalone corrective set (`correctives` module for the layout; `activation` 0 ReLU, 1 tanh)
/// whose MLP stage the GPU path runs here and whose sparse stage it runs in WGSL; its buffers are
/// `buffers::CorrectiveBuffer` ids 0–9.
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
    let made = zeroed(
        group_count,
        neighbour_count,
        hidden_width,
        output_width,
        vertex_entry_count,
        activation,
    );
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

/// Address of corrective buffer `id` (`buffers::CorrectiveBuffer`, 0–9; element type per id), or
/// null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_buffer(set: *mut Correctives, id: u32) -> *mut u8 {
    buffer_parts(set.as_mut(), id).0
}

/// Element count of corrective buffer `id`, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_buffer_len(set: *mut Correctives, id: u32) -> usize {
    buffer_parts(set.as_mut(), id).1
}

/// Every group's MLP output h_g at the rig's last update into buffer `Outputs` (id 9,
/// `Correctives::evaluate_mlp`).
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_correctives_evaluate_mlp(set: *mut Correctives, rig: *mut Rig) -> i32 {
    status((|| handle(set)?.evaluate_mlp(handle(rig)?))())
}
