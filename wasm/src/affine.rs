//! `f64` vectors, 3x3 matrices and affine transforms for the skeleton (glam's `DVec3`, `DMat3`,
//! `DAffine3`, trimmed to what FK and the Jacobians use). The skeleton is small, so it is computed in
//! `f64` and only its outputs are rounded to `f32`; chains of 20 joints then stay far inside the 1e-5 m
//! the reference implementations must agree to.

use crate::trig::sin_cos;
use core::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A 3-vector.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DVec3 {
    /// x
    pub x: f64,
    /// y
    pub y: f64,
    /// z
    pub z: f64,
}

impl DVec3 {
    /// (0, 0, 0).
    pub const ZERO: DVec3 = DVec3::new(0.0, 0.0, 0.0);
    /// (1, 0, 0).
    pub const X: DVec3 = DVec3::new(1.0, 0.0, 0.0);

    /// A vector from its components.
    pub const fn new(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3 { x, y, z }
    }
    /// `s[0..3]` as a vector.
    #[inline]
    pub fn from_slice(s: &[f32]) -> DVec3 {
        DVec3::new(f64::from(s[0]), f64::from(s[1]), f64::from(s[2]))
    }
    /// Writes the components, rounded to `f32`, into `s[0..3]`.
    #[inline]
    pub fn write_to_slice(self, s: &mut [f32]) {
        s[0] = self.x as f32;
        s[1] = self.y as f32;
        s[2] = self.z as f32;
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, b: DVec3) -> f64 {
        self.x * b.x + self.y * b.y + self.z * b.z
    }
    /// Cross product `self × b`.
    #[inline]
    pub fn cross(self, b: DVec3) -> DVec3 {
        DVec3::new(
            self.y * b.z - self.z * b.y,
            self.z * b.x - self.x * b.z,
            self.x * b.y - self.y * b.x,
        )
    }
    /// Euclidean length.
    #[inline]
    pub fn length(self) -> f64 {
        self.dot(self).sqrt()
    }
}

impl Add for DVec3 {
    type Output = DVec3;
    #[inline]
    fn add(self, b: DVec3) -> DVec3 {
        DVec3::new(self.x + b.x, self.y + b.y, self.z + b.z)
    }
}
impl AddAssign for DVec3 {
    #[inline]
    fn add_assign(&mut self, b: DVec3) {
        *self = *self + b;
    }
}
impl Sub for DVec3 {
    type Output = DVec3;
    #[inline]
    fn sub(self, b: DVec3) -> DVec3 {
        DVec3::new(self.x - b.x, self.y - b.y, self.z - b.z)
    }
}
impl Mul<f64> for DVec3 {
    type Output = DVec3;
    #[inline]
    fn mul(self, s: f64) -> DVec3 {
        DVec3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl Neg for DVec3 {
    type Output = DVec3;
    #[inline]
    fn neg(self) -> DVec3 {
        DVec3::new(-self.x, -self.y, -self.z)
    }
}

/// A 3x3 matrix stored by columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DMat3 {
    /// First column.
    pub x_axis: DVec3,
    /// Second column.
    pub y_axis: DVec3,
    /// Third column.
    pub z_axis: DVec3,
}

impl DMat3 {
    /// The identity.
    pub const IDENTITY: DMat3 = DMat3::from_cols(
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0),
    );

    /// A matrix from its columns.
    pub const fn from_cols(x_axis: DVec3, y_axis: DVec3, z_axis: DVec3) -> DMat3 {
        DMat3 {
            x_axis,
            y_axis,
            z_axis,
        }
    }

    /// R(θ) = Rx(θx)·Ry(θy)·Rz(θz) (three.js Euler order 'XYZ'), radians.
    #[inline]
    pub fn from_euler_xyz(theta: DVec3) -> DMat3 {
        DMat3::from_euler_sin_cos(sin_cos(theta.x), sin_cos(theta.y), sin_cos(theta.z))
    }

