//! 3-vectors and 3×3 matrices as plain arrays over [`Real`], so that the
//! same code runs on one value or on a group of SIMD lanes.

use super::real::Real;

/// A 3-vector.
pub type V3<T> = [T; 3];
/// A row-major 3×3 matrix: `m[row][col]`.
pub type M3<T> = [[T; 3]; 3];

/// `a · b`.
#[inline(always)]
pub fn dot<T: Real>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a × b`.
#[inline(always)]
pub fn cross<T: Real>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a + b`.
#[inline(always)]
pub fn add<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `k · v`.
#[inline(always)]
pub fn scale<T: Real>(k: T, v: V3<T>) -> V3<T> {
    [k * v[0], k * v[1], k * v[2]]
}

/// The same constant vector in every lane.
#[inline(always)]
pub fn splat<T: Real>(v: [f64; 3]) -> V3<T> {
    [T::splat(v[0]), T::splat(v[1]), T::splat(v[2])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_is_orthogonal_and_follows_the_right_hand_rule() {
        let (x, y) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(cross(&x, &y), [0.0, 0.0, 1.0]);
        let a = [0.3, -1.2, 2.0];
        let b = [1.5, 0.25, -0.7];
        let c = cross(&a, &b);
        assert!(dot(&a, &c).abs() < 1e-15 && dot(&b, &c).abs() < 1e-15);
        assert_eq!(add(scale(2.0, a), splat([1.0; 3])), [1.6, -1.4, 5.0]);
    }
}
