//! Pointer-to-slice and handle plumbing for `ffi` (which holds every export).

use crate::correctives::{CorrectiveBuffer, Correctives};
use crate::error::KinematicsError;
use crate::mesh::{BufferMut, Mesh, MeshBuffer};

pub(crate) unsafe fn slice<'a, T>(ptr: *const T, len: usize) -> Result<&'a [T], KinematicsError> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    Ok(core::slice::from_raw_parts(ptr, len))
}

pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize) -> Result<&'a mut [T], KinematicsError> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(KinematicsError::NullPointer);
    }
    Ok(core::slice::from_raw_parts_mut(ptr, len))
}

pub(crate) fn status(r: Result<(), KinematicsError>) -> i32 {
    match r {
        Ok(()) => 0,
        Err(e) => e.code(),
    }
}

pub(crate) unsafe fn write_status(status: *mut i32, r: Result<(), KinematicsError>) {
    if !status.is_null() {
        *status = match r {
            Ok(()) => 0,
            Err(e) => e.code(),
        };
    }
}

/// Boxes `r`'s value into a handle, or writes its error and returns null.
pub(crate) unsafe fn into_handle<T>(r: Result<T, KinematicsError>, status: *mut i32) -> *mut T {
    match r {
        Ok(v) => {
            write_status(status, Ok(()));
            Box::into_raw(Box::new(v))
        }
        Err(e) => {
            write_status(status, Err(e));
            core::ptr::null_mut()
        }
    }
}

pub(crate) unsafe fn handle<'a, T>(h: *mut T) -> Result<&'a mut T, KinematicsError> {
    h.as_mut().ok_or(KinematicsError::NullPointer)
}

pub(crate) unsafe fn free_handle<T>(h: *mut T) {
    if !h.is_null() {
        drop(Box::from_raw(h));
    }
}

/// `(address, element count)` of mesh buffer `id` (`mesh::MeshBuffer` codes 0–11, corrective codes
/// 12–21); null and 0 for an unknown id.
pub(crate) unsafe fn mesh_buffer(mesh: *mut Mesh, id: u32) -> (*mut u8, usize) {
    let Some(m) = mesh.as_mut() else {
        return (core::ptr::null_mut(), 0);
    };
    let raw = |b: BufferMut| match b {
        BufferMut::F32(s) => (s.as_mut_ptr() as *mut u8, s.len()),
        BufferMut::U32(s) => (s.as_mut_ptr() as *mut u8, s.len()),
        BufferMut::U8(s) => (s.as_mut_ptr(), s.len()),
    };
    if let Some(b) = MeshBuffer::from_code(id) {
        return raw(m.buffer_mut(b));
    }
    match m.correctives.as_mut() {
        Some(c) => correctives_buffer(c, id),
        None => (core::ptr::null_mut(), 0),
    }
}

/// `(address, element count)` of corrective buffer `id` (codes 12–21); null and 0 for an unknown id.
pub(crate) unsafe fn correctives_buffer(set: *mut Correctives, id: u32) -> (*mut u8, usize) {
    match (CorrectiveBuffer::from_code(id), set.as_mut()) {
        (Some(b), Some(c)) => match c.buffer_mut(b) {
            Ok(f) => (f.as_mut_ptr() as *mut u8, f.len()),
            Err(u) => (u.as_mut_ptr() as *mut u8, u.len()),
        },
        _ => (core::ptr::null_mut(), 0),
    }
}
