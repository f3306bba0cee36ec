//! ATLAS Web kinematics core.
//!
//! A safe, slice-based core (`mat4`, `skin`) with a thin `extern "C"` shim (`ffi`) that the
//! TypeScript wrapper in `src/kinematics/` calls through `WebAssembly.instantiate`. Every array
//! crosses the boundary as a pointer into wasm memory plus a length, so JavaScript can fill and read
//! `Float32Array` views without copies.

pub mod error;
pub mod ffi;
pub mod mat4;
pub mod skin;

pub use error::KinematicsError;
pub use mat4::Mat4;