    /// [`DMat3::from_euler_xyz`] from each angle's `(sin, cos)`.
    #[inline]
    pub fn from_euler_sin_cos((sx, cx): (f64, f64), (sy, cy): (f64, f64), (sz, cz): (f64, f64)) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(cy * cz, cx * sz + sx * sy * cz, sx * sz - cx * sy * cz),
            DVec3::new(-cy * sz, cx * cz - sx * sy * sz, sx * cz + cx * sy * sz),
            DVec3::new(sy, -sx * cy, cx * cy),
        )
    }

    /// `self · v`.
    #[inline]
    pub fn mul_vec3(&self, v: DVec3) -> DVec3 {
        self.x_axis * v.x + self.y_axis * v.y + self.z_axis * v.z
    }
    /// `self · b`.
    #[inline]
    pub fn mul_mat3(&self, b: &DMat3) -> DMat3 {
        DMat3::from_cols(
            self.mul_vec3(b.x_axis),
            self.mul_vec3(b.y_axis),
            self.mul_vec3(b.z_axis),
        )
    }
    /// `self · s` for a scalar.
    #[inline]
    pub fn mul_scalar(&self, s: f64) -> DMat3 {
        DMat3::from_cols(self.x_axis * s, self.y_axis * s, self.z_axis * s)
    }
    /// The transpose.
    #[inline]
    pub fn transpose(&self) -> DMat3 {
        let (a, b, c) = (self.x_axis, self.y_axis, self.z_axis);
        DMat3::from_cols(
            DVec3::new(a.x, b.x, c.x),
            DVec3::new(a.y, b.y, c.y),
            DVec3::new(a.z, b.z, c.z),
        )
    }
    /// The determinant.
    #[inline]
    pub fn determinant(&self) -> f64 {
        self.z_axis.dot(self.x_axis.cross(self.y_axis))
    }
    /// The inverse (adjugate over determinant); the caller makes sure it exists.
    #[inline]
    pub fn inverse(&self) -> DMat3 {
        let (a, b, c) = (self.x_axis, self.y_axis, self.z_axis);
        let rows = [b.cross(c), c.cross(a), a.cross(b)];
        let inv_det = 1.0 / self.determinant();
        // The cross products are the rows of the adjugate; transpose them into columns.
        DMat3::from_cols(rows[0], rows[1], rows[2])
            .transpose()
            .mul_scalar(inv_det)
    }
}

/// An affine transform `p ↦ matrix3·p + translation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DAffine3 {
    /// Linear part.
    pub matrix3: DMat3,
    /// Translation.
    pub translation: DVec3,
}

impl DAffine3 {
    /// The identity.
    pub const IDENTITY: DAffine3 = DAffine3 {
        matrix3: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// `self · rhs`: applies `rhs` first.
    #[inline]
    pub fn mul_affine(&self, rhs: &DAffine3) -> DAffine3 {
        DAffine3 {
            matrix3: self.matrix3.mul_mat3(&rhs.matrix3),
            translation: self.transform_point3(rhs.translation),
        }
    }
    /// Transforms a point.
    #[inline]
    pub fn transform_point3(&self, p: DVec3) -> DVec3 {
        self.matrix3.mul_vec3(p) + self.translation
    }
    /// Transforms a direction (no translation).
    #[inline]
    pub fn transform_vector3(&self, v: DVec3) -> DVec3 {
        self.matrix3.mul_vec3(v)
    }
    /// The inverse transform.
    #[inline]
    pub fn inverse(&self) -> DAffine3 {
        let m = self.matrix3.inverse();
        DAffine3 {
            matrix3: m,
            translation: -m.mul_vec3(self.translation),
        }
    }
    /// Writes the 4x4 matrix, column-major, rounded to `f32`, into `out[0..16]`.
    #[inline]
    pub fn write_cols_mat4(&self, out: &mut [f32]) {
        let m = &self.matrix3;
        let cols = [m.x_axis, m.y_axis, m.z_axis, self.translation];
        for (c, v) in cols.iter().enumerate() {
            v.write_to_slice(&mut out[c * 4..c * 4 + 3]);
            out[c * 4 + 3] = if c == 3 { 1.0 } else { 0.0 };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Measured 2.5e-16 at worst in these tests.
    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < 3e-15
    }

    #[test]
    fn euler_is_rx_ry_rz() {
        let (a, b, c) = (0.3, -1.1, 2.0);
        let rx = DMat3::from_euler_xyz(DVec3::new(a, 0.0, 0.0));
        let ry = DMat3::from_euler_xyz(DVec3::new(0.0, b, 0.0));
        let rz = DMat3::from_euler_xyz(DVec3::new(0.0, 0.0, c));
        let r = DMat3::from_euler_xyz(DVec3::new(a, b, c));
        let want = rx.mul_mat3(&ry).mul_mat3(&rz);
        for (g, w) in [
            (r.x_axis, want.x_axis),
            (r.y_axis, want.y_axis),
            (r.z_axis, want.z_axis),
        ] {
            assert!(close(g, w));
        }
        // Rx alone turns +Y towards +Z for a positive angle (right-handed).
        assert!(close(
            rx.mul_vec3(DVec3::new(0.0, 1.0, 0.0)),
            DVec3::new(0.0, a.cos(), a.sin())
        ));
    }

    #[test]
    fn inverse_undoes_a_scaled_rotation() {
        let t = DAffine3 {
            matrix3: DMat3::from_euler_xyz(DVec3::new(0.4, 0.2, -0.7)).mul_scalar(1.7),
            translation: DVec3::new(1.0, -2.0, 0.5),
        };
        let id = t.mul_affine(&t.inverse());
        let p = DVec3::new(0.3, 0.2, 0.1);
        assert!(close(id.transform_point3(p), p));
    }
}
