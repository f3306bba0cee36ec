//! `sin` and `cos` of one angle together. Forward kinematics needs six per joint each frame, and in
//! wasm `f64::sin`/`f64::cos` are two separate library calls that each redo the argument reduction;
//! sharing it and evaluating both polynomials inline keeps FK of ~80 joints within a few µs.

/// π/2 split in a 33-bit head and its tail (Cody–Waite), so `x - k·π/2` stays exact for moderate k.
const PIO2_HI: f64 = 1.570_796_326_734_125_6;
const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
/// 1.5·2^52: adding and subtracting it rounds an f64 to the nearest integer with two additions (a
/// call to `round` on x86_64 without SSE4.1).
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// Past this |x| the two-part reduction loses bits; fall back to the library.
const REDUCTION_LIMIT: f64 = 1.0e6;

// Minimax coefficients of sin and cos on [-π/4, π/4] from fdlibm's __kernel_sin / __kernel_cos.
const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;
const C1: f64 = 4.166_666_666_666_66e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

#[inline(always)]
fn kernel_sin(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    x + z * x * (S1 + z * r)
}

#[inline(always)]
fn kernel_cos(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + z * r)
}

/// `(sin x, cos x)`, within a few ulp of the library functions (tests check 1e-15 absolute).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // Large angles and NaN take the library path (which returns NaN for NaN).
    if x.abs() >= REDUCTION_LIMIT || x.is_nan() {
        return (x.sin(), x.cos());
    }
    let k = (x * core::f64::consts::FRAC_2_PI + ROUNDER) - ROUNDER;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    // x = r + k·π/2: rotate (sin r, cos r) by the quadrant.
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_library_over_many_turns() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1.3e-4 + (i as f64 * 0.37).sin() * 1e-5;
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
        }
        // Measured 1.1e-16 (half an f64 step at 1).
        assert!(worst < 1e-15, "worst error {worst:e}");
    }

    #[test]
    fn exact_at_zero_and_falls_back_outside_the_reduction_range() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let big = 3.0e7;
        assert_eq!(sin_cos(big), (big.sin(), big.cos()));
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
