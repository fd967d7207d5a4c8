//! Forward-mode dual numbers, for the derivatives of the six-axis mass
//! matrix that the Christoffel symbols need.
//!
//! `Dual<N>` carries a value and its `N` partial derivatives. It implements
//! [`Real`], so the link-kinematics code written once over [`Angle`] runs
//! with `f64` (values) and with `Dual<N>` (values and exact gradients).

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::real::Real;

/// A [`Real`] with sine and cosine.
pub trait Angle: Real {
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
}

impl Angle for f64 {
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

/// A value with `N` partial derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub re: f64,
    /// `∂/∂x_k` of the value, `k < N`.
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant (zero derivatives).
    #[inline(always)]
    pub const fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; N] }
    }

    /// The independent variable `x_k` with value `re`.
    #[inline(always)]
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        if let Some(e) = eps.get_mut(k) {
            *e = 1.0;
        }
        Dual { re, eps }
    }

    /// `f(self)` given `f(re)` and `f'(re)` (the chain rule).
    #[inline(always)]
    fn chain(self, value: f64, slope: f64) -> Self {
        Dual {
            re: value,
            eps: self.eps.map(|e| e * slope),
        }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut eps = self.eps;
        for (e, d) in eps.iter_mut().zip(o.eps) {
            *e += d;
        }
        Dual {
            re: self.re + o.re,
            eps,
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        let mut eps = self.eps;
        for (e, d) in eps.iter_mut().zip(o.eps) {
            *e -= d;
        }
        Dual {
            re: self.re - o.re,
            eps,
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut eps = self.eps;
        for (e, d) in eps.iter_mut().zip(o.eps) {
            *e = *e * o.re + self.re * d;
        }
        Dual {
            re: self.re * o.re,
            eps,
        }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let re = self.re / o.re;
        let mut eps = self.eps;
        for (e, d) in eps.iter_mut().zip(o.eps) {
            *e = (*e - re * d) / o.re;
        }
        Dual { re, eps }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            eps: self.eps.map(|e| -e),
        }
    }
}

impl<const N: usize> Real for Dual<N> {
    type Mask = bool;
    #[inline(always)]
    fn splat(value: f64) -> Self {
        Dual::constant(value)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        if self.re < 0.0 {
            -self
        } else {
            self
        }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if self.re.is_nan() || other.re > self.re {
            other
        } else {
            self
        }
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        if self.re.is_nan() || other.re < self.re {
            other
        } else {
            self
        }
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self.re < other.re
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self.re <= other.re
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.eps.iter().all(|e| e.is_finite())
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

impl<const N: usize> Angle for Dual<N> {
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_follow_the_rules_of_calculus() {
        let x = Dual::<2>::variable(0.7, 0);
        let y = Dual::<2>::variable(-1.3, 1);
        let (s, c) = (x * y).sin_cos();
        let f = s * c / (x + Dual::constant(2.0)) - y.sqrt().abs().max(x);
        // f = sin(xy)cos(xy)/(x+2) − x   (sqrt of a negative is NaN, and max skips it)
        let (xv, yv) = (0.7_f64, -1.3_f64);
        let g = |x: f64, y: f64| (x * y).sin() * (x * y).cos() / (x + 2.0) - x;
        assert!((f.re - g(xv, yv)).abs() < 1e-15);
        let h = 1e-6;
        let dx = (g(xv + h, yv) - g(xv - h, yv)) / (2.0 * h);
        let dy = (g(xv, yv + h) - g(xv, yv - h)) / (2.0 * h);
        assert!((f.eps[0] - dx).abs() < 1e-8, "{} vs {dx}", f.eps[0]);
        assert!((f.eps[1] - dy).abs() < 1e-8, "{} vs {dy}", f.eps[1]);
        assert_eq!(Dual::<3>::variable(1.0, 7).eps, [0.0; 3]);
    }

    /// Comparisons read the value alone, with `f64`'s answers (NaN compares
    /// false); `min`/`max` keep the whole operand, a NaN one losing, as
    /// `f64::min`/`f64::max`; `abs` flips the derivatives where the value is
    /// negative; a NaN or infinite derivative is not finite.
    #[test]
    fn comparisons_and_selection_follow_f64() {
        let d = |re: f64, e: f64| Dual::<1> { re, eps: [e] };
        let (one, two, nan) = (d(1.0, 5.0), d(2.0, -3.0), d(f64::NAN, 0.0));
        assert!(one.le(two) && one.le(d(1.0, -7.0)) && !two.le(one));
        assert!(!nan.le(one) && !one.le(nan));
        assert!(one.lt(two) && !one.lt(d(1.0, 9.0)) && !two.lt(one));
        assert!(!nan.lt(one) && !one.lt(nan));
        assert_eq!(one.max(two), two);
        assert_eq!(two.max(one), two);
        assert_eq!(one.min(two), one);
        assert_eq!(two.min(one), one);
        assert_eq!(nan.max(one), one);
        assert_eq!(one.max(nan), one);
        assert_eq!(nan.min(two), two);
        assert_eq!(two.min(nan), two);
        assert_eq!(d(-2.0, 4.0).abs(), d(2.0, -4.0));
        assert_eq!(d(3.0, 4.0).abs(), d(3.0, 4.0));
        assert!(one.is_finite());
        assert!(!d(1.0, f64::INFINITY).is_finite() && !d(1.0, f64::NAN).is_finite());
        assert!(!d(f64::INFINITY, 0.0).is_finite() && !nan.is_finite());
        assert_eq!(Dual::select(true, one, two), one);
        assert_eq!(Dual::select(false, one, two), two);
        // d(x²)/dx at 3 is 6, d(√x)/dx at 4 is 1/4, d(1/x)/dx at 2 is −1/4.
        let x = Dual::<1>::variable(3.0, 0);
        assert_eq!(x * x, d(9.0, 6.0));
        assert_eq!(Dual::<1>::variable(4.0, 0).sqrt(), d(2.0, 0.25));
        assert_eq!(
            Dual::constant(1.0) / Dual::<1>::variable(2.0, 0),
            d(0.5, -0.25)
        );
        assert_eq!(x - Dual::constant(1.0), d(2.0, 1.0));
        assert_eq!(-x, d(-3.0, -1.0));
    }
}
