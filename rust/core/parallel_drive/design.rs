//! The paper's design conditions: residuals, mass balancing, and the
//! constant inertias of the linearised (3-DOF) and simplified (six-axis)
//! dynamics.
//!
//! Residuals are `left − right` of each condition as printed (docs/parallel_drive.md:
//! in its convention they hold as printed), so a zero residual means the
//! condition holds. Units: kg·m² for inertia conditions, kg·m for mass
//! balance, m for (25) and (26).

use super::params::{Link, Params};
use crate::core::error::{Error, Result};

/// One design condition's residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// The condition, by equation number (`"eq9"`, …) or name.
    pub name: &'static str,
    /// `left − right` (see `unit`).
    pub value: f64,
    /// `"kg*m^2"`, `"kg*m"` or `"m"`.
    pub unit: &'static str,
}

const INERTIA: &str = "kg*m^2";
const MOMENT: &str = "kg*m";
const LENGTH: &str = "m";

fn residual(name: &'static str, value: f64, unit: &'static str) -> Residual {
    Residual { name, value, unit }
}

/// Which centre of mass the balance keeps: `rho5` or `rho4` as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Given {
    /// Keep ρ5 (m) and solve for ρ4, ρ3, ρ2.
    Rho5(f64),
    /// Keep ρ4 (m) and solve for ρ5, ρ3, ρ2.
    Rho4(f64),
}

impl Given {
    /// The centre of mass to keep from the caller's optional `rho5` and
    /// `rho4`: at most one may be given; with neither, the arm's own ρ5
    /// (`own_rho5`) is kept.
    pub fn choose(rho5: Option<f64>, rho4: Option<f64>, own_rho5: f64) -> Result<Self> {
        match (rho5, rho4) {
            (Some(_), Some(_)) => Err(Error::Invalid {
                argument: "rho5",
                message: "give at most one of rho5 and rho4".into(),
            }),
            (Some(x), None) => Ok(Given::Rho5(x)),
            (None, Some(x)) => Ok(Given::Rho4(x)),
            (None, None) => Ok(Given::Rho5(own_rho5)),
        }
    }
}

/// Residuals of the 3-DOF conditions (9), (11), (12), (14), (15).
pub fn residuals3(p: &Params<4>) -> [Residual; 5] {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    [
        residual("eq9", -l4.m * l3.a * l4.rho + l5.m * l2.a * l5.rho, INERTIA),
        residual(
            "eq11",
            l2.it2 + l4.it2 + l4.m * l4.rho * l4.rho + l5.m * l2.a * l2.a - l2.ia - l4.ia,
            INERTIA,
        ),
        residual(
            "eq12",
            l3.it2 + l5.it2 + l4.m * l3.a * l3.a + l5.m * l5.rho * l5.rho - l3.ia - l5.ia,
            INERTIA,
        ),
        residual("eq14", l2.m * l2.rho + l4.m * l4.rho + l5.m * l2.a, MOMENT),
        residual("eq15", l3.m * l3.rho + l4.m * l3.a - l5.m * l5.rho, MOMENT),
    ]
}

/// The name and unit of every residual, 3-DOF (5) then six-axis (11), in
/// the order [`residuals3`] and [`residuals6`] return them.
pub fn residual_units() -> Vec<(&'static str, &'static str)> {
    let zero = Link::from_row([0.0; 6]);
    let three = Params {
        i1a: 0.0,
        g: 0.0,
        links: [zero; 4],
    };
    let six = Params {
        i1a: 0.0,
        g: 0.0,
        links: [zero; 7],
    };
    residuals3(&three)
        .iter()
        .chain(residuals6(&six).iter())
        .map(|r| (r.name, r.unit))
        .collect()
}

/// Mass of the wrist links 6–8 and of links 7–8.
fn wrist_masses(p: &Params<7>) -> (f64, f64) {
    let (m6, m7, m8) = (p.link(6).m, p.link(7).m, p.link(8).m);
    (m6 + m7 + m8, m7 + m8)
}

