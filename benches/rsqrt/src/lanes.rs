//! Three lane types with the same IEEE operations: AVX-512 (8), AVX2 (4), portable [f64; 4].
#![allow(unsafe_code)]
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

pub const MAGIC: u64 = 0x5FE6EB50C7B537A9;

pub trait Lane: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    const W: usize;
    type M: Copy;
    fn splat(v: f64) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// self * b + c, one rounding
    fn fma(self, b: Self, c: Self) -> Self;
    fn lt(self, o: Self) -> Self::M;
    fn le(self, o: Self) -> Self::M;
    fn sel(m: Self::M, a: Self, b: Self) -> Self;
    /// from_bits(MAGIC - (bits >> 1))
    fn seed(self) -> Self;
    /// hardware approximation (AVX-512 only); info only
    fn rsqrt14(self) -> Self {
        unimplemented!()
    }
    fn load(s: &[f64]) -> Self;
    fn store(self, s: &mut [f64]);
}

// ---------------------------------------------------------------- AVX-512
#[derive(Clone, Copy)]
pub struct F8(pub __m512d);
macro_rules! binop {
    ($t:ident, $tr:ident, $f:ident, $intr:ident) => {
        impl $tr for $t {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                $t(unsafe { $intr(self.0, o.0) })
            }
        }
    };
}
binop!(F8, Add, add, _mm512_add_pd);
binop!(F8, Sub, sub, _mm512_sub_pd);
binop!(F8, Mul, mul, _mm512_mul_pd);
binop!(F8, Div, div, _mm512_div_pd);
impl Neg for F8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F8(unsafe { _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(self.0), _mm512_set1_epi64(i64::MIN))) })
    }
}
impl Lane for F8 {
    const W: usize = 8;
    type M = __mmask8;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F8(unsafe { _mm512_set1_pd(v) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F8(unsafe { _mm512_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F8(unsafe { _mm512_abs_pd(self.0) })
    }
    #[inline(always)]
    fn fma(self, b: Self, c: Self) -> Self {
        F8(unsafe { _mm512_fmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> __mmask8 {
        unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn le(self, o: Self) -> __mmask8 {
        unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn sel(m: __mmask8, a: Self, b: Self) -> Self {
        F8(unsafe { _mm512_mask_blend_pd(m, b.0, a.0) })
    }
    #[inline(always)]
    fn seed(self) -> Self {
        unsafe {
            let i = _mm512_srli_epi64::<1>(_mm512_castpd_si512(self.0));
            F8(_mm512_castsi512_pd(_mm512_sub_epi64(_mm512_set1_epi64(MAGIC as i64), i)))
        }
    }
    #[inline(always)]
    fn rsqrt14(self) -> Self {
        F8(unsafe { _mm512_rsqrt14_pd(self.0) })
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        assert!(s.len() >= 8);
        F8(unsafe { _mm512_loadu_pd(s.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, s: &mut [f64]) {
        assert!(s.len() >= 8);
        unsafe { _mm512_storeu_pd(s.as_mut_ptr(), self.0) }
    }
}

// ---------------------------------------------------------------- AVX2
#[derive(Clone, Copy)]
pub struct F4(pub __m256d);
binop!(F4, Add, add, _mm256_add_pd);
binop!(F4, Sub, sub, _mm256_sub_pd);
binop!(F4, Mul, mul, _mm256_mul_pd);
binop!(F4, Div, div, _mm256_div_pd);
impl Neg for F4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}
impl Lane for F4 {
    const W: usize = 4;
    type M = __m256d;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F4(unsafe { _mm256_set1_pd(v) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn fma(self, b: Self, c: Self) -> Self {
        F4(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn lt(self, o: Self) -> __m256d {
        unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn le(self, o: Self) -> __m256d {
        unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0) }
    }
    #[inline(always)]
    fn sel(m: __m256d, a: Self, b: Self) -> Self {
        F4(unsafe { _mm256_blendv_pd(b.0, a.0, m) })
    }
    #[inline(always)]
    fn seed(self) -> Self {
        unsafe {
            let i = _mm256_srli_epi64::<1>(_mm256_castpd_si256(self.0));
            F4(_mm256_castsi256_pd(_mm256_sub_epi64(_mm256_set1_epi64x(MAGIC as i64), i)))
        }
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        assert!(s.len() >= 4);
        F4(unsafe { _mm256_loadu_pd(s.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, s: &mut [f64]) {
        assert!(s.len() >= 4);
        unsafe { _mm256_storeu_pd(s.as_mut_ptr(), self.0) }
    }
}

// ---------------------------------------------------------------- portable
#[derive(Clone, Copy)]
pub struct P4(pub [f64; 4]);
macro_rules! pop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for P4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let mut r = self.0;
                for k in 0..4 { r[k] = r[k] $op o.0[k]; }
                P4(r)
            }
        }
    };
}
pop!(Add, add, +);
pop!(Sub, sub, -);
pop!(Mul, mul, *);
pop!(Div, div, /);
impl Neg for P4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        P4(self.0.map(|x| -x))
    }
}
impl Lane for P4 {
    const W: usize = 4;
    type M = [u64; 4];
    #[inline(always)]
    fn splat(v: f64) -> Self {
        P4([v; 4])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        P4(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        P4(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn fma(self, b: Self, c: Self) -> Self {
        let mut r = self.0;
        for k in 0..4 { r[k] = r[k].mul_add(b.0[k], c.0[k]); }
        P4(r)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> [u64; 4] {
        let mut m = [0u64; 4];
        for k in 0..4 { m[k] = if self.0[k] < o.0[k] { !0 } else { 0 }; }
        m
    }
    #[inline(always)]
    fn le(self, o: Self) -> [u64; 4] {
        let mut m = [0u64; 4];
        for k in 0..4 { m[k] = if self.0[k] <= o.0[k] { !0 } else { 0 }; }
        m
    }
    #[inline(always)]
    fn sel(m: [u64; 4], a: Self, b: Self) -> Self {
        let mut r = b.0;
        for k in 0..4 { r[k] = f64::from_bits((a.0[k].to_bits() & m[k]) | (r[k].to_bits() & !m[k])); }
        P4(r)
    }
    #[inline(always)]
    fn seed(self) -> Self {
        P4(self.0.map(|x| f64::from_bits(MAGIC.wrapping_sub(x.to_bits() >> 1))))
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        P4([s[0], s[1], s[2], s[3]])
    }
    #[inline(always)]
    fn store(self, s: &mut [f64]) {
        s[..4].copy_from_slice(&self.0);
    }
}
