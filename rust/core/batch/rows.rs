//! Splitting a batch of rows across rayon workers.
//!
//! A batch is a set of output buffers with the same number of rows (poses).
//! [`for_each_chunk`] splits them in halves with `rayon::join` until chunks
//! have at most `chunk` rows, and runs the kernel on each. Kernels are pure
//! per row, so results do not depend on `chunk` or on the thread count; when
//! several chunks fail, the error of the lowest row wins, so errors do not
//! either.

use crate::core::error::Result;

/// Rows per chunk when the caller does not choose (about 0.1–1 ms of work).
pub const DEFAULT_CHUNK: usize = 4096;

/// Output buffers that can be cut at a row boundary.
pub trait Rows: Send + Sized {
    /// Number of rows.
    fn rows(&self) -> usize;
    /// Splits into rows `[0, row)` and `[row, rows)`.
    fn split_at_row(self, row: usize) -> (Self, Self);
}

/// Runs `kernel(first_row, chunk)` on chunks of at most `chunk` rows, in
/// parallel. Returns the error of the lowest failing row, if any.
pub fn for_each_chunk<O, F>(out: O, chunk: usize, kernel: &F) -> Result<()>
where
    O: Rows,
    F: Fn(usize, O) -> Result<()> + Sync,
{
    split(out, 0, chunk.max(1), kernel)
}

fn split<O, F>(out: O, first: usize, chunk: usize, kernel: &F) -> Result<()>
where
    O: Rows,
    F: Fn(usize, O) -> Result<()> + Sync,
{
    let rows = out.rows();
    if rows <= chunk {
        return kernel(first, out);
    }
    // Cut at a multiple of `chunk`, so chunk boundaries are the same
    // whatever the recursion order.
    let mid = rows.div_ceil(chunk) / 2 * chunk;
    let (left, right) = out.split_at_row(mid);
    let (a, b) = rayon::join(
        || split(left, first, chunk, kernel),
        || split(right, first + mid, chunk, kernel),
    );
    a.and(b)
}

/// The two halves of an optional buffer cut at `at`.
pub type Halves<'a, T> = (Option<&'a mut [T]>, Option<&'a mut [T]>);

/// Cuts an optional buffer at element `at` (both halves `None` if it is).
pub fn split_opt<T>(buf: Option<&mut [T]>, at: usize) -> Halves<'_, T> {
    match buf {
        Some(b) => {
            let (x, y) = b.split_at_mut(at);
            (Some(x), Some(y))
        }
        None => (None, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::error::Error;

    struct Buf<'a>(&'a mut [usize]);
    impl Rows for Buf<'_> {
        fn rows(&self) -> usize {
            self.0.len()
        }
        fn split_at_row(self, row: usize) -> (Self, Self) {
            let (a, b) = self.0.split_at_mut(row);
            (Buf(a), Buf(b))
        }
    }

    #[test]
    fn every_row_once_and_lowest_error_wins() {
        for chunk in [1, 3, 7, 100, 1000] {
            let mut v = vec![0usize; 257];
            let r = for_each_chunk(Buf(&mut v), chunk, &|first, b: Buf<'_>| {
                for (k, x) in b.0.iter_mut().enumerate() {
                    *x = first + k;
                }
                if first <= 200 && 200 < first + b.0.len() || first <= 50 && 50 < first + b.0.len()
                {
                    return Err(Error::Invalid {
                        argument: "row",
                        message: format!("{first}"),
                    });
                }
                Ok(())
            });
            assert!(v.iter().enumerate().all(|(i, &x)| i == x), "chunk {chunk}");
            let first_bad = 50 / chunk * chunk;
            assert_eq!(
                r,
                Err(Error::Invalid {
                    argument: "row",
                    message: format!("{first_bad}")
                })
            );
        }
    }
}
