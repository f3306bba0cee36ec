//! The `extern "C"` boundary. Each export turns pointers into slices (checking for null) and calls
//! the safe core; every function returns 0 on success or a `KinematicsError::code()`.
//! JavaScript allocates its long-lived buffers once with `atlas_alloc` and reuses them every frame.

use crate::error::KinematicsError;
use crate::skin;
use std::alloc::{alloc_zeroed, dealloc, Layout};

/// Alignment of every buffer handed to JavaScript: enough for `f32`, `u32` and 128-bit SIMD loads.
const ALIGN: usize = 16;

/// Bumped whenever an export's signature or meaning changes; the TS wrapper checks it.
pub const ABI_VERSION: u32 = 1;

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

unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Result<&'a [T], KinematicsError> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    Ok(core::slice::from_raw_parts(ptr, len))
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Result<&'a mut [T], KinematicsError> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    Ok(core::slice::from_raw_parts_mut(ptr, len))
}

fn status(r: Result<(), KinematicsError>) -> i32 {
    match r {
        Ok(()) => 0,
        Err(e) => e.code(),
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
