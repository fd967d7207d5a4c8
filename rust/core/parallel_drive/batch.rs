//! Batched, parallel evaluation of either arm over slices of joint states,
//! written into a caller-owned row-major buffer (NumPy's layout).

use nalgebra::{SMatrix, SVector};

use super::arm3::Arm3;
use super::forward::Terms;
use super::six_axis::{SixAxisArm, DOF6};
use super::wide::{gather, scatter, Block, Wide, LANES};
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::{dispatch, Kernel};
use crate::core::numerics::real::{Pack, Real};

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
    /// D(q) and `h = C(q, q̇) q̇ + ∂P/∂q`, so that `τ = D q̈ + h`, of one
    /// state or of a [`Block`] of states (bitwise the same lane by lane).
    fn terms_wide<T: Wide>(&self, q: &[T; N], qd: &[T; N]) -> Terms<N, T>;
    /// [`Model::terms_wide`] of a [`Block`] of states, inline (the default)
    /// or through a dispatch of its own where the model is long to compile
    /// into every caller.
    #[inline(always)]
    fn terms_block(&self, q: &[Block; N], qd: &[Block; N]) -> Terms<N, Block> {
        self.terms_wide(q, qd)
    }
    /// [`Model::terms_wide`] of one state (compiled once, outside the
    /// instruction-set paths: it serves the samples left over from whole
    /// blocks).
    #[inline(never)]
    fn terms(&self, q: &[f64; N], qd: &[f64; N]) -> Terms<N> {
        self.terms_wide(q, qd)
    }
    /// `q̈ = D⁻¹ (τ − h)` of every sample into `out` (`N` values per
    /// sample), NaN where D is not positive definite
    /// ([`super::forward::PD_RTOL`]); [`LANES`] samples at a time.
    #[inline(always)]
    fn forward_dynamics_rows(
        &self,
        q: &[[f64; N]],
        qd: &[[f64; N]],
        tau: &[[f64; N]],
        out: &mut [f64],
    ) {
        let mut out = out.chunks_exact_mut(N * LANES);
        let mut q = q.chunks_exact(LANES);
        let mut qd = qd.chunks_exact(LANES);
        let mut tau = tau.chunks_exact(LANES);
        for (((o, q), qd), tau) in (&mut out).zip(&mut q).zip(&mut qd).zip(&mut tau) {
            let (mut a, ok) = self
                .terms_block(&gather(q), &gather(qd))
                .acceleration(&gather(tau));
            for x in a.iter_mut() {
                *x = Block::select(ok, *x, Block::splat(f64::NAN));
            }
            scatter(&a, o);
        }
        let rest = out.into_remainder().chunks_exact_mut(N);
        for (((o, q), qd), tau) in rest
            .zip(q.remainder())
            .zip(qd.remainder())
            .zip(tau.remainder())
        {
            let (a, ok) = self.terms(q, qd).acceleration(tau);
            o.copy_from_slice(&if ok { a } else { [f64::NAN; N] });
        }
    }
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
    #[inline(always)]
    fn terms_wide<T: Wide>(&self, q: &[T; 3], qd: &[T; 3]) -> Terms<3, T> {
        Arm3::terms_wide(self, q, qd)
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
    #[inline(always)]
    fn terms_wide<T: Wide>(&self, q: &[T; 6], qd: &[T; 6]) -> Terms<6, T> {
        SixAxisArm::terms_wide(self, q, qd)
    }
    /// Through its own dispatch, behind one call that is not inlined: the
    /// block kinematics are compiled once per instruction set rather than
    /// into every caller (the dispatch inlines its portable path).
    #[inline(never)]
    fn terms_block(&self, q: &[Block; 6], qd: &[Block; 6]) -> Terms<6, Block> {
        dispatch(BlockTerms { arm: self, q, qd })
    }
}

/// [`SixAxisArm::terms_wide`] of a block, as a kernel of its own.
struct BlockTerms<'a> {
    arm: &'a SixAxisArm,
    q: &'a [Block; 6],
    qd: &'a [Block; 6],
}

impl Kernel for BlockTerms<'_> {
    type Output = Terms<6, Block>;
    #[inline(always)]
    fn run<P: Pack>(self) -> Terms<6, Block> {
        self.arm.terms_wide(self.q, self.qd)
    }
}

