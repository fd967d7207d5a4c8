//! One run-time choice of instruction set for every batched kernel.
//!
//! A kernel is a value implementing [`Kernel`]: its `run::<P>` is written
//! once over a lane type `P: Pack` and [`dispatch`] calls it with the widest
//! lanes the CPU supports, from a function compiled for that instruction
//! set (the pattern of `pulp::WithSimd` in faer), or with the path the
//! environment variable [`ISA_ENV`] (`CASING_ISA`) forces, so that every path
//! can be tested and benchmarked on one machine. Batches call it once per
//! chunk, so the feature check is amortised over thousands of rows.
//!
//! Every path performs the same IEEE-754 operations in the same order (no
//! fused multiply-add is ever formed), so results are bitwise identical
//! whichever path runs; the tests check this for each kernel on every path
//! the test machine has.

use super::real::{Lanes, Pack};
#[cfg(target_arch = "x86_64")]
use super::simd::{F64x16, F64x4};

/// A computation over lanes of `P`, run by [`dispatch`].
///
/// `run` must be `#[inline(always)]` (and so must everything it calls on the
/// hot path): the instruction set reaches the arithmetic only through
/// inlining into the function [`dispatch`] compiled for it.
pub trait Kernel {
    /// What the kernel returns.
    type Output;
    /// Runs the kernel with lanes of `P`.
    fn run<P: Pack>(self) -> Self::Output;
}

/// An instruction-set path of [`dispatch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Isa {
    /// AVX-512F, two blocks of eight `f64` lanes (16 lanes).
    Avx512,
    /// AVX2 with FMA available (most laptops and AMD machines), four `f64`
    /// lanes. No multiply-add is formed, so results are those of the others.
    Avx2,
    /// Portable Rust, four `f64` lanes left to the compiler (any CPU,
    /// aarch64 included).
    Portable,
}

/// The environment variable that forces a path: `avx512`, `avx2` or
/// `portable`, read once, at the first batched call (the Python module reads
/// it at import and warns when it cannot be honoured). A path this CPU
/// lacks, or any other value, is ignored here (the widest supported path
/// runs).
pub const ISA_ENV: &str = "CASING_ISA";

impl Isa {
    /// Every path, widest first.
    pub const ALL: [Isa; 3] = [Isa::Avx512, Isa::Avx2, Isa::Portable];

    /// The path's name, as [`ISA_ENV`] spells it.
    pub const fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Portable => "portable",
        }
    }

    /// The path named `name` (as [`Isa::name`]), if any.
    pub fn from_name(name: &str) -> Option<Isa> {
        Isa::ALL.into_iter().find(|isa| isa.name() == name)
    }

    /// True when this CPU can run the path.
    pub fn supported(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Isa::Avx512 | Isa::Avx2 => false,
            Isa::Portable => true,
        }
    }

    /// The path [`dispatch`] runs: the one [`ISA_ENV`] names if this CPU
    /// supports it, else [`Isa::detected`]. Decided once per process.
    pub fn active() -> Isa {
        static ACTIVE: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *ACTIVE.get_or_init(|| Isa::chosen(std::env::var(ISA_ENV).ok().as_deref()))
    }

    /// The path for a value of [`ISA_ENV`] (`None`: unset).
    fn chosen(env: Option<&str>) -> Isa {
        match env.and_then(Isa::from_name) {
            Some(isa) if isa.supported() => isa,
            _ => Isa::detected(),
        }
    }

    /// The widest path this CPU supports.
    pub fn detected() -> Isa {
        Isa::ALL
            .into_iter()
            .find(|isa| isa.supported())
            .unwrap_or(Isa::Portable)
    }

    /// Lanes per block on this path.
    pub const fn lanes(self) -> usize {
        match self {
            Isa::Avx512 => 16,
            Isa::Avx2 | Isa::Portable => 4,
        }
    }
}

/// The most lanes any path uses: a kernel's scratch arrays can be this long.
pub const MAX_LANES: usize = 16;

/// Runs `kernel` on the widest path this CPU supports (or the one
/// [`ISA_ENV`] forces).
#[inline]
pub fn dispatch<K: Kernel>(kernel: K) -> K::Output {
    // SAFETY: `active()` only returns paths this CPU supports.
    unsafe { run_supported(Isa::active(), kernel) }
}

/// Runs `kernel` on path `isa`, or gives it back if this CPU lacks it.
pub fn run_on<K: Kernel>(isa: Isa, kernel: K) -> Result<K::Output, K> {
    if !isa.supported() {
        return Err(kernel);
    }
    // SAFETY: checked just above.
    Ok(unsafe { run_supported(isa, kernel) })
}

/// Runs `kernel` on path `isa`. Each path's copy of the kernel is compiled
/// once, here: [`dispatch`] and [`run_on`] both come through this function,
/// so neither carries a second inlined copy of the portable path (which
/// was a fifth of the library's machine code and of its build time).
///
/// # Safety
///
/// This CPU must support `isa` ([`Isa::supported`]).
#[inline(never)]
unsafe fn run_supported<K: Kernel>(isa: Isa, kernel: K) -> K::Output {
    match isa {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX-512F is supported (the caller's contract).
        Isa::Avx512 => unsafe { avx512(kernel) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX2 and FMA are supported (the caller's contract).
        Isa::Avx2 => unsafe { avx2(kernel) },
        _ => portable(kernel),
    }
}

/// The portable path: four lanes in plain Rust.
#[inline(never)]
fn portable<K: Kernel>(kernel: K) -> K::Output {
    kernel.run::<Lanes<4>>()
}

/// AVX-512: two blocks of eight lanes in flight give the divider's long
/// dependency chains (square roots and divisions of the Jacobi rotations)
/// independent work to overlap.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn avx512<K: Kernel>(kernel: K) -> K::Output {
    kernel.run::<F64x16>()
}

/// AVX2: one block of four lanes. Two in flight (as for AVX-512) were 3–4 %
/// slower here: sixteen ymm registers do not hold two blocks' Jacobi state,
/// and the spills cost more than the overlap gains.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn avx2<K: Kernel>(kernel: K) -> K::Output {
    kernel.run::<F64x4>()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Width;
    impl Kernel for Width {
        type Output = usize;
        #[inline(always)]
        fn run<P: Pack>(self) -> usize {
            P::splat(1.0).store().as_ref().len()
        }
    }

    #[test]
    fn paths_report_their_lanes_and_refuse_when_unsupported() {
        for isa in Isa::ALL {
            match run_on(isa, Width) {
                Ok(w) => {
                    assert!(isa.supported());
                    assert_eq!(w, isa.lanes());
                    assert!(w <= MAX_LANES);
                }
                Err(_) => assert!(!isa.supported()),
            }
        }
        assert!(Isa::Portable.supported());
        assert_eq!(dispatch(Width), Isa::active().lanes());
    }

    #[test]
    fn the_environment_forces_a_supported_path() {
        for isa in Isa::ALL {
            assert_eq!(Isa::from_name(isa.name()), Some(isa));
            let want = if isa.supported() {
                isa
            } else {
                Isa::detected()
            };
            assert_eq!(Isa::chosen(Some(isa.name())), want);
        }
        assert_eq!(Isa::chosen(None), Isa::detected());
        assert_eq!(Isa::chosen(Some("AVX512 ")), Isa::detected());
        assert_eq!(Isa::chosen(Some("portable")), Isa::Portable);
    }
}
