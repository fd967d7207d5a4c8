//! Batching, shared by every machine and knowing none of them: cutting
//! row-major buffers into chunks for rayon workers ([`rows`]), thread pools
//! of a chosen size ([`pool`]), output buffers ([`buffers`]), ranges and
//! min–max normalisation over a batch ([`range`]), and streamed reductions
//! whose sums do not depend on the scheduling ([`reduce`]).
//!
//! Kernels are pure per row and chunk boundaries do not depend on the
//! scheduling, so results are the same bits for any chunk size and thread
//! count; when several chunks fail, the error of the lowest row wins.

#[cfg(test)]
pub(crate) mod alloc_count;
pub mod buffers;
pub mod normalize;
pub mod pool;
pub mod range;
pub mod reduce;
pub mod rows;
