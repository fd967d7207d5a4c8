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

    /// The principal moments `(I_a, I_t1, I_t2)` of every link about its
    /// centre of mass (kg·m²). For links 2 and 3 the table's moments are
    /// about O; the centre of mass lies on the link axis, so by the
    /// parallel-axis theorem their moments about it are `I_a`, `I_t1 − m ρ²`
    /// and `I_t2 − m ρ²`.
    pub fn com_moments(&self) -> [[f64; 3]; L] {
        let mut out = [[0.0; 3]; L];
        for (row, (link, o)) in self.links.iter().zip(out.iter_mut()).enumerate() {
            let shift = about_o_shift(row, link);
            *o = [link.ia, link.it1 - shift, link.it2 - shift];
        }
        out
    }

    /// Margins of the rigid-body triangle inequalities of every link about
    /// its centre of mass, in the order of [`TRIANGLES`]:
    /// `I_t1 + I_t2 − I_a`, `I_a + I_t2 − I_t1`, `I_a + I_t1 − I_t2` (kg·m²).
    /// A rigid body has all three non-negative (which makes its moments
    /// non-negative too: any two of them sum to twice a moment).
    pub fn triangle_margins(&self) -> [[f64; 3]; L] {
        self.com_moments()
            .map(|[a, t1, t2]| [t1 + t2 - a, a + t2 - t1, a + t1 - t2])
    }

    /// The triangle inequalities that fail, by link row and inequality
    /// (the index into [`TRIANGLES`]), with the amount by which each fails
    /// (kg·m², positive). Rounding of the parallel-axis shift (`1e-12` of
    /// the link's moments) does not count.
    pub fn physical_violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        for (row, (moments, margins)) in self
            .com_moments()
            .iter()
            .zip(self.triangle_margins())
            .enumerate()
        {
            let slack = rounding_slack(moments);
            for (inequality, &m) in margins.iter().enumerate() {
                if m < -slack {
                    out.push(Violation {
                        row,
                        inequality,
                        amount: -m,
                    });
                }
            }
        }
        out
    }

    /// Links whose moments cannot belong to a rigid body, as messages: the
    /// moments about the centre of mass ([`Self::com_moments`]) that are
    /// negative or break a triangle inequality `I_i <= I_j + I_k`.
    pub fn non_physical_links(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (row, (link, moments)) in self.links.iter().zip(self.com_moments()).enumerate() {
            let n = link_number(row);
            let shift = about_o_shift(row, link);
            let slack = rounding_slack(&moments);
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
                let frame = if is_about_o(row) {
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

/// The rigid-body triangle inequalities about the centre of mass, in the
/// order of [`Params::triangle_margins`].
pub const TRIANGLES: [&str; 3] = [
    "I_a <= I_t1 + I_t2",
    "I_t1 <= I_a + I_t2",
    "I_t2 <= I_a + I_t1",
];

/// A triangle inequality that a link's moments about its centre of mass
/// break ([`Params::physical_violations`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Table row (link `row + 2`).
    pub row: usize,
    /// Index into [`TRIANGLES`].
    pub inequality: usize,
    /// By how much it fails (kg·m², positive).
    pub amount: f64,
}

/// Whether table row `row`'s moments are about O (links 2 and 3).
const fn is_about_o(row: usize) -> bool {
    row < 2
}

/// `m ρ²` for links 2 and 3 (moments about O), else 0.
fn about_o_shift(row: usize, link: &Link) -> f64 {
    if is_about_o(row) {
        link.m * link.rho * link.rho
    } else {
        0.0
    }
}

/// Rounding of the parallel-axis shift must not count as a violation.
fn rounding_slack(moments: &[f64; 3]) -> f64 {
    1e-12 * moments.iter().map(|x| x.abs()).sum::<f64>()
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
