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
use super::forward::Terms;
use super::hermite::Sample;
use super::rk4::{weights, Chunk, Sim};
use super::wide::{Wide, LANES};
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::dispatch;
use crate::core::numerics::real::Mask;

/// The joint controller. With `e = q_d − q`, gains `Kp`, `Kd` (N·m/rad,
/// N·m·s/rad, per joint) and the arm's constant (linearised) inertias J:
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Controller {
    /// `τ = J q̈_d + Kp e + Kd ė`: independent-joint PD plus the
    /// constant-inertia feedforward the linearised design is made for.
    PdFf,
    /// `τ = Kp e + Kd ė`: independent-joint PD.
    Pd,
    /// `τ = D(q) (q̈_d + J⁻¹ (Kp e + Kd ė)) + C(q, q̇) q̇ + ∂P/∂q`: the full
    /// model. The gains are scaled by J⁻¹ so that one set of gains gives
    /// every controller the same nominal error dynamics
    /// `J ë + Kd ė + Kp e = 0`, which computed torque achieves exactly.
    ComputedTorque,
}

impl Choice for Controller {
    const ARGUMENT: &'static str = "controller";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("pd+ff", Controller::PdFf),
        ("pd", Controller::Pd),
        ("computed_torque", Controller::ComputedTorque),
    ];
}

/// A controller with its gains, the arm's constant inertias and the
/// actuator torque limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control<const N: usize> {
    kind: Controller,
    kp: [f64; N],
    kd: [f64; N],
    inertia: [f64; N],
    tau_max: [f64; N],
}

/// Checks that every element of `values` is finite (or `+inf` where
/// `infinite_ok`) and at least `min` (strictly above it where `strict`).
fn check_each(
    argument: &'static str,
    values: &[f64],
    min: f64,
    strict: bool,
    infinite_ok: bool,
    what: &str,
) -> Result<()> {
    for (index, &value) in values.iter().enumerate() {
        let infinite = value == f64::INFINITY && infinite_ok;
        if !value.is_finite() && !infinite {
            return Err(Error::NonFinite {
                argument,
                index,
                value,
            });
        }
        if value < min || (strict && value == min) {
            return Err(Error::Invalid {
                argument,
                message: format!("element {index} is {value}; {what}"),
            });
        }
    }
    Ok(())
}

impl<const N: usize> Control<N> {
    /// A controller of `kind` with gains `kp`, `kd` (finite, `>= 0`), the
    /// arm's constant inertias `inertia` (positive, for the feedforward and
    /// computed torque) and symmetric torque limits `tau_max` (`> 0`;
    /// `+inf`: none).
    pub fn new(
        kind: Controller,
        kp: [f64; N],
        kd: [f64; N],
        inertia: [f64; N],
        tau_max: [f64; N],
    ) -> Result<Self> {
        check_each("kp", &kp, 0.0, false, false, "gains must be >= 0")?;
        check_each("kd", &kd, 0.0, false, false, "gains must be >= 0")?;
        let limit = "torque limits must be > 0 (inf: no limit)";
        check_each("tau_max", &tau_max, 0.0, true, true, limit)?;
        if kind != Controller::Pd {
            if let Some(j) = inertia.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(Error::Invalid {
                    argument: "controller",
                    message: format!(
                        "'{}' uses the arm's constant inertias (linearized_inertias), which \
                         must be positive; joint {} has {}",
                        kind.name(),
                        j + 1,
                        inertia[j]
                    ),
                });
            }
        }
        Ok(Control {
            kind,
            kp,
            kd,
            inertia,
            tau_max,
        })
    }

    /// The clipped torque at state `(q, v)` with model terms `terms`
    /// tracking `r`, and where each joint hit its limit.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // i indexes the joints of every array
    pub fn torque<T: Wide>(
        &self,
        terms: &Terms<N, T>,
        q: &[T; N],
        v: &[T; N],
        r: &Sample<N, T>,
    ) -> ([T; N], [T::Mask; N]) {
        let mut tau = [T::splat(0.0); N];
        for i in 0..N {
            tau[i] =
                T::splat(self.kp[i]) * (r.q[i] - q[i]) + T::splat(self.kd[i]) * (r.v[i] - v[i]);
        }
        match self.kind {
            Controller::Pd => {}
            Controller::PdFf => {
                for i in 0..N {
                    tau[i] = tau[i] + T::splat(self.inertia[i]) * r.a[i];
                }
            }
            Controller::ComputedTorque => {
                let mut u = [T::splat(0.0); N];
                for i in 0..N {
                    u[i] = r.a[i] + tau[i] / T::splat(self.inertia[i]);
                }
                tau = terms.torque(&u);
            }
        }
        let mut clipped = [<T::Mask as Mask>::splat(false); N];
        for i in 0..N {
            let (max, min) = (T::splat(self.tau_max[i]), T::splat(-self.tau_max[i]));
            let (above, below) = (max.lt(tau[i]), tau[i].lt(min));
            tau[i] = T::select(above, max, T::select(below, min, tau[i]));
            clipped[i] = above | below;
        }
        (tau, clipped)
    }
}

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

/// Output buffers of [`simulate`] for `B` trajectories of `samples`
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
