//! Thread pools of a chosen size: a bounded cache of rayon pools.

use std::sync::{Arc, Mutex};

use crate::core::error::{Error, Result};

/// The most worker threads a caller may ask for.
pub const MAX_THREADS: usize = 1024;

/// Pools kept between calls; asking for a new size when the cache is full
/// drops the least recently used pool (its threads end once idle).
pub const CACHED_POOLS: usize = 4;

/// Checks a thread count: `1..=MAX_THREADS`.
pub fn check_threads(n: usize) -> Result<usize> {
    if (1..=MAX_THREADS).contains(&n) {
        Ok(n)
    } else {
        Err(Error::Invalid {
            argument: "threads",
            message: format!("must be between 1 and {MAX_THREADS}, got {n}"),
        })
    }
}

/// Runs `f` on a rayon pool of `threads` workers (`None`: rayon's global
/// pool, sized by `RAYON_NUM_THREADS` or the number of cores).
pub fn with_threads<R: Send>(threads: Option<usize>, f: impl FnOnce() -> R + Send) -> Result<R> {
    let Some(n) = threads else {
        return Ok(f());
    };
    Ok(pool(check_threads(n)?)?.install(f))
}

fn pool(n: usize) -> Result<Arc<rayon::ThreadPool>> {
    // Most recently used last.
    static POOLS: Mutex<Vec<(usize, Arc<rayon::ThreadPool>)>> = Mutex::new(Vec::new());
    let mut pools = POOLS
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(k) = pools.iter().position(|(size, _)| *size == n) {
        let entry = pools.remove(k);
        let p = Arc::clone(&entry.1);
        pools.push(entry);
        return Ok(p);
    }
    let p = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| Error::Invalid {
            argument: "threads",
            message: format!("could not start {n} threads: {e}"),
        })?;
    let p = Arc::new(p);
    if pools.len() >= CACHED_POOLS {
        pools.remove(0);
    }
    pools.push((n, Arc::clone(&p)));
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_counts_are_bounded() {
        assert!(with_threads(Some(0), || ()).is_err());
        assert!(with_threads(Some(MAX_THREADS + 1), || ()).is_err());
        assert_eq!(with_threads(Some(2), rayon::current_num_threads), Ok(2));
        assert_eq!(with_threads(None, || 7), Ok(7));
    }

    #[test]
    fn the_cache_is_bounded() {
        for n in 1..=CACHED_POOLS + 3 {
            assert_eq!(with_threads(Some(n), rayon::current_num_threads), Ok(n));
        }
        // Sizes evicted from the cache are rebuilt on demand.
        assert_eq!(with_threads(Some(1), rayon::current_num_threads), Ok(1));
    }
}
