//! Large zeroed output buffers.
//!
//! A grid writes up to 162 bytes per pose into fresh memory. On Linux with
//! transparent huge pages in `madvise` mode, asking for huge pages before the
//! first write turns ~40 000 page faults per 10⁶ poses into ~80.

/// Buffers smaller than this are left to the allocator as they are.
const HUGE_PAGE_THRESHOLD: usize = 4 << 20;

/// Element types whose all-zero bit pattern is a valid value.
pub trait Zeroed: Copy + Send + Sync {
    /// The zero value.
    const ZERO: Self;
}

impl Zeroed for f64 {
    const ZERO: Self = 0.0;
}

impl Zeroed for bool {
    const ZERO: Self = false;
}

/// A zeroed `Vec` of `n` elements, backed by huge pages where the OS allows.
pub fn zeroed<T: Zeroed>(n: usize) -> Vec<T> {
    // `vec![ZERO; n]` allocates with `alloc_zeroed`, which for large sizes
    // maps fresh zero pages without touching them.
    let v = vec![T::ZERO; n];
    advise_huge(&v);
    v
}

#[cfg(target_os = "linux")]
fn advise_huge<T>(v: &[T]) {
    let bytes = std::mem::size_of_val(v);
    if bytes < HUGE_PAGE_THRESHOLD {
        return;
    }
    const HUGE: usize = 2 << 20;
    let start = v.as_ptr() as usize;
    let first = start.next_multiple_of(HUGE);
    let end = (start + bytes) / HUGE * HUGE;
    if end > first {
        // SAFETY: [first, end) lies inside the allocation of `v`; MADV_HUGEPAGE
        // only changes how the kernel backs those pages, never their contents.
        // A failure (THP disabled, say) is harmless and ignored.
        unsafe {
            libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge<T>(_v: &[T]) {}

#[cfg(test)]
mod tests {
    #[test]
    fn zeroed_buffers_are_zero() {
        let v: Vec<f64> = super::zeroed(3 << 20);
        assert!(v.iter().all(|&x| x == 0.0));
        let b: Vec<bool> = super::zeroed(10);
        assert!(b.iter().all(|&x| !x));
    }
}
