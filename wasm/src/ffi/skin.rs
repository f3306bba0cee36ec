//! Skinning of buffers the caller allocated (`atlas_alloc`), without a mesh handle.

use super::{elements, slice, slice_mut, status};
use crate::skin;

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
    let (v, n) = (vertex_count, skin::MAX_INFLUENCES);
    status((|| {
        skin::skin_positions(
            slice(rest, elements(&[v, 3])?)?,
            slice(joints, elements(&[v, n])?)?,
            slice(weights, elements(&[v, n])?)?,
            slice(transforms, elements(&[joint_count, 16])?)?,
            slice_mut(out, elements(&[v, 3])?)?,
        )
    })())
}
