//! The `extern "C"` boundary, the crate's only exports, one submodule per handle. Each export turns
//! pointers into slices of their documented shapes (checking for null and for sizes that overflow)
//! and calls the safe core; every function returns 0 on success or a `KinematicsError::code()`, and
//! constructors write that status through their last argument. Handles (`*mut Rig`, `*mut Mesh`,
//! `*mut Correctives`, `*mut KeypointSet`) own their buffers: JavaScript asks for a buffer's address
//! once, by the handle's own id table (`buffers`), keeps a typed-array view on it, and every per-frame
//! call allocates nothing.
//!
//! # Safety
//! Every handle must come from its `*_new` and not have been freed; every pointer must address at least
//! as many elements as its documented shape.

mod correctives;
mod keypoints;
mod mesh;
mod rig;
mod skin;
#[cfg(feature = "synthetic")]
mod synthetic;

use crate::error::KinematicsError;
use std::alloc::{alloc_zeroed, dealloc, Layout};

/// Alignment of every buffer handed to JavaScript: enough for `f32`, `u32` and 128-bit SIMD loads.
const ALIGN: usize = 16;

/// Bumped whenever an export's signature or meaning changes; the TS wrapper checks it.
pub const ABI_VERSION: u32 = 4;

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

/// Element count of a shape, `LengthMismatch` where the product overflows (JavaScript passes any
/// `u32`, and a wrapped count would make a slice shorter than the data).
fn elements(dims: &[usize]) -> Result<usize, KinematicsError> {
    dims.iter()
        .try_fold(1usize, |n, &d| n.checked_mul(d))
        .ok_or(KinematicsError::LengthMismatch)
}

/// Length of a CSR offset table over `rows` rows, `[rows+1]`.
fn offsets(rows: usize) -> Result<usize, KinematicsError> {
    rows.checked_add(1).ok_or(KinematicsError::LengthMismatch)
}

/// A slice of `len` elements at `ptr`; empty for 0 whatever `ptr` is.
unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Result<&'a [T], KinematicsError> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    if len > isize::MAX as usize / core::mem::size_of::<T>() {
        return Err(KinematicsError::LengthMismatch);
    }
    Ok(core::slice::from_raw_parts(ptr, len))
}

/// As [`slice`], mutably.
unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Result<&'a mut [T], KinematicsError> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    if len > isize::MAX as usize / core::mem::size_of::<T>() {
        return Err(KinematicsError::LengthMismatch);
    }
    Ok(core::slice::from_raw_parts_mut(ptr, len))
}

/// 0 or the error's code.
fn status(r: Result<(), KinematicsError>) -> i32 {
    match r {
        Ok(()) => 0,
        Err(e) => e.code(),
    }
}

/// Boxes `r`'s value into a handle, or returns null; writes the status unless `status` is null.
unsafe fn into_handle<T>(r: Result<T, KinematicsError>, status: *mut i32) -> *mut T {
    let (handle, code) = match r {
        Ok(v) => (Box::into_raw(Box::new(v)), 0),
        Err(e) => (core::ptr::null_mut(), e.code()),
    };
    if !status.is_null() {
        *status = code;
    }
    handle
}

/// The handle's value, `NullPointer` for null.
unsafe fn handle<'a, T>(h: *mut T) -> Result<&'a mut T, KinematicsError> {
    h.as_mut().ok_or(KinematicsError::NullPointer)
}

/// Drops a handle from `into_handle`; null is ignored.
unsafe fn free_handle<T>(h: *mut T) {
    if !h.is_null() {
        drop(Box::from_raw(h));
    }
}
