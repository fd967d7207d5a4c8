//! Batched, parallel evaluation of either arm over slices of joint states,
//! written into a caller-owned row-major buffer (NumPy's layout).

use nalgebra::{SMatrix, SVector};

use super::arm3::Arm3;
use super::six_axis::{SixAxisArm, DOF6};
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::{dispatch, Kernel};
use crate::core::numerics::real::Pack;

/// The dynamics of an arm with `N` joints, one sample at a time.
pub trait Model<const N: usize>: Sync {
    /// D(q) (kg·m²).
    fn mass_matrix(&self, q: &[f64; N]) -> SMatrix<f64, N, N>;
    /// The Christoffel-symbol Coriolis matrix C(q, q̇) (N·m·s).
    fn coriolis(&self, q: &[f64; N], qd: &[f64; N]) -> SMatrix<f64, N, N>;
    /// ∂P/∂q (N·m).
    fn gravity(&self, q: &[f64; N]) -> SVector<f64, N>;
    /// P(q) (J).
    fn potential_energy(&self, q: &[f64; N]) -> f64;
    /// `D q̈ + C q̇ + ∂P/∂q` (N·m).
    fn inverse_dynamics(&self, q: &[f64; N], qd: &[f64; N], qdd: &[f64; N]) -> [f64; N];
    /// [`Model::inverse_dynamics`] of every sample into `out` (`N` values per
    /// sample, row-major), for finite inputs of one length.
    fn inverse_dynamics_rows(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        qdd: &[[f64; N]],
        out: &mut [f64],
    ) {
        for (((o, q), qd), qdd) in out.chunks_exact_mut(N).zip(q).zip(qd).zip(qdd) {
            o.copy_from_slice(&self.inverse_dynamics(q, qd, qdd));
        }
    }
}

impl Model<3> for Arm3 {
    fn mass_matrix(&self, q: &[f64; 3]) -> SMatrix<f64, 3, 3> {
        Arm3::mass_matrix(self, q)
    }
    fn coriolis(&self, q: &[f64; 3], qd: &[f64; 3]) -> SMatrix<f64, 3, 3> {
        Arm3::coriolis(self, q, qd)
    }
    fn gravity(&self, q: &[f64; 3]) -> SVector<f64, 3> {
        Arm3::gravity(self, q)
    }
    fn potential_energy(&self, q: &[f64; 3]) -> f64 {
        Arm3::potential_energy(self, q)
    }
    #[inline(always)]
    fn inverse_dynamics(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 3] {
        Arm3::inverse_dynamics(self, q, qd, qdd)
    }
    #[inline(always)]
    fn inverse_dynamics_rows(
        &self,
        q: &[[f64; 3]],
        qd: &[[f64; 3]],
        qdd: &[[f64; 3]],
        out: &mut [f64],
    ) {
        Arm3::inverse_dynamics_rows(self, q, qd, qdd, out)
    }
}

impl Model<DOF6> for SixAxisArm {
    fn mass_matrix(&self, q: &[f64; 6]) -> SMatrix<f64, 6, 6> {
        SixAxisArm::mass_matrix(self, q)
    }
    fn coriolis(&self, q: &[f64; 6], qd: &[f64; 6]) -> SMatrix<f64, 6, 6> {
        SixAxisArm::coriolis(self, q, qd)
    }
    fn gravity(&self, q: &[f64; 6]) -> SVector<f64, 6> {
        SixAxisArm::gravity(self, q)
    }
    fn potential_energy(&self, q: &[f64; 6]) -> f64 {
        SixAxisArm::potential_energy(self, q)
    }
    fn inverse_dynamics(&self, q: &[f64; 6], qd: &[f64; 6], qdd: &[f64; 6]) -> [f64; 6] {
        SixAxisArm::inverse_dynamics(self, q, qd, qdd)
    }
}

/// What to evaluate, with the inputs it takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// D(q): `N × N` per sample, from `q`.
    MassMatrix,
    /// C(q, q̇): `N × N` per sample, from `q`, `qd`.
    Coriolis,
    /// ∂P/∂q: `N` per sample, from `q`.
    Gravity,
    /// P(q): one value per sample, from `q`.
    PotentialEnergy,
    /// τ: `N` per sample, from `q`, `qd`, `qdd`.
    InverseDynamics,
}

/// Names of the inputs, in order.
pub const INPUTS: [&str; 3] = ["q", "qd", "qdd"];

impl Choice for Quantity {
    const ARGUMENT: &'static str = "quantity";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("mass_matrix", Quantity::MassMatrix),
        ("coriolis", Quantity::Coriolis),
        ("gravity", Quantity::Gravity),
        ("potential_energy", Quantity::PotentialEnergy),
        ("inverse_dynamics", Quantity::InverseDynamics),
    ];
}

impl Quantity {
    /// How many of `q`, `qd`, `qdd` it takes.
    pub const fn inputs(self) -> usize {
        match self {
            Quantity::MassMatrix | Quantity::Gravity | Quantity::PotentialEnergy => 1,
            Quantity::Coriolis => 2,
            Quantity::InverseDynamics => 3,
        }
    }

