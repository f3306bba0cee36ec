//! The mesh handle: one level of detail of the CPU evaluator, with its pose correctives when it has
//! them.

use super::correctives::{buffer_parts, zeroed};
use super::{free_handle, handle, into_handle, status};
use crate::buffers::MeshBuffer;
use crate::error::KinematicsError;
use crate::mesh::{Mesh, MeshSizes, Stages};
use crate::rig::Rig;

/// Creates a zero-filled mesh (one level of detail); fill its buffers, then `atlas_mesh_validate`.
/// `stencil_entry_count` > 0 makes a finer level whose X̃ is its stencil times the level below's.
///
/// # Safety
/// `status` may be null.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_new(
    vertex_count: usize,
    surface_count: usize,
    expression_count: usize,
    expression_vertex_count: usize,
    face_count: usize,
    stencil_entry_count: usize,
    status: *mut i32,
) -> *mut Mesh {
    let sizes = MeshSizes {
        vertex_count,
        surface_count,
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

/// Address of mesh buffer `id` (`buffers::MeshBuffer`, 0–14; element type per id), or null.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_buffer(mesh: *mut Mesh, id: u32) -> *mut u8 {
    mesh_buffer_parts(mesh, id).0
}

/// Element count of mesh buffer `id`, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_buffer_len(mesh: *mut Mesh, id: u32) -> usize {
    mesh_buffer_parts(mesh, id).1
}

unsafe fn mesh_buffer_parts(mesh: *mut Mesh, id: u32) -> (*mut u8, usize) {
    match (mesh.as_mut(), MeshBuffer::from_code(id)) {
        (Some(m), Some(b)) => m.buffer_mut(b).raw_parts(),
        _ => (core::ptr::null_mut(), 0),
    }
}

/// Gives the mesh pose correctives of the given sizes (zero-filled; `correctives` module for the
/// layout); `activation` 0 ReLU, 1 tanh. Fill them through `atlas_mesh_correctives_buffer`; they
/// replace any the mesh had, so views on the old ones are stale.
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
        let set = zeroed(
            group_count,
            neighbour_count,
            hidden_width,
            output_width,
            vertex_entry_count,
            activation,
        )?;
        handle(mesh)?.correctives = Some(set);
        Ok(())
    })())
}

/// Address of buffer `id` of the mesh's correctives (`buffers::CorrectiveBuffer`, 0–9, as for a
/// standalone set), or null when the id is unknown or the mesh has none.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_correctives_buffer(mesh: *mut Mesh, id: u32) -> *mut u8 {
    buffer_parts(mesh.as_mut().and_then(|m| m.correctives.as_mut()), id).0
}

/// Element count of buffer `id` of the mesh's correctives, or 0.
///
/// # Safety
/// See the module docs.
#[no_mangle]
pub unsafe extern "C" fn atlas_mesh_correctives_buffer_len(mesh: *mut Mesh, id: u32) -> usize {
    buffer_parts(mesh.as_mut().and_then(|m| m.correctives.as_mut()), id).1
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
