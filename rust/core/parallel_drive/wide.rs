//! The number types the arm's batched kernels run on: one `f64`, or a
//! block of [`LANES`] of them ([`Block`]) that the compiler turns into SIMD
//! instructions, and [`Tangent`], a value with its rate along a direction
//! (forward-mode differentiation along q̇) over either.
//!
//! Every operation is the same IEEE-754 operation lane by lane, the sines
//! and cosines are [`crate::core::numerics::trig::sin_cos`]'s in every lane,
//! and branches are per-lane selects, so a sample's result is bitwise the
//! same whether it is evaluated alone or in any lane of a block.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::core::numerics::dual::Angle;
use crate::core::numerics::real::{LaneMask, Lanes, Real};
use crate::core::numerics::trig::{sin_cos, sin_cos_lanes};

/// Samples per block.
pub const LANES: usize = 8;

/// A block of [`LANES`] samples.
pub type Block = Lanes<LANES>;

/// One `f64` or a block of lanes.
pub trait Wide: Real {
    /// Lanes (1 for `f64`).
    const WIDTH: usize;
    /// `(sin x, cos x)` lane by lane, by the polynomial `sin_cos`.
    fn sin_cos(self) -> (Self, Self);
    /// Lane `k`.
    fn lane(&self, k: usize) -> f64;
    /// Sets lane `k`.
    fn set_lane(&mut self, k: usize, value: f64);
    /// Lane `k` of a mask.
    fn mask_lane(m: Self::Mask, k: usize) -> bool;
}

impl Wide for f64 {
    const WIDTH: usize = 1;
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos(self)
    }
    #[inline(always)]
    fn lane(&self, _: usize) -> f64 {
        *self
    }
    #[inline(always)]
    fn set_lane(&mut self, _: usize, value: f64) {
        *self = value;
    }
    #[inline(always)]
    fn mask_lane(m: bool, _: usize) -> bool {
        m
    }
}

impl<const W: usize> Wide for Lanes<W> {
    const WIDTH: usize = W;
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = sin_cos_lanes(&self.0);
        (Lanes(s), Lanes(c))
    }
    #[inline(always)]
    fn lane(&self, k: usize) -> f64 {
        self.0[k]
    }
    #[inline(always)]
    fn set_lane(&mut self, k: usize, value: f64) {
        self.0[k] = value;
    }
    #[inline(always)]
    fn mask_lane(m: LaneMask<W>, k: usize) -> bool {
        m.lane(k)
    }
}

/// A value and its rate `d/dt` along a direction, over [`Wide`] numbers:
/// forward-mode differentiation with one direction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tangent<T> {
    /// The value.
    pub re: T,
    /// Its rate.
    pub dt: T,
}

impl<T: Wide> Add for Tangent<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Tangent {
            re: self.re + o.re,
            dt: self.dt + o.dt,
        }
    }
}

impl<T: Wide> Sub for Tangent<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Tangent {
            re: self.re - o.re,
            dt: self.dt - o.dt,
        }
    }
}

impl<T: Wide> Mul for Tangent<T> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Tangent {
            re: self.re * o.re,
            dt: self.dt * o.re + self.re * o.dt,
        }
    }
}

impl<T: Wide> Div for Tangent<T> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let re = self.re / o.re;
        Tangent {
            re,
            dt: (self.dt - re * o.dt) / o.re,
        }
    }
}

impl<T: Wide> Neg for Tangent<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Tangent {
            re: -self.re,
            dt: -self.dt,
        }
    }
}

impl<T: Wide> Real for Tangent<T> {
    type Mask = T::Mask;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Tangent {
            re: T::splat(value),
            dt: T::splat(0.0),
        }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let re = self.re.sqrt();
        Tangent {
            re,
            dt: self.dt / (T::splat(2.0) * re),
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        let negative = self.re.lt(T::splat(0.0));
        Tangent {
            re: self.re.abs(),
            dt: T::select(negative, -self.dt, self.dt),
        }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // As f64::max: a NaN operand loses.
        let self_nan = !self.re.le(self.re);
        Self::select(self.re.lt(other.re) | self_nan, other, self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        let self_nan = !self.re.le(self.re);
        Self::select(other.re.lt(self.re) | self_nan, other, self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> T::Mask {
        self.re.lt(other.re)
    }
    #[inline(always)]
    fn le(self, other: Self) -> T::Mask {
        self.re.le(other.re)
    }
    #[inline(always)]
    fn is_finite(self) -> T::Mask {
        self.re.is_finite() & self.dt.is_finite()
    }
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        Tangent {
            re: T::select(mask, a.re, b.re),
            dt: T::select(mask, a.dt, b.dt),
        }
    }
}

impl<T: Wide> Angle for Tangent<T> {
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (
            Tangent {
                re: s,
                dt: self.dt * c,
            },
            Tangent {
                re: c,
                dt: -(self.dt * s),
            },
        )
    }
}

/// The values of [`LANES`] rows of `N` as `N` blocks.
#[inline(always)]
pub fn gather<const N: usize>(rows: &[[f64; N]]) -> [Block; N] {
    let mut out = [Block::splat(0.0); N];
    for (l, row) in rows.iter().enumerate().take(LANES) {
        for (o, &x) in out.iter_mut().zip(row) {
            o.set_lane(l, x);
        }
    }
    out
}

/// Writes `N` blocks as [`LANES`] rows of `N` values into `out`.
#[inline(always)]
pub fn scatter<const N: usize>(x: &[Block; N], out: &mut [f64]) {
    for (l, row) in out.chunks_exact_mut(N).enumerate().take(LANES) {
        for (o, v) in row.iter_mut().zip(x) {
            *o = v.lane(l);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangents_differentiate_and_lanes_match_one_value_bitwise() {
        let f = |x: Tangent<f64>| {
            let (s, c) = (x * x).sin_cos();
            s * c / (x + Tangent::splat(2.0)) - x.abs().sqrt()
        };
        let x0 = 0.7;
        let got = f(Tangent { re: x0, dt: 1.0 });
        let g = |x: f64| (x * x).sin() * (x * x).cos() / (x + 2.0) - x.abs().sqrt();
        let h = 1e-6;
        assert!((got.re - g(x0)).abs() < 1e-15);
        assert!((got.dt - (g(x0 + h) - g(x0 - h)) / (2.0 * h)).abs() < 1e-8);
        let xs = [0.7, -1.3, 2.5, 1e6, -3.0, 0.0, 9.0, f64::NAN];
        let wide = Tangent {
            re: Lanes(xs),
            dt: Lanes([1.0; LANES]),
        };
        let (s, c) = (wide * wide).sin_cos();
        let y = s * c / (wide + Tangent::splat(2.0)) - wide.abs().sqrt();
        // Bits must agree, except that a NaN's sign and payload are not
        // specified (an optimised build may flip the sign of one).
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for (k, &x) in xs.iter().enumerate() {
            let one = f(Tangent { re: x, dt: 1.0 });
            assert!(same(y.re.lane(k), one.re), "lane {k}");
            assert!(same(y.dt.lane(k), one.dt), "lane {k}");
        }
    }
}
