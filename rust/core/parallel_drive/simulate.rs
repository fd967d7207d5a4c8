//! Closed-loop simulation of either arm (docs/parallel_drive.md, "The arm in
//! motion"): fixed-step RK4 of `q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − ∂P/∂q)` under a
//! joint controller that tracks a desired trajectory, for a batch of
//! trajectories in parallel.
//!
//! The desired trajectory is given by samples of `q_d`, `q̇_d`, `q̈_d` every
//! `step` seconds. Between samples it is the quintic Hermite interpolant of
//! those values ([`super::hermite`]): the one C² piecewise quintic with them
//! at the samples. RK4's half steps (and any substeps) read it there, so the
//! closed loop is an ODE with a well-defined right-hand side that any other
//! integrator can solve too.
//!
//! Each RK4 stage evaluates the model once ([`Model::terms_wide`]: D and
//! `C q̇ + ∂P/∂q` at the stage's state); the controller's torque is clipped
//! to the actuator limits and the acceleration solved from it
//! ([`super::rk4`], blocks of [`LANES`] trajectories side by side).

use super::batch::Model;
use super::rk4::{weights, Chunk, Sim};
use super::wide::LANES;
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::dispatch;

pub use super::control::{Control, Controller};
pub use super::trajectories::{Buffers, Grid, Outputs, Trajectories, GRID_RTOL, INPUTS};

/// Trajectories per parallel task for `trajectories` trajectories on
/// `grid`: at least four tasks per thread of the current rayon pool where
/// the batch allows, each of at most about 2¹⁶ RK4 steps, in whole blocks
/// of [`LANES`] when a task holds that many.
pub fn default_chunk(grid: &Grid, trajectories: usize) -> usize {
    let tasks = 4 * rayon::current_num_threads();
    let by_count = trajectories.div_ceil(tasks).max(1);
    let by_work = ((1usize << 16) / grid.steps().max(1)).max(1);
    let chunk = by_count.min(by_work);
    if chunk >= LANES {
        chunk / LANES * LANES
    } else {
        chunk
    }
}

/// Simulates every trajectory of `inputs` on `grid` with `model` under
/// `control`, writing `out`. Non-finite inputs are an error naming the
/// input (in [`INPUTS`] order) and its flat element index, the lowest
/// trajectory first. Runs on the current rayon pool in chunks of `chunk`
/// trajectories; results do not depend on the chunk or the thread count.
pub fn simulate<const N: usize, M: Model<N>>(
    model: &M,
    control: &Control<N>,
    grid: &Grid,
    inputs: &Trajectories<'_, N>,
    out: Outputs<'_>,
    chunk: usize,
) -> Result<()> {
    let b = inputs.q0.len();
    let t = grid.samples;
    let rows = b.checked_mul(t).ok_or(Error::Invalid {
        argument: "q_desired",
        message: "too many samples".into(),
    })?;
    for (name, x) in INPUTS.iter().zip([inputs.q, inputs.qd, inputs.qdd]) {
        check_len(name, x, rows, 1)?;
    }
    check_len("qd0", inputs.qd0, b, 1)?;
    let width = t * N;
    check_len("q", out.q, b, width)?;
    check_len("qd", out.qd, b, width)?;
    check_len("tau", out.tau, b, width)?;
    check_len("saturated", out.saturated, b, width)?;
    check_len("failed", out.failed, b, 1)?;
    if out.per_trajectory != width {
        return Err(Error::Invalid {
            argument: "out",
            message: format!("per_trajectory is {}, expected {width}", out.per_trajectory),
        });
    }
    let weights = weights(grid);
    for_each_chunk(out, chunk, &|first, out: Outputs<'_>| {
        for k in first..first + out.rows() {
            check_trajectory(inputs, k, t)?;
        }
        dispatch(Chunk {
            sim: Sim {
                model,
                control,
                grid,
                inputs,
                weights: &weights,
            },
            first,
            out,
        });
        Ok(())
    })
}

/// The first non-finite input value of trajectory `k`, as an error.
fn check_trajectory<const N: usize>(x: &Trajectories<'_, N>, k: usize, t: usize) -> Result<()> {
    let rows = k * t..(k + 1) * t;
    let parts: [(&[[f64; N]], usize); 5] = [
        (&x.q[rows.clone()], rows.start),
        (&x.qd[rows.clone()], rows.start),
        (&x.qdd[rows.clone()], rows.start),
        (&x.q0[k..=k], k),
        (&x.qd0[k..=k], k),
    ];
    for (argument, (part, first)) in INPUTS.into_iter().zip(parts) {
        for (r, row) in part.iter().enumerate() {
            if let Some(i) = row.iter().position(|v| !v.is_finite()) {
                return Err(Error::NonFinite {
                    argument,
                    index: (first + r) * N + i,
                    value: row[i],
                });
            }
        }
    }
    Ok(())
}