/// The number types a kernel evaluates the model on: one state (`f64`,
/// through [`Model::terms`]) or a block of them (through
/// [`Model::terms_block`]).
pub trait Evaluate<const N: usize>: Wide {
    /// The model terms at these states.
    fn terms<M: Model<N>>(model: &M, q: &[Self; N], qd: &[Self; N]) -> Terms<N, Self>;
}

impl<const N: usize> Evaluate<N> for f64 {
    #[inline(always)]
    fn terms<M: Model<N>>(model: &M, q: &[f64; N], qd: &[f64; N]) -> Terms<N> {
        model.terms(q, qd)
    }
}

impl<const N: usize> Evaluate<N> for Block {
    #[inline(always)]
    fn terms<M: Model<N>>(model: &M, q: &[Block; N], qd: &[Block; N]) -> Terms<N, Block> {
        model.terms_block(q, qd)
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
    /// q̈: `N` per sample, from `q`, `qd`, `tau`; NaN where D(q) is not
    /// positive definite.
    ForwardDynamics,
}

impl Choice for Quantity {
    const ARGUMENT: &'static str = "quantity";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("mass_matrix", Quantity::MassMatrix),
        ("coriolis", Quantity::Coriolis),
        ("gravity", Quantity::Gravity),
        ("potential_energy", Quantity::PotentialEnergy),
        ("inverse_dynamics", Quantity::InverseDynamics),
        ("forward_dynamics", Quantity::ForwardDynamics),
    ];
}

impl Quantity {
    /// How many of `q`, `qd`, `qdd` it takes.
    pub const fn inputs(self) -> usize {
        match self {
            Quantity::MassMatrix | Quantity::Gravity | Quantity::PotentialEnergy => 1,
            Quantity::Coriolis => 2,
            Quantity::InverseDynamics | Quantity::ForwardDynamics => 3,
        }
    }

    /// The names of its inputs, in order (as many as [`Self::inputs`] are used).
    pub const fn input_names(self) -> [&'static str; 3] {
        match self {
            Quantity::ForwardDynamics => ["q", "qd", "tau"],
            _ => ["q", "qd", "qdd"],
        }
    }

    /// Output values per sample for `n` joints.
    pub const fn width(self, n: usize) -> usize {
        match self {
            Quantity::MassMatrix | Quantity::Coriolis => n * n,
            Quantity::Gravity | Quantity::InverseDynamics | Quantity::ForwardDynamics => n,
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

/// The first non-finite input value, by row and then in the order of
/// `names`, of rows `first..` of `inputs`, as an error.
fn check_finite<const N: usize>(
    first: usize,
    names: [&'static str; 3],
    inputs: [&[[f64; N]]; 3],
) -> Result<()> {
    let finite = |row: &[f64; N]| row.iter().all(|v| v.is_finite());
    let bad_row = inputs
        .iter()
        .filter_map(|x| x.iter().position(|r| !finite(r)))
        .min();
    let Some(row) = bad_row else {
        return Ok(());
    };
    for (argument, x) in names.into_iter().zip(inputs) {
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
    let names = quantity.input_names();
    for (name, x) in names.iter().zip(inputs) {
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
        check_finite(first, names, [q, qd, qdd])?;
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
        match quantity {
            Quantity::InverseDynamics => return model.inverse_dynamics_rows(q, qd, qdd, out),
            Quantity::ForwardDynamics => return model.forward_dynamics_rows(q, qd, qdd, out),
            _ => {}
        }
        for (k, row) in out.chunks_exact_mut(width).enumerate() {
            match quantity {
                Quantity::MassMatrix => write_matrix(&model.mass_matrix(&q[k]), row),
                Quantity::Coriolis => write_matrix(&model.coriolis(&q[k], &qd[k]), row),
                Quantity::Gravity => row.copy_from_slice(model.gravity(&q[k]).as_slice()),
                Quantity::PotentialEnergy => row[0] = model.potential_energy(&q[k]),
                Quantity::InverseDynamics | Quantity::ForwardDynamics => {}
            }
        }
    }
}

/// Rows `rows` of an input, or nothing for an input the quantity lacks.
fn part<'a, const N: usize>(x: &'a [[f64; N]], rows: &std::ops::Range<usize>) -> &'a [[f64; N]] {
    x.get(rows.clone()).unwrap_or(&[])
}
