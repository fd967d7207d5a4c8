//! The time grid of a simulation, the desired trajectories and initial
//! states of a batch, and the output buffers (split by trajectory).

use crate::core::batch::buffers::zeroed;
use crate::core::batch::rows::Rows;
use crate::core::error::{Error, Result};

/// Relative tolerance on the uniform spacing of the sample times, and on
/// `dt` dividing the sampling step.
pub const GRID_RTOL: f64 = 1e-6;

/// The time grid: `samples` samples `step` seconds apart, and `substeps`
/// RK4 steps of `step / substeps` between consecutive samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Number of samples (at least 2).
    pub samples: usize,
    /// Time between samples (s).
    pub step: f64,
    /// RK4 steps per sample interval (at least 1).
    pub substeps: usize,
}

impl Grid {
    /// The grid of sample times `t` (uniformly spaced, increasing; to
    /// [`GRID_RTOL`] of the step) with RK4 step `dt` (default: the sampling
    /// step; otherwise it must divide it into a whole number of steps).
    pub fn new(t: &[f64], dt: Option<f64>) -> Result<Self> {
        if t.len() < 2 {
            return Err(Error::Invalid {
                argument: "t",
                message: format!("needs at least 2 sample times, got {}", t.len()),
            });
        }
        if let Some(index) = t.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                argument: "t",
                index,
                value: t[index],
            });
        }
        let last = t.len() - 1;
        let step = (t[last] - t[0]) / last as f64;
        if step.is_nan() || step <= 0.0 {
            return Err(Error::Invalid {
                argument: "t",
                message: format!(
                    "must increase, but t[{last}] = {} <= t[0] = {}",
                    t[last], t[0]
                ),
            });
        }
        for (j, &x) in t.iter().enumerate() {
            let want = t[0] + j as f64 * step;
            if (x - want).abs() > GRID_RTOL * step {
                return Err(Error::Invalid {
                    argument: "t",
                    message: format!(
                        "must be uniformly spaced: t[{j}] = {x} but the step \
                         (t[-1] - t[0]) / {last} = {step} puts it at {want}"
                    ),
                });
            }
        }
        let substeps = match dt {
            None => 1,
            Some(dt) => {
                if !dt.is_finite() || dt <= 0.0 {
                    return Err(Error::Invalid {
                        argument: "dt",
                        message: format!("must be a positive time step, got {dt}"),
                    });
                }
                let k = (step / dt).round();
                if k < 1.0 || (k * dt - step).abs() > GRID_RTOL * step || k > u32::MAX as f64 {
                    return Err(Error::Invalid {
                        argument: "dt",
                        message: format!(
                            "{dt} does not divide the sampling step t[1] - t[0] = {step} \
                             into a whole number of RK4 steps"
                        ),
                    });
                }
                k as usize
            }
        };
        Ok(Grid {
            samples: t.len(),
            step,
            substeps,
        })
    }

    /// The RK4 step (s).
    pub fn dt(&self) -> f64 {
        self.step / self.substeps as f64
    }

    /// RK4 steps per trajectory.
    pub fn steps(&self) -> usize {
        (self.samples - 1).saturating_mul(self.substeps)
    }
}

/// The desired trajectories and initial states of a batch of `B`
/// trajectories: `q_d`, `q̇_d`, `q̈_d` hold `B × samples` rows (trajectory
/// by trajectory), `q0`, `qd0` hold `B` rows.
#[derive(Debug, Clone, Copy)]
pub struct Trajectories<'a, const N: usize> {
    /// Desired angles (rad).
    pub q: &'a [[f64; N]],
    /// Desired rates (rad/s).
    pub qd: &'a [[f64; N]],
    /// Desired accelerations (rad/s²).
    pub qdd: &'a [[f64; N]],
    /// Initial angles (rad).
    pub q0: &'a [[f64; N]],
    /// Initial rates (rad/s).
    pub qd0: &'a [[f64; N]],
}

/// Names of the inputs in [`Trajectories`] order, as errors name them.
pub const INPUTS: [&str; 5] = ["q_desired", "qd_desired", "qdd_desired", "q0", "qd0"];

/// Output buffers of [`super::simulate::simulate`] for `B` trajectories of `samples`
/// samples: `q`, `qd`, `tau` and `saturated` hold `B × samples × N` values
/// (row-major), `failed` holds `B`.
#[derive(Debug)]
pub struct Outputs<'a> {
    /// Angles at the sample times (rad).
    pub q: &'a mut [f64],
    /// Rates at the sample times (rad/s).
    pub qd: &'a mut [f64],
    /// The applied (clipped) torque at the sample times (N·m).
    pub tau: &'a mut [f64],
    /// Whether joint i's torque was clipped at sample j or at any RK4
    /// evaluation before sample j + 1.
    pub saturated: &'a mut [bool],
    /// Whether D was not positive definite at some evaluation (or the
    /// state stopped being finite); the outputs are NaN from there on.
    pub failed: &'a mut [bool],
    /// Values per trajectory (`samples × N`).
    pub per_trajectory: usize,
}

impl Rows for Outputs<'_> {
    fn rows(&self) -> usize {
        self.failed.len()
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let at = row * self.per_trajectory;
        let (q0, q1) = self.q.split_at_mut(at);
        let (v0, v1) = self.qd.split_at_mut(at);
        let (t0, t1) = self.tau.split_at_mut(at);
        let (s0, s1) = self.saturated.split_at_mut(at);
        let (f0, f1) = self.failed.split_at_mut(row);
        let per_trajectory = self.per_trajectory;
        (
            Outputs {
                q: q0,
                qd: v0,
                tau: t0,
                saturated: s0,
                failed: f0,
                per_trajectory,
            },
            Outputs {
                q: q1,
                qd: v1,
                tau: t1,
                saturated: s1,
                failed: f1,
                per_trajectory,
            },
        )
    }
}

/// Owned output buffers of a simulation, as [`Outputs`] describes them.
#[derive(Debug, Clone, PartialEq)]
pub struct Buffers {
    /// Angles (rad).
    pub q: Vec<f64>,
    /// Rates (rad/s).
    pub qd: Vec<f64>,
    /// Applied torques (N·m).
    pub tau: Vec<f64>,
    /// Clipped torques.
    pub saturated: Vec<bool>,
    /// Failed trajectories.
    pub failed: Vec<bool>,
    /// Values per trajectory (`samples × N`).
    pub per_trajectory: usize,
}

impl Buffers {
    /// Zeroed buffers for `trajectories` trajectories of `per_trajectory`
    /// values, allocated with [`zeroed`] (a batch too large to allocate is
    /// an [`Error::OutOfMemory`], not an abort).
    pub fn zeroed(trajectories: usize, per_trajectory: usize) -> Result<Self> {
        let what = "the simulation's output";
        let len = trajectories
            .checked_mul(per_trajectory)
            .ok_or(Error::OutOfMemory {
                what,
                bytes: trajectories as u128 * per_trajectory as u128 * 8,
            })?;
        Ok(Buffers {
            q: zeroed(what, len)?,
            qd: zeroed(what, len)?,
            tau: zeroed(what, len)?,
            saturated: zeroed(what, len)?,
            failed: zeroed(what, trajectories)?,
            per_trajectory,
        })
    }

    /// The buffers to write.
    pub fn outputs(&mut self) -> Outputs<'_> {
        Outputs {
            q: &mut self.q,
            qd: &mut self.qd,
            tau: &mut self.tau,
            saturated: &mut self.saturated,
            failed: &mut self.failed,
            per_trajectory: self.per_trajectory,
        }
    }
}
