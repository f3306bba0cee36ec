//! Errors of the kinematics core, with the stable numeric codes the `extern "C"` shim returns.

use core::fmt;

/// What went wrong in a kinematics call. `code()` is what crosses the wasm boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KinematicsError {
    /// An input or output slice does not have the length its shape requires.
    LengthMismatch,
    /// A skinning influence names a joint at or beyond the joint count.
    JointIndexOutOfRange,
    /// An input holds NaN or an infinity.
    NonFinite,
    /// A null pointer was passed for a non-empty array.
    NullPointer,
}

impl KinematicsError {
    /// Stable numeric code (0 is success and is never an error).
    pub fn code(self) -> i32 {
        match self {
            KinematicsError::LengthMismatch => 1,
            KinematicsError::JointIndexOutOfRange => 2,
            KinematicsError::NonFinite => 3,
            KinematicsError::NullPointer => 4,
        }
    }
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            KinematicsError::LengthMismatch => "array length does not match its shape",
            KinematicsError::JointIndexOutOfRange => "skinning influence names a joint that does not exist",
            KinematicsError::NonFinite => "input contains NaN or infinity",
            KinematicsError::NullPointer => "null pointer for a non-empty array",
        };
        f.write_str(text)
    }
}
