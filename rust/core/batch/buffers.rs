//! Output buffers: size checks, and zeroed allocation that fails cleanly.

use rayon::prelude::*;

use crate::core::error::{Error, Result};

/// Checks that `buf` holds `width` values for each of `rows` rows.
pub fn check_len<T>(argument: &'static str, buf: &[T], rows: usize, width: usize) -> Result<()> {
    if rows.checked_mul(width) == Some(buf.len()) {
        Ok(())
    } else {
        Err(Error::Shape {
            argument,
            expected: format!("{} values ({rows} x {width})", rows.saturating_mul(width)),
            got: format!("{} values", buf.len()),
        })
    }
}

/// `n` default values (zeros), written in parallel on the current rayon
/// pool; [`Error::OutOfMemory`] instead of an allocator abort when the
/// memory cannot be had. Call it inside [`super::pool::with_threads`]:
/// outside a pool rayon would start (or panic starting) its global pool.
///
/// `vec![0; n]` would ask the allocator for zeroed memory; once large blocks
/// have been freed and come back from the heap, that is a `memset` on the
/// calling thread, which left one of two cores idle for a tenth of a grid.
/// Writing the zeros from the workers also takes the first-touch page
/// faults in parallel. (Transparent huge pages were tried too: fewer page
/// faults on 10⁶-pose grids, but 10⁷–10⁸-pose grids ran two to three times
/// slower through compaction, so they are not requested.)
pub fn zeroed<T: Clone + Default + Send + Sync>(what: &'static str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| Error::OutOfMemory {
        what,
        bytes: (n as u128) * std::mem::size_of::<T>() as u128,
    })?;
    v.par_extend(rayon::iter::repeat_n(T::default(), n));
    Ok(v)
}

/// [`zeroed`] if `on`, else `None`.
pub fn zeroed_if<T: Clone + Default + Send + Sync>(
    on: bool,
    what: &'static str,
    n: usize,
) -> Result<Option<Vec<T>>> {
    on.then(|| zeroed(what, n)).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_are_checked_and_huge_buffers_fail_cleanly() {
        assert!(check_len("x", &[0.0; 6], 2, 3).is_ok());
        assert!(matches!(
            check_len("x", &[0.0; 6], 3, 3),
            Err(Error::Shape { argument: "x", .. })
        ));
        assert!(check_len("x", &[0u8; 0], usize::MAX, 2).is_err());
        assert_eq!(zeroed::<f64>("v", 3), Ok(vec![0.0; 3]));
        assert_eq!(zeroed_if::<bool>(false, "v", 3), Ok(None));
        assert!(matches!(
            zeroed::<f64>("huge", usize::MAX / 8),
            Err(Error::OutOfMemory { what: "huge", .. })
        ));
    }
}