    /// Output values per sample for `n` joints.
    pub const fn width(self, n: usize) -> usize {
        match self {
            Quantity::MassMatrix | Quantity::Coriolis => n * n,
            Quantity::Gravity | Quantity::InverseDynamics => n,
            Quantity::PotentialEnergy => 1,
        }
    }
}

struct Out<'a> {
    buf: &'a mut [f64],
    width: usize,
}

impl Rows for Out<'_> {
    fn rows(&self) -> usize {
        self.buf.len() / self.width
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (a, b) = self.buf.split_at_mut(row * self.width);
        (
            Out {
                buf: a,
                width: self.width,
            },
            Out {
                buf: b,
                width: self.width,
            },
        )
    }
}

/// The first non-finite input value, by row and then in the order `q`,
/// `qd`, `qdd`, of rows `first..` of `inputs`, as an error.
fn check_finite<const N: usize>(first: usize, inputs: [&[[f64; N]]; 3]) -> Result<()> {
    let finite = |row: &[f64; N]| row.iter().all(|v| v.is_finite());
    let bad_row = inputs
        .iter()
        .filter_map(|x| x.iter().position(|r| !finite(r)))
        .min();
    let Some(row) = bad_row else {
        return Ok(());
    };
    for (argument, x) in INPUTS.iter().zip(inputs) {
        if let Some(k) = x
            .get(row)
            .and_then(|r| r.iter().position(|v| !v.is_finite()))
        {
            return Err(Error::NonFinite {
                argument,
                index: (first + row) * N + k,
                value: x[row][k],
            });
        }
    }
    Ok(())
}

#[inline(always)]
fn write_matrix<const N: usize>(m: &SMatrix<f64, N, N>, out: &mut [f64]) {
    for (k, o) in out.iter_mut().enumerate() {
        *o = m[(k / N, k % N)];
    }
}

/// Evaluates `quantity` of `model` for every sample: `inputs` holds `q`
/// (and `qd`, `qdd` as the quantity needs), all of one length `n`; `out`
/// holds `n × quantity.width(N)` values, row-major. Non-finite inputs are an
/// error naming the input and the flat element index (the lowest row wins).
/// Runs on the current rayon pool, in chunks of `chunk` samples.
pub fn evaluate<const N: usize, M: Model<N>>(
    model: &M,
    quantity: Quantity,
    inputs: &[&[[f64; N]]],
    out: &mut [f64],
    chunk: usize,
) -> Result<()> {
    let needed = quantity.inputs();
    if inputs.len() != needed {
        return Err(Error::Invalid {
            argument: "inputs",
            message: format!("{quantity:?} takes {needed} inputs, got {}", inputs.len()),
        });
    }
    let n = inputs[0].len();
    for (name, x) in INPUTS.iter().zip(inputs) {
        check_len(name, x, n, 1)?;
    }
    let width = quantity.width(N);
    check_len("out", out, n, width)?;
    if width == 0 || n == 0 {
        return Ok(());
    }
    let empty: &[[f64; N]] = &[];
    let q = inputs[0];
    let qd = inputs.get(1).copied().unwrap_or(empty);
    let qdd = inputs.get(2).copied().unwrap_or(empty);
    for_each_chunk(Out { buf: out, width }, chunk, &|first, o: Out<'_>| {
        let rows = first..first + o.rows();
        let (q, qd, qdd) = (&q[rows.clone()], part(qd, &rows), part(qdd, &rows));
        check_finite(first, [q, qd, qdd])?;
        dispatch(Chunk {
            model,
            quantity,
            q,
            qd,
            qdd,
            out: o.buf,
            width,
        });
        Ok(())
    })
}

/// One chunk of [`evaluate`], run on the widest lanes the CPU has (the
/// closed-form 3-DOF kernel vectorises its blocks there).
struct Chunk<'a, const N: usize, M> {
    model: &'a M,
    quantity: Quantity,
    q: &'a [[f64; N]],
    qd: &'a [[f64; N]],
    qdd: &'a [[f64; N]],
    out: &'a mut [f64],
    width: usize,
}

impl<const N: usize, M: Model<N>> Kernel for Chunk<'_, N, M> {
    type Output = ();
    #[inline(always)]
    fn run<P: Pack>(self) {
        let Chunk {
            model,
            quantity,
            q,
            qd,
            qdd,
            out,
            width,
        } = self;
        if quantity == Quantity::InverseDynamics {
            model.inverse_dynamics_rows(q, qd, qdd, out);
            return;
        }
        for (k, row) in out.chunks_exact_mut(width).enumerate() {
            match quantity {
                Quantity::MassMatrix => write_matrix(&model.mass_matrix(&q[k]), row),
                Quantity::Coriolis => write_matrix(&model.coriolis(&q[k], &qd[k]), row),
                Quantity::Gravity => row.copy_from_slice(model.gravity(&q[k]).as_slice()),
                Quantity::PotentialEnergy => row[0] = model.potential_energy(&q[k]),
                Quantity::InverseDynamics => {
                    row.copy_from_slice(&model.inverse_dynamics(&q[k], &qd[k], &qdd[k]))
                }
            }
        }
    }
}

/// Rows `rows` of an input, or nothing for an input the quantity lacks.
fn part<'a, const N: usize>(x: &'a [[f64; N]], rows: &std::ops::Range<usize>) -> &'a [[f64; N]] {
    x.get(rows.clone()).unwrap_or(&[])
}
