//! Shared numerics, used by every machine and knowing none of them:
//! lane-generic scalars ([`real`]), the run-time choice of instruction set
//! ([`dispatch`]), small dense linear algebra ([`linalg`]; the kernels' SVD
//! over a batch in [`svd_batch`]), 3-vectors
//! ([`vec3`]), a branch-free `sin_cos` ([`trig`]) and forward-mode dual
//! numbers ([`dual`]).
//!
//! The explicit SIMD lane types live in a private module: the only way to
//! run code on them is [`dispatch`], which checks the CPU first. So safe
//! code outside this crate cannot execute an instruction the CPU lacks:
//!
//! ```compile_fail,E0603
//! // Private: there is no path to the AVX-512 lane type from outside.
//! use casing::core::numerics::simd::F64x8;
//! ```
//!
//! A kernel written over [`real::Pack`] runs on the widest lanes the CPU
//! has:
//!
//! ```
//! use casing::core::numerics::dispatch::{dispatch, Kernel};
//! use casing::core::numerics::real::{Pack, Real};
//!
//! /// Square roots of `x`, one lane group at a time.
//! struct Roots<'a>(&'a mut [f64]);
//!
//! impl Kernel for Roots<'_> {
//!     type Output = ();
//!     #[inline(always)]
//!     fn run<P: Pack>(self) {
//!         let mut lanes = P::splat(0.0).store();
//!         let width = lanes.as_ref().len();
//!         for block in self.0.chunks_mut(width) {
//!             lanes.as_mut()[..block.len()].copy_from_slice(block);
//!             let r = P::load(&lanes).sqrt().store();
//!             block.copy_from_slice(&r.as_ref()[..block.len()]);
//!         }
//!     }
//! }
//!
//! let mut x = [1.0, 4.0, 9.0, 16.0, 25.0];
//! dispatch(Roots(&mut x));
//! assert_eq!(x, [1.0, 2.0, 3.0, 4.0, 5.0]);
//! ```

pub mod dispatch;
pub mod dual;
pub mod linalg;
pub mod real;
#[cfg(target_arch = "x86_64")]
mod simd;
pub mod square;
pub mod svd_batch;
pub mod trig;
pub mod vec3;
