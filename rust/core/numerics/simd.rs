//! Explicit SIMD implementations of [`Real`] for x86-64: eight lanes with
//! AVX-512F ([`F64x8`], and two of them as [`F64x16`]) and four with AVX
//! ([`F64x4`]).
//!
//! Every operation is the IEEE-754 one the scalar `f64` code performs (add,
//! sub, mul, div, sqrt are correctly rounded in both; negation flips the sign
//! bit; comparisons are ordered), so lane `k` gives exactly the bits of the
//! scalar kernel on pose `k`.
//!
//! Soundness: the methods call AVX-512F (or AVX) intrinsics, which must not
//! run on a CPU without them. This module is private to
//! [`super`](crate::core::numerics), and the only code that names these
//! types is [`super::dispatch`], which hands them to a kernel only from a
//! function compiled with `#[target_feature(enable = "avx512f")]` (or
//! `"avx2,fma"`, which imply AVX), called only after
//! `is_x86_feature_detected!` confirmed the feature. Code outside the crate cannot obtain a value of these types in
//! any other way (a `compile_fail` doc test of `numerics` checks that the
//! path is private).

#![allow(unsafe_code)]

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::real::{Mask, Pack, Real};

/// Eight `f64` lanes in an AVX-512 register.
#[derive(Clone, Copy, Debug)]
pub struct F64x8(__m512d);

/// A bit per lane of [`F64x8`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct M8(u8);

impl BitAnd for M8 {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        M8(self.0 & o.0)
    }
}
impl BitOr for M8 {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        M8(self.0 | o.0)
    }
}
impl Not for M8 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        M8(!self.0)
    }
}
impl Mask for M8 {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        M8(if value { 0xff } else { 0 })
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0 != 0
    }
}

macro_rules! binop8 {
    ($trait:ident, $method:ident, $intr:ident) => {
        impl $trait for F64x8 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                // SAFETY: see the module docs.
                F64x8(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
binop8!(Add, add, _mm512_add_pd);
binop8!(Sub, sub, _mm512_sub_pd);
binop8!(Mul, mul, _mm512_mul_pd);
binop8!(Div, div, _mm512_div_pd);

impl Neg for F64x8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: see the module docs.
        unsafe {
            let sign = _mm512_set1_epi64(i64::MIN);
            F64x8(_mm512_castsi512_pd(_mm512_xor_si512(
                _mm512_castpd_si512(self.0),
                sign,
            )))
        }
    }
}

impl F64x8 {
    #[inline(always)]
    fn is_nan(self) -> M8 {
        // SAFETY: see the module docs.
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_UNORD_Q>(self.0, self.0) })
    }
}