/// Residuals of the six-axis conditions (19)–(28), then `link8_axisymmetric`
/// (`I8t1 − I8t2`): the appendix writes link 8's transverse moments on
/// link 7's axes, which is right only when they are equal, since link 8
/// turns with q6 about its own axis. Without it, D depends on q6.
pub fn residuals6(p: &Params<7>) -> [Residual; 11] {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    let (l6, l7, l8) = (p.link(6), p.link(7), p.link(8));
    let (m678, m78) = wrist_masses(p);
    let m5678 = l5.m + m678;
    [
        residual("eq19", l7.it2 + l8.it2 - l7.ia - l8.ia, INERTIA),
        residual(
            "eq20",
            l6.it2 + l7.it1 + l8.it1 + l6.m * l6.rho * l6.rho + m78 * l6.a * l6.a
                - l6.ia
                - l7.ia
                - l8.ia,
            INERTIA,
        ),
        residual(
            "eq21",
            l2.it2 + l4.it2 + l4.m * l4.rho * l4.rho + m5678 * l2.a * l2.a - l2.ia - l4.ia,
            INERTIA,
        ),
        residual(
            "eq22",
            l3.it2 + l5.it2 + l4.m * l3.a * l3.a + l5.m * l5.rho * l5.rho + m678 * l5.a * l5.a
                - l3.ia
                - l5.ia,
            INERTIA,
        ),
        residual(
            "eq23",
            l5.m * l2.a * l5.rho - l4.m * l3.a * l4.rho + m678 * l2.a * l5.a,
            INERTIA,
        ),
        residual("eq24", l6.m * l6.rho + m78 * l6.a, MOMENT),
        residual("eq25", l7.rho, LENGTH),
        residual("eq26", l7.a + l8.rho, LENGTH),
        residual("eq27", l2.m * l2.rho + l4.m * l4.rho + m5678 * l2.a, MOMENT),
        residual(
            "eq28",
            l3.m * l3.rho + l4.m * l3.a - l5.m * l5.rho - m678 * l5.a,
            MOMENT,
        ),
        residual("link8_axisymmetric", l8.it1 - l8.it2, INERTIA),
    ]
}

/// `numerator / denominator`, or an error naming `argument` when the
/// denominator is zero (the condition cannot fix that centre of mass).
fn solve(argument: &'static str, what: &str, numerator: f64, denominator: f64) -> Result<f64> {
    if denominator == 0.0 {
        return Err(Error::Invalid {
            argument,
            message: format!("cannot balance: {what} is zero"),
        });
    }
    Ok(numerator / denominator)
}

fn check_given(given: Given) -> Result<()> {
    let (argument, value) = match given {
        Given::Rho5(x) => ("rho5", x),
        Given::Rho4(x) => ("rho4", x),
    };
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::NonFinite {
            argument,
            index: 0,
            value,
        })
    }
}

/// ρ4, ρ5 from the decoupling condition `m5 a2 ρ5 − m4 a3 ρ4 + extra = 0`
/// ((9) with `extra = 0`, (23) with the wrist's `(m6+m7+m8) a2 a5`).
fn decouple(
    l2: &Link,
    l3: &Link,
    l4: &Link,
    l5: &Link,
    extra: f64,
    given: Given,
) -> Result<(f64, f64)> {
    check_given(given)?;
    match given {
        Given::Rho5(rho5) => {
            let rho4 = solve("rho5", "m4*a3", l5.m * l2.a * rho5 + extra, l4.m * l3.a)?;
            Ok((rho4, rho5))
        }
        Given::Rho4(rho4) => {
            let rho5 = solve("rho4", "m5*a2", l4.m * l3.a * rho4 - extra, l5.m * l2.a)?;
            Ok((rho4, rho5))
        }
    }
}

