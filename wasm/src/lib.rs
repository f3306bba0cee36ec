//! ATLAS Web kinematics core.
//!
//! A safe, slice-based core with a thin `extern "C"` shim (`ffi`, one module per handle) that the
//! TypeScript wrapper in `src/kinematics/` calls through `WebAssembly.instantiate`; `buffers` holds
//! each handle's buffer-id table, from which the wrapper's ids are generated. Stages, one module each,
//! map onto the paper: `skeleton` (template skeleton and attributes), `rig` (ℓ, limits, FK of
//! supplement §C, pose features), `keypoints` (keypoints and analytic Jacobians), `mesh` (eq. 1–2:
//! blend shapes, `correctives`, `skin`ning with 8 influences, `normals`). Handles own every buffer, so
//! JavaScript fills and reads `Float32Array` views into wasm memory and no call allocates.

pub mod affine;
#[cfg(feature = "synthetic")]
pub mod bench;
pub mod blend;
pub mod buffers;
pub mod correctives;
pub mod error;
pub mod ffi;
pub mod keypoints;
pub mod mat4;
pub mod mesh;
pub mod normals;
pub mod rig;
pub mod simd;
pub mod skeleton;
pub mod skin;
#[cfg(any(test, feature = "synthetic"))]
pub mod synthetic;
pub mod trig;

#[cfg(test)]
mod tests;

pub use error::KinematicsError;
pub use keypoints::{KeypointSet, VertexSkin};
pub use mat4::Mat4;
pub use mesh::{Mesh, MeshSizes};
pub use rig::{LimitMode, Rig};
pub use skeleton::{Skeleton, SkeletonDesc};