impl Real for F64x8 {
    type Mask = M8;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        // SAFETY: see the module docs.
        F64x8(unsafe { _mm512_set1_pd(value) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: see the module docs.
        F64x8(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: see the module docs.
        F64x8(unsafe { _mm512_abs_pd(self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // vmaxpd returns its second operand when either is NaN; f64::max
        // returns the non-NaN one.
        // SAFETY: see the module docs.
        let m = F64x8(unsafe { _mm512_max_pd(self.0, o.0) });
        Self::select(o.is_nan(), self, m)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: see the module docs.
        let m = F64x8(unsafe { _mm512_min_pd(self.0, o.0) });
        Self::select(o.is_nan(), self, m)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M8 {
        // SAFETY: see the module docs.
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn le(self, o: Self) -> M8 {
        // SAFETY: see the module docs.
        M8(unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0, o.0) })
    }
    #[inline(always)]
    fn is_finite(self) -> M8 {
        self.abs().lt(Self::splat(f64::INFINITY))
    }
    #[inline(always)]
    fn select(mask: M8, a: Self, b: Self) -> Self {
        // SAFETY: see the module docs.
        F64x8(unsafe { _mm512_mask_blend_pd(mask.0, b.0, a.0) })
    }
}

impl Pack for F64x8 {
    type Array = [f64; 8];
    #[inline(always)]
    fn load(a: &[f64; 8]) -> Self {
        // SAFETY: `a` holds 8 f64; see the module docs.
        F64x8(unsafe { _mm512_loadu_pd(a.as_ptr()) })
    }
    #[inline(always)]
    fn store(self) -> [f64; 8] {
        let mut a = [0.0; 8];
        // SAFETY: `a` holds 8 f64; see the module docs.
        unsafe { _mm512_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn mask_lane(m: M8, lane: usize) -> bool {
        (m.0 >> lane) & 1 == 1
    }
}

/// Four `f64` lanes in an AVX register.
#[derive(Clone, Copy, Debug)]
pub struct F64x4(__m256d);

/// All-ones or all-zeros per lane of [`F64x4`].
#[derive(Clone, Copy, Debug)]
pub struct M4(__m256d);

impl M4 {
    #[inline(always)]
    fn bits(self) -> i32 {
        // SAFETY: see the module docs.
        unsafe { _mm256_movemask_pd(self.0) }
    }
}

impl BitAnd for M4 {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        // SAFETY: see the module docs.
        M4(unsafe { _mm256_and_pd(self.0, o.0) })
    }
}
impl BitOr for M4 {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        // SAFETY: see the module docs.
        M4(unsafe { _mm256_or_pd(self.0, o.0) })
    }
}
impl Not for M4 {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        // SAFETY: see the module docs.
        M4(unsafe { _mm256_xor_pd(self.0, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) })
    }
}
impl Mask for M4 {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        // SAFETY: see the module docs.
        M4(unsafe { _mm256_castsi256_pd(_mm256_set1_epi64x(if value { -1 } else { 0 })) })
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.bits() != 0
    }
}

macro_rules! binop4 {
    ($trait:ident, $method:ident, $intr:ident) => {
        impl $trait for F64x4 {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                // SAFETY: see the module docs.
                F64x4(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
binop4!(Add, add, _mm256_add_pd);
binop4!(Sub, sub, _mm256_sub_pd);
binop4!(Mul, mul, _mm256_mul_pd);
binop4!(Div, div, _mm256_div_pd);

impl Neg for F64x4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: see the module docs.
        F64x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl F64x4 {
    #[inline(always)]
    fn cmp<const OP: i32>(self, o: Self) -> M4 {
        // SAFETY: see the module docs.
        M4(unsafe { _mm256_cmp_pd::<OP>(self.0, o.0) })
    }
}

impl Real for F64x4 {
    type Mask = M4;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        // SAFETY: see the module docs.
        F64x4(unsafe { _mm256_set1_pd(value) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: see the module docs.
        F64x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: see the module docs.
        F64x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // SAFETY: see the module docs.
        let m = F64x4(unsafe { _mm256_max_pd(self.0, o.0) });
        Self::select(o.cmp::<_CMP_UNORD_Q>(o), self, m)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: see the module docs.
        let m = F64x4(unsafe { _mm256_min_pd(self.0, o.0) });
        Self::select(o.cmp::<_CMP_UNORD_Q>(o), self, m)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M4 {
        self.cmp::<_CMP_LT_OQ>(o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M4 {
        self.cmp::<_CMP_LE_OQ>(o)
    }
    #[inline(always)]
    fn is_finite(self) -> M4 {
        self.abs().lt(Self::splat(f64::INFINITY))
    }
    #[inline(always)]
    fn select(mask: M4, a: Self, b: Self) -> Self {
        // SAFETY: see the module docs.
        F64x4(unsafe { _mm256_blendv_pd(b.0, a.0, mask.0) })
    }
}

impl Pack for F64x4 {
    type Array = [f64; 4];
    #[inline(always)]
    fn load(a: &[f64; 4]) -> Self {
        // SAFETY: `a` holds 4 f64; see the module docs.
        F64x4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
    }
    #[inline(always)]
    fn store(self) -> [f64; 4] {
        let mut a = [0.0; 4];
        // SAFETY: `a` holds 4 f64; see the module docs.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a
    }
    #[inline(always)]
    fn mask_lane(m: M4, lane: usize) -> bool {
        (m.bits() >> lane) & 1 == 1
    }
}

/// Two independent blocks of `P` (`N` lanes each) as one lane type:
/// straight-line code over both halves gives the out-of-order core two
/// dependency chains to overlap (the Jacobi rotations' square roots and
/// division are long chains on the divider).
#[derive(Clone, Copy, Debug)]
pub struct Two<P, const N: usize>(P, P);

/// Two blocks of eight AVX-512 lanes (16 poses).
pub type F64x16 = Two<F64x8, 8>;

/// Mask of [`Two`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TwoMask<M>(M, M);

impl<M: Mask> BitAnd for TwoMask<M> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        TwoMask(self.0 & o.0, self.1 & o.1)
    }
}
impl<M: Mask> BitOr for TwoMask<M> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        TwoMask(self.0 | o.0, self.1 | o.1)
    }
}
impl<M: Mask> Not for TwoMask<M> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        TwoMask(!self.0, !self.1)
    }
}
impl<M: Mask> Mask for TwoMask<M> {
    #[inline(always)]
    fn splat(value: bool) -> Self {
        TwoMask(M::splat(value), M::splat(value))
    }
    #[inline(always)]
    fn any(self) -> bool {
        (self.0 | self.1).any()
    }
}

macro_rules! binop_two {
    ($trait:ident, $method:ident) => {
        impl<P: Pack<Array = [f64; N]>, const N: usize> $trait for Two<P, N> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                Two(self.0.$method(o.0), self.1.$method(o.1))
            }
        }
    };
}
binop_two!(Add, add);
binop_two!(Sub, sub);
binop_two!(Mul, mul);
binop_two!(Div, div);

impl<P: Pack<Array = [f64; N]>, const N: usize> Neg for Two<P, N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Two(-self.0, -self.1)
    }
}

impl<P: Pack<Array = [f64; N]>, const N: usize> Real for Two<P, N> {
    type Mask = TwoMask<P::Mask>;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Two(P::splat(value), P::splat(value))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Two(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Two(self.0.abs(), self.1.abs())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Two(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Two(self.0.min(o.0), self.1.min(o.1))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        TwoMask(self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        TwoMask(self.0.le(o.0), self.1.le(o.1))
    }
    #[inline(always)]
    fn is_finite(self) -> Self::Mask {
        TwoMask(self.0.is_finite(), self.1.is_finite())
    }
    #[inline(always)]
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self {
        Two(P::select(mask.0, a.0, b.0), P::select(mask.1, a.1, b.1))
    }
}

/// `2N` lanes as two halves.
#[derive(Clone, Copy, Debug)]
pub struct TwoArray<const N: usize>([[f64; N]; 2]);

impl<const N: usize> AsRef<[f64]> for TwoArray<N> {
    fn as_ref(&self) -> &[f64] {
        self.0.as_flattened()
    }
}
impl<const N: usize> AsMut<[f64]> for TwoArray<N> {
    fn as_mut(&mut self) -> &mut [f64] {
        self.0.as_flattened_mut()
    }
}

impl<P: Pack<Array = [f64; N]>, const N: usize> Pack for Two<P, N> {
    type Array = TwoArray<N>;
    #[inline(always)]
    fn load(a: &TwoArray<N>) -> Self {
        Two(P::load(&a.0[0]), P::load(&a.0[1]))
    }
    #[inline(always)]
    fn store(self) -> TwoArray<N> {
        TwoArray([self.0.store(), self.1.store()])
    }
    #[inline(always)]
    fn mask_lane(m: Self::Mask, lane: usize) -> bool {
        if lane < N {
            P::mask_lane(m.0, lane)
        } else {
            P::mask_lane(m.1, lane - N)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::real::Lanes;

    fn halves(x: [f64; 8]) -> TwoArray<4> {
        TwoArray([
            std::array::from_fn(|k| x[k]),
            std::array::from_fn(|k| x[k + 4]),
        ])
    }

    /// `Two` of two blocks is one block of twice the lanes: every operation
    /// and mask of `Two<Lanes<4>, 4>` lane by lane against `Lanes<8>`, whose
    /// lanes are plain `f64`, so the composition that makes the AVX-512
    /// type [`F64x16`] is checked on any CPU (this one may lack AVX-512).
    #[test]
    fn two_blocks_are_one_block_of_twice_the_lanes() {
        type T = Two<Lanes<4>, 4>;
        let a = [1.5, -2.0, 0.0, 9.0, -0.25, 4.0, f64::NAN, 3.0];
        let b = [0.5, 3.0, 0.0, f64::NAN, -0.25, 2.0, 1.0, f64::INFINITY];
        let (x, y) = (T::load(&halves(a)), T::load(&halves(b)));
        let (p, q) = (Lanes(a), Lanes(b));
        let bits = |v: &[f64]| v.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
        let same = |t: T, l: Lanes<8>, what: &str| {
            assert_eq!(bits(t.store().as_ref()), bits(&l.0), "{what}");
        };
        same(x + y, p + q, "add");
        same(x - y, p - q, "sub");
        same(x * y, p * q, "mul");
        same(x / y, p / q, "div");
        same(-x, -p, "neg");
        same(y.sqrt(), q.sqrt(), "sqrt");
        same(x.abs(), p.abs(), "abs");
        same(x.max(y), p.max(q), "max");
        same(x.min(y), p.min(q), "min");
        same(T::splat(0.5), Lanes::splat(0.5), "splat");
        // Masks, lane by lane: lanes 2 and 4 (equal values, one in each
        // half) tell lt from le, and the NaN lanes (3, 6) are false in both.
        let masks = [
            (x.lt(y), p.lt(q), "lt"),
            (x.le(y), p.le(q), "le"),
            (y.is_finite(), q.is_finite(), "is_finite"),
            (x.lt(y) & x.le(y), p.lt(q) & p.le(q), "and"),
            (x.lt(y) | y.lt(x), p.lt(q) | q.lt(p), "or"),
            (!x.le(y), !p.le(q), "not"),
        ];
        for (m, l, what) in masks {
            for k in 0..8 {
                assert_eq!(T::mask_lane(m, k), l.lane(k), "{what} lane {k}");
            }
            same(T::select(m, x, y), Lanes::select(l, p, q), what);
        }
        assert_eq!(
            (0..8).map(|k| T::mask_lane(x.lt(y), k)).collect::<Vec<_>>(),
            [false, true, false, false, false, false, false, true]
        );
        // any: true from either half alone, false from neither.
        let first = T::load(&halves([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]));
        let second = T::load(&halves([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]));
        let zero = T::splat(0.0);
        assert!(zero.lt(first).any() && zero.lt(second).any());
        assert!(!zero.lt(zero).any());
        assert!(<<T as Real>::Mask as Mask>::splat(true).any());
        assert!(!<<T as Real>::Mask as Mask>::splat(false).any());
    }
}
