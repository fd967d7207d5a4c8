//! Link parameters of the parallel-drive arm: the columns of the paper's
//! Table 1, validated, plus the physical-plausibility checks that only warn.

use crate::core::error::{Error, Result};

/// The columns of a link table, in the order of the paper's Table 1:
/// `I_a`, `I_t1`, `I_t2` (kg·m²), `m` (kg), `rho`, `a` (m).
pub const COLUMNS: [&str; 6] = ["I_a", "I_t1", "I_t2", "m", "rho", "a"];

/// Standard gravity (m/s²), the default of `g`.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// One link: a row of Table 1.
///
/// Principal moments are `ia` along the link, `it1` about the joint axis
/// and `it2` in-plane transverse (docs/parallel_drive.md). For links 2 and 3 they are
/// about the shoulder O (the paper's choice), for every other link about its
/// centre of mass. `rho` places the centre of mass along the link from its
/// reference point (O for links 2 and 3, P for link 4, Q for link 5, the
/// joint at its base for the wrist links); `a` is the link length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Moment about the link axis (kg·m²).
    pub ia: f64,
    /// Moment about the joint axis (kg·m²).
    pub it1: f64,
    /// Moment about the transverse axis (kg·m²).
    pub it2: f64,
    /// Mass (kg).
    pub m: f64,
    /// Position of the centre of mass along the link (m).
    pub rho: f64,
    /// Length (m).
    pub a: f64,
}

impl Link {
    /// A link from a table row `[I_a, I_t1, I_t2, m, rho, a]`.
    pub const fn from_row(r: [f64; 6]) -> Self {
        Link {
            ia: r[0],
            it1: r[1],
            it2: r[2],
            m: r[3],
            rho: r[4],
            a: r[5],
        }
    }

    /// The table row `[I_a, I_t1, I_t2, m, rho, a]`.
    pub const fn row(&self) -> [f64; 6] {
        [self.ia, self.it1, self.it2, self.m, self.rho, self.a]
    }
}

/// The parameters shared by both arms: the joint-1 inertia, gravity and the
/// links from link 2 on (`links[0]` is link 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params<const L: usize> {
    /// Moment of inertia of joint 1 about the vertical axis (kg·m²).
    pub i1a: f64,
    /// Gravitational acceleration (m/s²), acting along −z.
    pub g: f64,
    /// Links 2, 3, … in order.
    pub links: [Link; L],
}

/// Link number (2-based, as in the paper) of table row `row`.
pub const fn link_number(row: usize) -> usize {
    row + 2
}

/// Relative tolerance of the parallelogram check `a4 = a2`.
pub const PARALLELOGRAM_RTOL: f64 = 1e-9;

impl<const L: usize> Params<L> {
    /// Validated parameters from table rows `[I_a, I_t1, I_t2, m, rho, a]`.
    ///
    /// Errors (naming the column and the row): a non-finite value; a
    /// negative moment, mass or length; a negative `i1a`; a non-finite `g`;
    /// `a4 != a2` (links 2 and 4 are opposite sides of a parallelogram).
    pub fn new(table: [[f64; 6]; L], i1a: f64, g: f64) -> Result<Self> {
        for (row, values) in table.iter().enumerate() {
            for (col, &value) in values.iter().enumerate() {
                if !value.is_finite() {
                    return Err(Error::NonFinite {
                        argument: COLUMNS[col],
                        index: row,
                        value,
                    });
                }
                // Every column but rho is a moment, a mass or a length.
                if col != 4 && value < 0.0 {
                    let what = match col {
                        0..=2 => "a principal moment of inertia",
                        3 => "a mass",
                        _ => "a length",
                    };
                    return Err(Error::Invalid {
                        argument: COLUMNS[col],
                        message: format!(
                            "element {row} (link {}) is {value}; {what} cannot be negative",
                            link_number(row)
                        ),
                    });
                }
            }
        }
        check_scalar("I1a", i1a, true)?;
        check_scalar("g", g, false)?;
        if L > 2 {
            let (a2, a4) = (table[0][5], table[2][5]);
            if (a4 - a2).abs() > PARALLELOGRAM_RTOL * a2.abs().max(a4.abs()) {
                return Err(Error::Invalid {
                    argument: "a",
                    message: format!(
                        "element 2 (link 4) is {a4} but element 0 (link 2) is {a2}; \
                         links 2 and 4 are opposite sides of a parallelogram, so a4 = a2"
                    ),
                });
            }
        }
        Ok(Params {
            i1a,
            g,
            links: table.map(Link::from_row),
        })
    }

    /// The table rows.
    pub fn table(&self) -> [[f64; 6]; L] {
        self.links.map(|l| l.row())
    }

    /// Link `n` (the paper's number, 2-based).
    #[inline(always)]
    pub const fn link(&self, n: usize) -> &Link {
        &self.links[n - 2]
    }

    /// Links whose moments cannot belong to a rigid body, as messages. For
    /// links 2 and 3 the table's moments are about O; their moments about
    /// the centre of mass are `I_t1 − m ρ²` and `I_t2 − m ρ²` (the centre of
    /// mass lies on the link axis), and those are what is checked. A body's
    /// principal moments about its centre of mass are non-negative and obey
    /// the triangle inequality `I_i <= I_j + I_k`.
    pub fn non_physical_links(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (row, link) in self.links.iter().enumerate() {
            let n = link_number(row);
            let about_o = n == 2 || n == 3;
            let shift = if about_o {
                link.m * link.rho * link.rho
            } else {
                0.0
            };
            let moments = [link.ia, link.it1 - shift, link.it2 - shift];
            let total: f64 = moments.iter().map(|x| x.abs()).sum();
            // Rounding of the shift must not count as a violation.
            let slack = 1e-12 * total;
            let mut problems = Vec::new();
            for (k, &x) in moments.iter().enumerate() {
                if x < -slack {
                    problems.push(format!("{} = {x:.4} < 0", COLUMNS[k]));
                }
            }
            for k in 0..3 {
                let (i, j, l) = (moments[k], moments[(k + 1) % 3], moments[(k + 2) % 3]);
                if i > j + l + slack {
                    problems.push(format!(
                        "{} = {i:.4} > {} + {} = {:.4}",
                        COLUMNS[k],
                        COLUMNS[(k + 1) % 3],
                        COLUMNS[(k + 2) % 3],
                        j + l
                    ));
                }
            }
            if !problems.is_empty() {
                let frame = if about_o {
                    format!(
                        "about its centre of mass (the table's moments about O less \
                         m*rho^2 = {shift:.4} kg*m^2 on I_t1 and I_t2)"
                    )
                } else {
                    "about its centre of mass".to_string()
                };
                out.push(format!(
                    "link {n}: principal moments (I_a, I_t1, I_t2) = ({:.4}, {:.4}, {:.4}) \
                     kg*m^2 {frame} are not those of a rigid body: {}",
                    moments[0],
                    moments[1],
                    moments[2],
                    problems.join(", ")
                ));
            }
        }
        out
    }
}

fn check_scalar(argument: &'static str, value: f64, non_negative: bool) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::NonFinite {
            argument,
            index: 0,
            value,
        });
    }
    if non_negative && value < 0.0 {
        return Err(Error::Invalid {
            argument,
            message: format!("must be >= 0 (a moment of inertia), got {value}"),
        });
    }
    Ok(())
}
