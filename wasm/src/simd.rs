//! Four-lane `f32` vectors over the target's own SIMD: `core::arch::wasm32` simd128 in the browser,
//! SSE2 on x86_64 (always present there), plain arrays elsewhere. The mesh kernels are written once
//! against [`F32x4`], so the native build the benchmark reports beside the wasm one runs the same
//! algorithm with the same vector width.

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use core::arch::wasm32::*;
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::*;
use core::ops::{Add, Mul};

/// Four `f32` lanes.
#[derive(Clone, Copy)]
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub struct F32x4(v128);

/// Four `f32` lanes.
#[derive(Clone, Copy)]
#[cfg(target_arch = "x86_64")]
pub struct F32x4(__m128);

/// Four `f32` lanes.
#[derive(Clone, Copy)]
#[cfg(not(any(
    all(target_arch = "wasm32", target_feature = "simd128"),
    target_arch = "x86_64"
)))]
pub struct F32x4([f32; 4]);

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        F32x4(f32x4_splat(x))
    }
    /// Loads `s[0..4]` (any alignment).
    #[inline(always)]
    pub fn from_slice(s: &[f32]) -> Self {
        let s = &s[..4];
        // SAFETY: `s` has four elements; v128_load accepts unaligned addresses.
        F32x4(unsafe { v128_load(s.as_ptr() as *const v128) })
    }
    /// Stores the lanes into `s[0..4]`.
    #[inline(always)]
    pub fn write_to_slice(self, s: &mut [f32]) {
        let s = &mut s[..4];
        // SAFETY: as in `from_slice`.
        unsafe { v128_store(s.as_mut_ptr() as *mut v128, self.0) }
    }
    #[inline(always)]
    fn add_lanes(self, b: Self) -> Self {
        F32x4(f32x4_add(self.0, b.0))
    }
    #[inline(always)]
    fn mul_lanes(self, b: Self) -> Self {
        F32x4(f32x4_mul(self.0, b.0))
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        [
            f32x4_extract_lane::<0>(self.0),
            f32x4_extract_lane::<1>(self.0),
            f32x4_extract_lane::<2>(self.0),
            f32x4_extract_lane::<3>(self.0),
        ]
    }
}

#[cfg(target_arch = "x86_64")]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        // SAFETY: SSE2 is part of the x86_64 baseline.
        F32x4(unsafe { _mm_set1_ps(x) })
    }
    /// Loads `s[0..4]` (any alignment).
    #[inline(always)]
    pub fn from_slice(s: &[f32]) -> Self {
        let s = &s[..4];
        // SAFETY: `s` has four elements; loadu accepts unaligned addresses.
        F32x4(unsafe { _mm_loadu_ps(s.as_ptr()) })
    }
    /// Stores the lanes into `s[0..4]`.
    #[inline(always)]
    pub fn write_to_slice(self, s: &mut [f32]) {
        let s = &mut s[..4];
        // SAFETY: as in `from_slice`.
        unsafe { _mm_storeu_ps(s.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn add_lanes(self, b: Self) -> Self {
        // SAFETY: SSE2 baseline.
        F32x4(unsafe { _mm_add_ps(self.0, b.0) })
    }
    #[inline(always)]
    fn mul_lanes(self, b: Self) -> Self {
        // SAFETY: SSE2 baseline.
        F32x4(unsafe { _mm_mul_ps(self.0, b.0) })
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        let mut out = [0.0; 4];
        self.write_to_slice(&mut out);
        out
    }
}

#[cfg(not(any(
    all(target_arch = "wasm32", target_feature = "simd128"),
    target_arch = "x86_64"
)))]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        F32x4([x; 4])
    }
    /// Loads `s[0..4]`.
    #[inline(always)]
    pub fn from_slice(s: &[f32]) -> Self {
        F32x4([s[0], s[1], s[2], s[3]])
    }
    /// Stores the lanes into `s[0..4]`.
    #[inline(always)]
    pub fn write_to_slice(self, s: &mut [f32]) {
        s[..4].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn add_lanes(self, b: Self) -> Self {
        F32x4(core::array::from_fn(|i| self.0[i] + b.0[i]))
    }
    #[inline(always)]
    fn mul_lanes(self, b: Self) -> Self {
        F32x4(core::array::from_fn(|i| self.0[i] * b.0[i]))
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        self.0
    }
}

impl Add for F32x4 {
    type Output = F32x4;
    /// Lane-wise sum.
    #[inline(always)]
    fn add(self, b: F32x4) -> F32x4 {
        self.add_lanes(b)
    }
}

impl Mul for F32x4 {
    type Output = F32x4;
    /// Lane-wise product.
    #[inline(always)]
    fn mul(self, b: F32x4) -> F32x4 {
        self.mul_lanes(b)
    }
}

impl F32x4 {
    /// `self * b + c` (two roundings: baseline simd128 has no fused multiply-add).
    #[inline(always)]
    pub fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
}

/// `y += a * x` over equal-length slices, four lanes at a time.
pub fn axpy(y: &mut [f32], a: f32, x: &[f32]) {
    assert_eq!(y.len(), x.len(), "axpy: slices differ in length");
    let va = F32x4::splat(a);
    let n4 = y.len() / 16 * 16;
    // Four independent vectors per step hide the add latency.
    let (y_main, y_tail) = y.split_at_mut(n4);
    let (x_main, x_tail) = x.split_at(n4);
    for (yc, xc) in y_main.chunks_exact_mut(16).zip(x_main.chunks_exact(16)) {
        for k in 0..4 {
            let o = k * 4;
            F32x4::from_slice(&xc[o..])
                .mul_add(va, F32x4::from_slice(&yc[o..]))
                .write_to_slice(&mut yc[o..]);
        }
    }
    for (yv, xv) in y_tail.iter_mut().zip(x_tail) {
        *yv += a * xv;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axpy_matches_scalar_at_every_length() {
        for n in [0usize, 1, 3, 4, 15, 16, 17, 33, 100] {
            let x: Vec<f32> = (0..n).map(|i| i as f32 * 0.5 - 3.0).collect();
            let mut y: Vec<f32> = (0..n).map(|i| (i * i) as f32 * 0.01).collect();
            let want: Vec<f32> = y.iter().zip(&x).map(|(y, x)| y + 1.5 * x).collect();
            axpy(&mut y, 1.5, &x);
            assert_eq!(y, want, "length {n}");
        }
    }

    #[test]
    fn lanes_round_trip() {
        let v = F32x4::from_slice(&[1.0, 2.0, 3.0, 4.0]);
        let w = v.mul_add(F32x4::splat(2.0), F32x4::splat(1.0));
        assert_eq!(w.to_array(), [3.0, 5.0, 7.0, 9.0]);
    }
}
