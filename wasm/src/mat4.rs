//! 4x4 affine matrices stored column-major, as WGSL's `mat4x4<f32>` and three.js's `Matrix4.elements`.

/// A 4x4 matrix, column-major: `m[c * 4 + r]` is row `r` of column `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mat4(pub [f32; 16]);

impl Mat4 {
    /// The identity matrix.
    pub const IDENTITY: Mat4 = Mat4([
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);

    /// Reads a matrix from the first 16 floats of `s` (column-major).
    pub fn from_slice(s: &[f32]) -> Mat4 {
        let mut m = [0.0; 16];
        m.copy_from_slice(&s[..16]);
        Mat4(m)
    }

    /// A pure translation.
    pub fn from_translation(t: [f32; 3]) -> Mat4 {
        let mut m = Mat4::IDENTITY;
        m.0[12] = t[0];
        m.0[13] = t[1];
        m.0[14] = t[2];
        m
    }

    /// `self * rhs`: applies `rhs` first, then `self`.
    pub fn mul_mat4(&self, rhs: &Mat4) -> Mat4 {
        let a = &self.0;
        let b = &rhs.0;
        let mut out = [0.0; 16];
        for c in 0..4 {
            for r in 0..4 {
                out[c * 4 + r] = a[r] * b[c * 4]
                    + a[4 + r] * b[c * 4 + 1]
                    + a[8 + r] * b[c * 4 + 2]
                    + a[12 + r] * b[c * 4 + 3];
            }
        }
        Mat4(out)
    }

    /// Transforms a point (w = 1), ignoring the projective row.
    pub fn transform_point3(&self, p: [f32; 3]) -> [f32; 3] {
        let m = &self.0;
        [
            m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
            m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
            m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_is_neutral() {
        let t = Mat4::from_translation([1.0, 2.0, 3.0]);
        assert_eq!(Mat4::IDENTITY.mul_mat4(&t), t);
        assert_eq!(t.mul_mat4(&Mat4::IDENTITY), t);
    }

    #[test]
    fn product_applies_right_operand_first() {
        // Scale x by 2 after translating by (1,0,0): (0,0,0) -> (1,0,0) -> (2,0,0).
        let mut s = Mat4::IDENTITY;
        s.0[0] = 2.0;
        let t = Mat4::from_translation([1.0, 0.0, 0.0]);
        assert_eq!(s.mul_mat4(&t).transform_point3([0.0, 0.0, 0.0]), [2.0, 0.0, 0.0]);
        assert_eq!(t.mul_mat4(&s).transform_point3([0.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
    }
}
