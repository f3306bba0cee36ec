//! Errors of the kinematics core, with the stable numeric codes the `extern "C"` shim returns.

use core::fmt;

/// What went wrong in a kinematics call. `code()` is what crosses the wasm boundary; a call that
/// fails leaves every output as the last successful call wrote it.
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
    /// The parent table is not a tree listed root first with every parent before its children.
    InvalidParents,
    /// A skeletal attribute has an unknown kind or names a joint that does not exist.
    InvalidAttribute,
    /// A pose angle or skeletal attribute lies outside its limits (limit mode `Error`).
    OutOfRange,
    /// A limit's minimum exceeds its maximum.
    InvalidLimits,
    /// Skinning indexes joints with one byte, so a skinned rig may have at most 256 joints.
    TooManyJoints,
    /// A face, expression or keypoint index names a vertex or joint that does not exist.
    IndexOutOfRange,
    /// An unknown buffer id, mode or option.
    InvalidArgument,
}

impl KinematicsError {
    /// Every error, in code order.
    pub const ALL: [KinematicsError; 11] = [
        KinematicsError::LengthMismatch,
        KinematicsError::JointIndexOutOfRange,
        KinematicsError::NonFinite,
        KinematicsError::NullPointer,
        KinematicsError::InvalidParents,
        KinematicsError::InvalidAttribute,
        KinematicsError::OutOfRange,
        KinematicsError::InvalidLimits,
        KinematicsError::TooManyJoints,
        KinematicsError::IndexOutOfRange,
        KinematicsError::InvalidArgument,
    ];

    /// Stable numeric code (0 is success and is never an error).
    pub fn code(self) -> i32 {
        match self {
            KinematicsError::LengthMismatch => 1,
            KinematicsError::JointIndexOutOfRange => 2,
            KinematicsError::NonFinite => 3,
            KinematicsError::NullPointer => 4,
            KinematicsError::InvalidParents => 5,
            KinematicsError::InvalidAttribute => 6,
            KinematicsError::OutOfRange => 7,
            KinematicsError::InvalidLimits => 8,
            KinematicsError::TooManyJoints => 9,
            KinematicsError::IndexOutOfRange => 10,
            KinematicsError::InvalidArgument => 11,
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
            KinematicsError::InvalidParents => {
                "parents must list the root first and every parent before its children"
            }
            KinematicsError::InvalidAttribute => {
                "skeletal attribute has an unknown kind or names a missing joint"
            }
            KinematicsError::OutOfRange => "pose angle or skeletal attribute outside its limits",
            KinematicsError::InvalidLimits => "a limit's minimum exceeds its maximum",
            KinematicsError::TooManyJoints => "skinning supports at most 256 joints",
            KinematicsError::IndexOutOfRange => "an index names a vertex or joint that does not exist",
            KinematicsError::InvalidArgument => "unknown buffer id, mode or option",
        };
        f.write_str(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_distinct_and_start_at_one() {
        for (i, e) in KinematicsError::ALL.iter().enumerate() {
            assert_eq!(e.code(), i as i32 + 1, "{e}");
        }
    }
}
