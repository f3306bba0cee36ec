//! The benchmark's synthetic bodies; only in the `synthetic` build.

use super::slice_mut;
use crate::mesh::Mesh;
use crate::rig::Rig;

/// The benchmark's synthetic rig (`bench::rig`); only in the `synthetic` build.
#[no_mangle]
pub extern "C" fn atlas_synthetic_rig(seed: u32) -> *mut Rig {
    Box::into_raw(Box::new(crate::bench::rig(u64::from(seed))))
}

/// The benchmark's synthetic levels base ..= `level` on `rig` (`bench::levels`), written as handles
/// to `out` (`[level + 1]`); returns how many. Only in the `synthetic` build.
///
/// # Safety
/// See the module docs.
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
