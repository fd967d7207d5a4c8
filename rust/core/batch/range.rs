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

/// Values per task of the parallel ranges.
const RANGE_CHUNK: usize = 1 << 14;

/// `(lo, hi)` over the finite values of `v` where `include`; `lo > hi`
/// when there are none. Plain accumulators and selects, so the loop
/// vectorises (an `Option` per element did not).
#[inline]
fn chunk_range(v: &[f64], include: Option<&[bool]>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut widen = |x: f64, ok: bool| {
        let ok = ok && x.is_finite();
        lo = if ok { lo.min(x) } else { lo };
        hi = if ok { hi.max(x) } else { hi };
    };
    match include {
        None => v.iter().for_each(|&x| widen(x, true)),
        Some(m) => v.iter().zip(m).for_each(|(&x, &inc)| widen(x, inc)),
    }
    (lo, hi)
}

fn as_range((lo, hi): (f64, f64)) -> Range {
    (lo <= hi).then_some((lo, hi))
}

/// Min and max over the finite values of `v` where `include` (all if `None`).
/// Exact and order-independent, so parallel reduction is deterministic.
pub fn finite_range(v: &[f64], include: Option<&[bool]>) -> Range {
    (0..v.len().div_ceil(RANGE_CHUNK))
        .into_par_iter()
        .map(|c| {
            let r = c * RANGE_CHUNK..v.len().min((c + 1) * RANGE_CHUNK);
            as_range(chunk_range(&v[r.clone()], include.map(|m| &m[r])))
        })
        .reduce(|| None, merge)
}

/// [`finite_range`] of two buffers of one length.
pub fn finite_ranges(v: &[f64], s: &[f64], include: Option<&[bool]>) -> (Range, Range) {
    (0..v.len().div_ceil(RANGE_CHUNK))
        .into_par_iter()
        .map(|c| {
            let r = c * RANGE_CHUNK..v.len().min((c + 1) * RANGE_CHUNK);
            let inc = include.map(|m| &m[r.clone()]);
            (
                as_range(chunk_range(&v[r.clone()], inc)),
                as_range(chunk_range(&s[r], inc)),
            )
        })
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

    /// The chunked ranges against a plain fold, across chunk boundaries.
    #[test]
    fn ranges_match_a_plain_fold() {
        let n = 3 * RANGE_CHUNK + 17;
        let v: Vec<f64> = (0..n)
            .map(|i| match i % 11 {
                3 => f64::NAN,
                5 => f64::INFINITY,
                7 => -f64::INFINITY,
                _ => ((i * 7919) % 1000) as f64 - 500.0,
            })
            .collect();
        let inc: Vec<bool> = (0..n)
            .map(|i| i % 13 != 0 && i != 2 * RANGE_CHUNK + 1)
            .collect();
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
        only[RANGE_CHUNK + 3] = true;
        let x = v[RANGE_CHUNK + 3];
        assert_eq!(finite_range(&v, Some(&only)), Some((x, x)));
    }
}
