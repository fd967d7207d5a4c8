//! One model for linear-actuator parallel machines (docs/model.md, "One
//! model for linear-actuator machines").
//!
//! A machine is legs (base joint `B_i`, platform joint `b_i`, stroke, rate)
//! and guides (base joints riding on a line `A + s·u`) joined to a
//! platform whose pose a task gives from `M = N` task coordinates:
//! rotation `R`, position `p`, and the twist basis `G` (`(v, ω) = G e`),
//! solving any parasitic components. One kernel ([`kernel`]) gives every
//! machine its Jacobians (`J_ω = J_b G`, `J_v = J_ω⁻¹ J_a`, `T = G J_v`)
//! and measures, generic over lanes, legs `N` and inputs `C`, and
//! monomorphised per machine through [`machine::Visit`]; batches and grids
//! ([`ops`], [`grid`]) fill named fields ([`table`]) in parallel.
//!
//! The tasks ([`tasks`]): the Stewart–Gough hexapod's six axes, the 3-RPS's
//! `(z, roll, pitch)`, and the casing oscillator's casing line. A machine
//! knows nothing of the others.

pub mod capability_fields;
pub mod forward;
pub mod frame;
pub mod grid;
pub mod guide_search;
pub mod kernel;
pub mod machine;
pub mod model;
pub mod ops;
pub mod place;
pub mod table;
pub mod tasks;

pub use machine::{Inputs, Kind, Machine};
pub use model::{Guide, Leg};

#[cfg(test)]
mod tests;