/// The 3-DOF arm with ρ2, ρ3, ρ4 (or ρ5) solved from (9), (14), (15), as
/// in the paper's section 3: `ρ4 = m5 a2 ρ5 / (m4 a3)`,
/// `ρ2 = −(m4 ρ4 + m5 a2) / m2`, `ρ3 = (m5 ρ5 − m4 a3) / m3`.
pub fn balance3(p: &Params<4>, given: Given) -> Result<Params<4>> {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    let (rho4, rho5) = decouple(l2, l3, l4, l5, 0.0, given)?;
    let rho2 = solve("m", "m2", -(l4.m * rho4 + l5.m * l2.a), l2.m)?;
    let rho3 = solve("m", "m3", l5.m * rho5 - l4.m * l3.a, l3.m)?;
    let mut out = *p;
    for (link, rho) in out.links.iter_mut().zip([rho2, rho3, rho4, rho5]) {
        link.rho = rho;
    }
    Ok(out)
}

/// The six-axis arm with the mass-balance conditions (23)–(28) solved:
/// `ρ6 = −(m7+m8) a6 / m6`, `ρ7 = 0`, `ρ8 = −a7`, ρ4 (or ρ5) from (23),
/// ρ2 from (27), ρ3 from (28). When links 7 and 8 are massless or a6 = 0,
/// (24) holds for any ρ6 and ρ6 is kept.
pub fn balance6(p: &Params<7>, given: Given) -> Result<Params<7>> {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    let (l6, l7) = (p.link(6), p.link(7));
    let (m678, m78) = wrist_masses(p);
    let (rho4, rho5) = decouple(l2, l3, l4, l5, m678 * l2.a * l5.a, given)?;
    let rho2 = solve("m", "m2", -(l4.m * rho4 + (l5.m + m678) * l2.a), l2.m)?;
    let rho3 = solve("m", "m3", l5.m * rho5 + m678 * l5.a - l4.m * l3.a, l3.m)?;
    let rho6 = if m78 * l6.a == 0.0 {
        l6.rho
    } else {
        solve("m", "m6", -m78 * l6.a, l6.m)?
    };
    let rho = [rho2, rho3, rho4, rho5, rho6, 0.0, -l7.a];
    let mut out = *p;
    for (link, r) in out.links.iter_mut().zip(rho) {
        link.rho = r;
    }
    Ok(out)
}

/// The constants of eq. (18), the linearised joint inertias (kg·m²):
/// `I1a + Σ I_ia`, `I2t1 + I4t1 + I2a + I4a − I2t2 − I4t2`,
/// `I3t1 + I5t1 + I3a + I5a − I3t2 − I5t2`.
pub fn linearized3(p: &Params<4>) -> [f64; 3] {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    [
        p.i1a + l2.ia + l3.ia + l4.ia + l5.ia,
        l2.it1 + l4.it1 + l2.ia + l4.ia - l2.it2 - l4.it2,
        l3.it1 + l5.it1 + l3.ia + l5.ia - l3.it2 - l5.it2,
    ]
}

/// The constant diagonal of the simplified six-axis D (eq. (29), kg·m²):
/// `D11 = I1a + Σ_{2..8} I_a`, `D22` as (18), `D33 = (18)'s third + D44`,
/// `D44 = I6a + 2 I7a + 2 I8a + I6t1 − I7t1 − I8t1 − I6t2`,
/// `D55 = I7t1 + I8t1`, `D66 = I8a`. With (19)–(28) and
/// `I8t1 = I8t2` these are the diagonal of D at every q, and also
/// `D34 = D44` (the paper's `−2(…) θ̇3 θ̇4`, its θ3 being `π − q3`).
pub fn linearized6(p: &Params<7>) -> [f64; 6] {
    let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
    let (l6, l7, l8) = (p.link(6), p.link(7), p.link(8));
    let d44 = l6.ia + 2.0 * l7.ia + 2.0 * l8.ia + l6.it1 - l7.it1 - l8.it1 - l6.it2;
    [
        p.i1a + p.links.iter().map(|l| l.ia).sum::<f64>(),
        l2.it1 + l4.it1 + l2.ia + l4.ia - l2.it2 - l4.it2,
        l3.ia + l5.ia + l3.it1 + l5.it1 - l3.it2 - l5.it2 + d44,
        d44,
        l7.it1 + l8.it1,
        l8.ia,
    ]
}
