//! Design studies (docs/model.md, "Design studies"): a design is a
//! geometry, a [`family::Family`] names its scalars, and a batch of
//! designs is evaluated over one workspace grid into the reductions of
//! [`summary`], streamed by [`sweep`].

pub mod family;
pub mod summary;
pub mod sweep;
