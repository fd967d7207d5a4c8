//! `sin` and `cos` together, branch-free, so that a block of samples
//! evaluates in SIMD lanes.
//!
//! Cody–Waite reduction by π/2 in three 33-bit parts, then fdlibm's kernel
//! polynomials on `[−π/4, π/4]` (errors below one ulp there), and the
//! quadrant from the low bits of the rounded multiple. The reduction is exact
//! for `|x| <= REDUCTION_LIMIT`; beyond that a lane falls back to the
//! standard library. Every lane runs the same operations (no fused
//! multiply-add contraction), so a sample's value does not depend on the
//! lane, block or chunk that computes it.

/// Largest |x| (rad) reduced here: the rounded multiple n of π/2 then has at
/// most 19 bits, so `n · PIO2_1` and `n · PIO2_2` are exact.
pub const REDUCTION_LIMIT: f64 = 823_549.6;

// π/2 = PIO2_1 + PIO2_2 + PIO2_3 + O(1e-31), the first two 33 bits long
// (fdlibm's pio2_1, pio2_2, pio2_3; bit patterns 0x3FF921FB54400000,
// 0x3DD0B4611A600000, 0x3BA3198A2E000000).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_5e-21;
const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: adding it rounds to an integer held in the low mantissa bits.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -0.166_666_666_666_666_32;
const S2: f64 = 0.008_333_333_333_322_49;
const S3: f64 = -0.000_198_412_698_298_579_5;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;
const C1: f64 = 0.041_666_666_666_666_6;
const C2: f64 = -0.001_388_888_888_887_411;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `(sin x, cos x)` for |x| <= [`REDUCTION_LIMIT`] (garbage beyond).
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    let t = x * FRAC_2_PI + ROUNDER;
    let quadrant = t.to_bits() & 3;
    let n = t - ROUNDER;
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let poly = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let c = w + (((1.0 - w) - hz) + poly);
    // Quadrant k: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let swap = quadrant & 1 == 1;
    let (sin, cos) = if swap { (c, -s) } else { (s, c) };
    if quadrant & 2 == 2 {
        (-sin, -cos)
    } else {
        (sin, cos)
    }
}

/// `(sin x, cos x)`: within a few ulp of the correctly rounded values.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= REDUCTION_LIMIT {
        reduced(x)
    } else {
        x.sin_cos()
    }
}

/// [`sin_cos`] of every lane.
#[inline(always)]
pub fn sin_cos_lanes<const W: usize>(x: &[f64; W]) -> ([f64; W], [f64; W]) {
    let mut s = [0.0; W];
    let mut c = [0.0; W];
    for ((sk, ck), &xk) in s.iter_mut().zip(c.iter_mut()).zip(x) {
        (*sk, *ck) = reduced(xk);
    }
    let outside = |v: f64| v.abs() > REDUCTION_LIMIT || v.is_nan();
    if x.iter().any(|&v| outside(v)) {
        for ((sk, ck), &xk) in s.iter_mut().zip(c.iter_mut()).zip(x) {
            if outside(xk) {
                (*sk, *ck) = xk.sin_cos();
            }
        }
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON / b.abs().max(f64::MIN_POSITIVE)
    }

    #[test]
    fn agrees_with_the_standard_library() {
        let mut worst: f64 = 0.0;
        let mut x: f64 = -1000.0;
        while x < 1000.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Absolute error within a few ulp of 1 (reduction near multiples
            // of π/2 keeps absolute, not relative, accuracy).
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
            x += 0.000_731;
        }
        assert!(worst <= 4.0 * f64::EPSILON, "{worst:e}");
        for x in [0.3, 1.0, -2.5, 3.1, std::f64::consts::FRAC_PI_4] {
            let (s, c) = sin_cos(x);
            assert!(ulps(s, x.sin()) <= 1.0 && ulps(c, x.cos()) <= 1.0, "{x}");
        }
        for x in [1e6, -3e9, 1e300, f64::INFINITY] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits());
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        // The constants are fdlibm's, bit for bit.
        let bits = [
            (PIO2_1, 0x3FF9_21FB_5440_0000_u64),
            (PIO2_2, 0x3DD0_B461_1A60_0000),
            (PIO2_3, 0x3BA3_198A_2E00_0000),
            (S1, 0xBFC5_5555_5555_5549),
            (S6, 0x3DE5_D93A_5ACF_D57C),
            (C1, 0x3FA5_5555_5555_554C),
            (C6, 0xBDA8_FAE9_BE88_38D4),
        ];
        for (x, b) in bits {
            assert_eq!(x.to_bits(), b);
        }
        let lanes = [0.1, -7.0, 2e6, f64::NAN];
        let (s, c) = sin_cos_lanes(&lanes);
        for k in 0..4 {
            let (sk, ck) = sin_cos(lanes[k]);
            assert_eq!(
                (s[k].to_bits(), c[k].to_bits()),
                (sk.to_bits(), ck.to_bits())
            );
        }
    }
}
