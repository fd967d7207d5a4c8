//! A scalar type that is either one `f64` or a fixed group of `f64` lanes.
//!
//! The per-pose kernels are written once over [`Real`]. Instantiated with
//! `f64` they evaluate one pose; with [`Lanes<W>`] they evaluate `W` poses
//! side by side, which the compiler turns into SIMD instructions. Lanes never
//! mix, every operation is an IEEE-754 correctly rounded one (no fused
//! multiply-add contraction), and branches become per-lane selects, so a
//! pose's result is bitwise the same whichever lane, block, chunk or thread
//! evaluates it.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// A per-lane boolean.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    /// The same value in every lane.
    fn splat(value: bool) -> Self;
    /// True if any lane is true.
    fn any(self) -> bool;
}

/// Arithmetic shared by `f64` and [`Lanes`].
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The per-lane boolean type.
    type Mask: Mask;
    /// The same value in every lane.
    fn splat(value: f64) -> Self;
    /// Square root, lane by lane.
    fn sqrt(self) -> Self;
    /// Absolute value, lane by lane.
    fn abs(self) -> Self;
    /// Larger of two values (as `f64::max`: a NaN operand loses).
    fn max(self, other: Self) -> Self;
    /// Smaller of two values (as `f64::min`: a NaN operand loses).
    fn min(self, other: Self) -> Self;
    /// `self < other`, false where either is NaN.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`, false where either is NaN.
    fn le(self, other: Self) -> Self::Mask;
    /// True where the value is neither NaN nor infinite.
    fn is_finite(self) -> Self::Mask;
    /// `if mask { a } else { b }`, lane by lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

/// A [`Real`] whose lanes can be loaded from and stored to an array.
pub trait Pack: Real {
    /// `[f64; LANES]`.
    type Array: Copy + AsRef<[f64]> + AsMut<[f64]>;
    /// Lane `k` from `a[k]`.
    fn load(a: &Self::Array) -> Self;
    /// The lanes as an array.
    fn store(self) -> Self::Array;
    /// The value of one lane of a mask.
    fn mask_lane(m: Self::Mask, lane: usize) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        value
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        value
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask {
            a
        } else {
            b
        }
    }
}

/// `W` independent `f64` lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes<const W: usize>(pub [f64; W]);

/// `W` independent booleans, each all ones (true) or all zeros (false) in
/// 64 bits, so that comparisons and selects compile to vector compares and
/// bitwise blends on any CPU (an array of `bool` became a branch per lane).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(transparent)]
pub struct LaneMask<const W: usize>(pub [u64; W]);

impl<const W: usize> LaneMask<W> {
    /// Lane `k` as a boolean.
    #[inline(always)]
    pub fn lane(self, k: usize) -> bool {
        self.0[k] != 0
    }
    /// The lanes as booleans.
    #[inline(always)]
    pub fn bools(self) -> [bool; W] {
        self.0.map(|m| m != 0)
    }
}

/// All ones where `b`, else zero.
#[inline(always)]
fn bits(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl<const W: usize> Lanes<W> {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut out = self.0;
        for x in out.iter_mut() {
            *x = f(*x);
        }
        Lanes(out)
    }
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(other.0) {
            *x = f(*x, y);
        }
        Lanes(out)
    }
    #[inline(always)]
    fn test(self, other: Self, f: impl Fn(f64, f64) -> bool) -> LaneMask<W> {
        let mut out = [0; W];
        for ((m, x), y) in out.iter_mut().zip(self.0).zip(other.0) {
            *m = bits(f(x, y));
        }
        LaneMask(out)
    }
}

macro_rules! lane_binop {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const W: usize> $trait for Lanes<W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |x, y| x $op y)
            }
        }
    };
}
lane_binop!(Add, add, +);
lane_binop!(Sub, sub, -);
lane_binop!(Mul, mul, *);
lane_binop!(Div, div, /);

impl<const W: usize> Neg for Lanes<W> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

impl<const W: usize> BitAnd for LaneMask<W> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, other: Self) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(other.0) {
            *x &= y;
        }
        LaneMask(out)
    }
}

impl<const W: usize> BitOr for LaneMask<W> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, other: Self) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(other.0) {
            *x |= y;
        }
        LaneMask(out)
    }
}

impl<const W: usize> Not for LaneMask<W> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        let mut out = self.0;
        for x in out.iter_mut() {
            *x = !*x;
        }
        LaneMask(out)
    }
}

impl<const W: usize> Mask for LaneMask<W> {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        LaneMask([bits(value); W])
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.iter().fold(0, |acc, &m| acc | m) != 0
    }
}

impl<const W: usize> Real for Lanes<W> {
    type Mask = LaneMask<W>;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Lanes([value; W])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, f64::max)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, f64::min)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> LaneMask<W> {
        self.test(other, |x, y| x < y)
    }
    #[inline(always)]
    fn le(self, other: Self) -> LaneMask<W> {
        self.test(other, |x, y| x <= y)
    }
    #[inline(always)]
    fn is_finite(self) -> LaneMask<W> {
        let mut out = [0; W];
        for (m, x) in out.iter_mut().zip(self.0) {
            *m = bits(x.is_finite());
        }
        LaneMask(out)
    }
    #[inline(always)]
    fn select(mask: LaneMask<W>, a: Self, b: Self) -> Self {
        // A bitwise blend: exactly `a` or `b`, NaN payloads included.
        let mut out = b.0;
        for ((o, m), x) in out.iter_mut().zip(mask.0).zip(a.0) {
            *o = f64::from_bits((x.to_bits() & m) | (o.to_bits() & !m));
        }
        Lanes(out)
    }
}

impl<const W: usize> Pack for Lanes<W> {
    type Array = [f64; W];
    #[inline(always)]
    fn load(a: &[f64; W]) -> Self {
        Lanes(*a)
    }
    #[inline(always)]
    fn store(self) -> [f64; W] {
        self.0
    }
    #[inline(always)]
    fn mask_lane(m: LaneMask<W>, lane: usize) -> bool {
        m.lane(lane)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_match_scalar_lane_by_lane() {
        let a = Lanes([1.5, -2.0, 0.0, 9.0]);
        let b = Lanes([0.5, 3.0, -1.0, f64::NAN]);
        let s = (a * b + a) / (b - a).abs().sqrt();
        for k in 0..4 {
            let (x, y) = (a.0[k], b.0[k]);
            let want = (x * y + x) / (y - x).abs().sqrt();
            assert_eq!(s.0[k].to_bits(), want.to_bits(), "lane {k}");
        }
        let m = a.lt(b);
        assert_eq!(m.bools(), [false, true, false, false]);
        let sel = Lanes::select(m, a, b);
        assert_eq!(sel.0[1], -2.0);
        assert!(sel.0[3].is_nan());
        assert!(m.any());
        assert!(!(!<LaneMask<4> as Mask>::splat(true) & m).any());
        assert_eq!(b.is_finite().bools(), [true, true, true, false]);
    }
}
