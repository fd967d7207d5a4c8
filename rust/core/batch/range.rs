//! Ranges and min–max normalisation over a batch: `(min, max)` over the
//! finite values of a subset, and `(x − min) / (max − min)`. Nothing here
//! knows what the values measure.

use rayon::prelude::*;

/// `(min, max)` over the finite values of a set, or `None` if it has none.
pub type Range = Option<(f64, f64)>;

/// The smallest range holding both.
pub fn merge(a: Range, b: Range) -> Range {
    match (a, b) {
        (Some((l0, h0)), Some((l1, h1))) => Some((l0.min(l1), h0.max(h1))),
        (a, None) => a,
        (None, b) => b,
    }
}

fn widen(r: Range, x: f64, included: bool) -> Range {
    if included && x.is_finite() {
        merge(r, Some((x, x)))
    } else {
        r
    }
}

/// Min and max over the finite values of `v` where `include` (all if `None`).
/// Exact and order-independent, so parallel reduction is deterministic.
pub fn finite_range(v: &[f64], include: Option<&[bool]>) -> Range {
    v.par_iter()
        .enumerate()
        .fold(
            || None,
            |r, (i, &x)| widen(r, x, include.is_none_or(|m| m[i])),
        )
        .reduce(|| None, merge)
}

/// [`finite_range`] of two buffers in one pass.
pub fn finite_ranges(v: &[f64], s: &[f64], include: Option<&[bool]>) -> (Range, Range) {
    v.par_iter()
        .zip(s.par_iter())
        .enumerate()
        .fold(
            || (None, None),
            |(rv, rs), (i, (&x, &y))| {
                let inc = include.is_none_or(|m| m[i]);
                (widen(rv, x, inc), widen(rs, y, inc))
            },
        )
        .reduce(|| (None, None), |a, b| (merge(a.0, b.0), merge(a.1, b.1)))
}

/// Min–max normalisation of one value: `(x − min) / (max − min)`, 1 when
/// `max == min`, NaN outside the normalisation set or for a non-finite `x`.
#[inline]
pub fn normalised(x: f64, included: bool, range: Range) -> f64 {
    match range {
        Some((lo, hi)) if included && x.is_finite() => {
            if hi == lo {
                1.0
            } else {
                (x - lo) / (hi - lo)
            }
        }
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn normalise(v: &[f64], include: Option<&[bool]>, range: Range) -> Vec<f64> {
        v.iter()
            .enumerate()
            .map(|(i, &x)| normalised(x, include.is_none_or(|m| m[i]), range))
            .collect()
    }

    #[test]
    fn normalisation_properties() {
        let v = [3.0, 1.0, f64::NAN, 2.0, 5.0];
        let inc = [true, true, true, true, false];
        let r = finite_range(&v, Some(&inc));
        assert_eq!(r, Some((1.0, 3.0)));
        let n = normalise(&v, Some(&inc), r);
        assert_eq!(n[0], 1.0);
        assert_eq!(n[1], 0.0);
        assert!(n[2].is_nan() && n[4].is_nan());
        assert_eq!(n[3], 0.5);
        let constant = normalise(&[2.0, 2.0], None, finite_range(&[2.0, 2.0], None));
        assert_eq!(constant, vec![1.0, 1.0]);
        assert!(finite_range(&[f64::NAN], None).is_none());
        assert!(finite_range(&[], None).is_none());
    }

    /// The parallel ranges against a plain fold.
    #[test]
    fn ranges_match_a_plain_fold() {
        let n = 50_017;
        let v: Vec<f64> = (0..n)
            .map(|i| match i % 11 {
                3 => f64::NAN,
                5 => f64::INFINITY,
                7 => -f64::INFINITY,
                _ => ((i * 7919) % 1000) as f64 - 500.0,
            })
            .collect();
        let inc: Vec<bool> = (0..n).map(|i| i % 13 != 0 && i != 30_001).collect();
        let plain = |include: Option<&[bool]>| {
            let f: Vec<f64> = (0..n)
                .filter(|&i| include.is_none_or(|m| m[i]) && v[i].is_finite())
                .map(|i| v[i])
                .collect();
            let lo = f.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (!f.is_empty()).then_some((lo, hi))
        };
        assert_eq!(finite_range(&v, None), plain(None));
        assert_eq!(finite_range(&v, Some(&inc)), plain(Some(&inc)));
        let s: Vec<f64> = v.iter().map(|x| -x).collect();
        let (a, b) = finite_ranges(&v, &s, Some(&inc));
        assert_eq!(a, plain(Some(&inc)));
        assert_eq!(b, plain(Some(&inc)).map(|(lo, hi)| (-hi, -lo)));
        // A range of one included value.
        let mut only = vec![false; n];
        only[16_387] = true;
        let x = v[16_387];
        assert_eq!(finite_range(&v, Some(&only)), Some((x, x)));
    }
}
