//! The joint controllers of the simulation (docs/parallel_drive.md, "The
//! arm in motion"): independent-joint PD, PD plus the constant-inertia
//! feedforward, and computed torque, with symmetric torque limits.

use super::forward::Terms;
use super::hermite::Sample;
use super::wide::Wide;
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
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
