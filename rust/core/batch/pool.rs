//! Thread pools of a chosen size: a bounded cache of rayon pools, and the
//! default pool.
//!
//! Every batch runs on a pool built here, never on rayon's lazily built
//! global pool: rayon panics when it cannot start the global pool's threads
//! (out of memory or of processes) and never tries again, while a pool
//! built here that fails is an [`Error::NoThreads`] and is tried again on
//! the next call.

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

/// The default pool's size: `RAYON_NUM_THREADS` when it is a positive
/// integer (as rayon reads it), else the number of CPUs; at most
/// [`MAX_THREADS`].
pub fn default_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .min(MAX_THREADS)
}

/// Runs `f` on a pool of `threads` workers (`None`: the default pool of
/// [`default_threads`] workers, kept for the life of the process).
pub fn with_threads<R: Send>(threads: Option<usize>, f: impl FnOnce() -> R + Send) -> Result<R> {
    let pool = match threads {
        Some(n) => pool(check_threads(n)?)?,
        None => default_pool()?,
    };
    Ok(pool.install(f))
}

fn build(n: usize) -> Result<Arc<rayon::ThreadPool>> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map(Arc::new)
        .map_err(|e| Error::NoThreads {
            threads: n,
            message: e.to_string(),
        })
}

fn default_pool() -> Result<Arc<rayon::ThreadPool>> {
    static DEFAULT: Mutex<Option<Arc<rayon::ThreadPool>>> = Mutex::new(None);
    let mut slot = DEFAULT
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(p) = slot.as_ref() {
        return Ok(Arc::clone(p));
    }
    let p = build(default_threads())?;
    *slot = Some(Arc::clone(&p));
    Ok(p)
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
    let p = build(n)?;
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
    fn the_default_pool_has_the_default_size() {
        assert!((1..=MAX_THREADS).contains(&default_threads()));
        assert_eq!(
            with_threads(None, rayon::current_num_threads),
            Ok(default_threads())
        );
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
