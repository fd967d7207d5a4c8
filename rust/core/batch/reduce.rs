//! Streamed reductions over a batch: a [`Tally`] (count, sum, min, max) of
//! the values pushed into it, and [`ordered_blocks`], which evaluates
//! blocks of work in parallel and hands their results back in block order,
//! so that a sum over blocks is the same bits for any thread count.
//! Nothing here knows what the values measure.

use rayon::prelude::*;

/// Count, sum, minimum and maximum of the values pushed, in push order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tally {
    /// Values pushed.
    pub count: u64,
    /// Their sum, in push (then merge) order.
    pub sum: f64,
    /// Their minimum (`+∞` when empty).
    pub min: f64,
    /// Their maximum (`−∞` when empty).
    pub max: f64,
}

impl Default for Tally {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Tally {
    /// No value.
    pub const EMPTY: Self = Self {
        count: 0,
        sum: 0.0,
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
    };

    /// Adds one value.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.count += 1;
        self.sum += x;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }

    /// Adds every value of `other` (pushed after this one's).
    #[inline]
    pub fn merge(&mut self, other: &Self) {
        self.count += other.count;
        self.sum += other.sum;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// `sum / count`, NaN when empty.
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.sum / self.count as f64
        }
    }

    /// The minimum, NaN when empty.
    pub fn min_or_nan(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.min
        }
    }
}

/// Runs `block(i)` for `i` in `range`, in parallel on the current rayon
/// pool, each worker with its own scratch `init()` (reused across the
/// blocks it runs), and returns the results in block order.
pub fn ordered_blocks<T, S, I, F>(range: std::ops::Range<usize>, init: I, block: F) -> Vec<T>
where
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize) -> T + Sync + Send,
{
    range.into_par_iter().map_init(init, block).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::batch::pool::with_threads;

    #[test]
    fn tally_matches_its_definition() {
        let mut t = Tally::EMPTY;
        assert!(t.mean().is_nan() && t.min_or_nan().is_nan());
        for x in [3.0, -1.0, 2.5] {
            t.push(x);
        }
        assert_eq!((t.count, t.sum, t.min, t.max), (3, 4.5, -1.0, 3.0));
        assert_eq!(t.mean(), 1.5);
        let mut u = Tally::EMPTY;
        u.push(10.0);
        t.merge(&u);
        assert_eq!((t.count, t.sum, t.max), (4, 14.5, 10.0));
    }

    #[test]
    fn blocks_come_back_in_order_for_any_thread_count() {
        let sums = |threads| {
            with_threads(Some(threads), || {
                ordered_blocks(
                    0..1000,
                    || 0u64,
                    |calls, i| {
                        *calls += 1;
                        (0..i).map(|k| 1.0 / (1.0 + k as f64)).sum::<f64>()
                    },
                )
            })
            .unwrap_or_default()
        };
        let one = sums(1);
        assert_eq!(one.len(), 1000);
        assert_eq!(one, sums(2));
        assert_eq!(one[3], 1.0 + 0.5 + 1.0 / 3.0);
    }
}
