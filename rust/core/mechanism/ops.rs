//! The batch computations of every machine, each an [`Op`] over blocks of
//! lanes: inverse kinematics, the platform's full pose, the Jacobians and
//! the measures. The public functions take a [`Machine`] and rows of task
//! coordinates and return a [`Table`] of named fields.

use super::frame::Frame;
use super::kernel::{jacobians_of, legs_of, measures_of, Joints, PoseMeasures, ZERO_LENGTH};
use super::machine::{Inputs, Machine, Visit};
use super::place::{Coords, Task};
use super::table::{fill, Flat, Op, Table, Writer};
use super::tasks::casing_line::LineModel;
use crate::core::error::{Error, Result};
use crate::core::numerics::real::Pack;

/// The first lane of rows `first..` with a leg shorter than [`ZERO_LENGTH`].
#[inline(always)]
pub(super) fn check_lengths<P: Pack, const N: usize>(
    argument: &'static str,
    first: usize,
    rows: usize,
    lengths: &[P; N],
) -> Result<()> {
    let stored: Vec<P::Array> = lengths.iter().map(|l| l.store()).collect();
    for lane in 0..rows {
        for (i, a) in stored.iter().enumerate() {
            let l = a.as_ref()[lane];
            if l < ZERO_LENGTH {
                return Err(Error::ZeroLength {
                    argument,
                    index: first + lane,
                    actuator: i,
                    length: l,
                });
            }
        }
    }
    Ok(())
}

struct Ik<'f, T, const N: usize> {
    frame: &'f Frame<N>,
    task: &'f T,
    argument: &'static str,
}

impl<T: Task<N>, const N: usize> Op<N> for Ik<'_, T, N> {
    #[inline(always)]
    fn run<P: Pack>(&self, first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let pl = self.task.place(e);
        let legs = legs_of(self.frame, &Joints::fixed(self.frame), &pl);
        check_lengths(self.argument, first, w.rows(), &legs.length)?;
        w.values(0, &legs.length);
        w.flag::<P>(0, pl.solved);
        Ok(())
    }
}

struct FullPose<'f, T> {
    task: &'f T,
}

impl<T: Task<N>, const N: usize> Op<N> for FullPose<'_, T> {
    #[inline(always)]
    fn run<P: Pack>(&self, _first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let pl = self.task.place(e);
        w.values(0, &pl.full);
        w.flag::<P>(0, pl.solved);
        Ok(())
    }
}

struct Jacobians<'f, T, const N: usize, const C: usize> {
    frame: &'f Frame<N>,
    task: &'f T,
    argument: &'static str,
}

impl<T: Task<N>, const N: usize, const C: usize> Op<N> for Jacobians<'_, T, N, C> {
    #[inline(always)]
    fn run<P: Pack>(&self, first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let joints = Joints::fixed(self.frame);
        let j = jacobians_of::<P, N, C, T>(self.frame, self.task, e, &joints);
        check_lengths(self.argument, first, w.rows(), &j.lengths)?;
        for (f, m) in [
            (0, j.j_b.as_flattened()),
            (1, j.g.as_flattened()),
            (2, j.j_omega.as_flattened()),
            (3, j.j_v.as_flattened()),
            (4, j.j_t.as_flattened()),
            (5, j.j_r.as_flattened()),
        ] {
            for (k, &x) in m.iter().enumerate() {
                w.value(f, k, x);
            }
        }
        w.values(6, &j.lengths);
        w.scalar(7, j.rcond);
        w.flag::<P>(0, j.singular);
        w.flag::<P>(1, j.solved);
        Ok(())
    }
}

struct Measures<'f, T, const N: usize, const C: usize> {
    frame: &'f Frame<N>,
    task: &'f T,
    argument: &'static str,
}

impl<T: Task<N>, const N: usize, const C: usize> Op<N> for Measures<'_, T, N, C> {
    #[inline(always)]
    fn run<P: Pack>(&self, first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let joints = Joints::fixed(self.frame);
        let m = measures_of::<P, N, C, T>(self.frame, self.task, e, &joints);
        check_lengths(self.argument, first, w.rows(), &m.lengths)?;
        write_measures(w, &m);
        Ok(())
    }
}

/// Writes `m` as the fields [`measure_fields`] and flags [`MEASURE_FLAGS`]
/// (value fields 0..7, flags 0..3).
#[inline(always)]
pub(super) fn write_measures<P: Pack, const N: usize>(
    w: &mut Writer<'_, '_>,
    m: &PoseMeasures<P, N>,
) {
    w.values(0, &m.lengths);
    for (base, part) in [(1, &m.trans), (4, &m.rot)] {
        w.values(base, &part.singular_values);
        w.scalar(base + 1, part.volume);
        w.scalar(base + 2, part.isotropy);
    }
    w.flag::<P>(0, m.reachable);
    w.flag::<P>(1, m.singular);
    w.flag::<P>(2, m.solved);
}

/// The measure fields' names and tails for `n` legs (the grid adds the
/// normalised ones).
pub fn measure_fields(n: usize) -> Vec<(&'static str, Vec<usize>)> {
    vec![
        ("lengths", vec![n]),
        ("trans.singular_values", vec![3]),
        ("trans.volume", vec![]),
        ("trans.isotropy", vec![]),
        ("rot.singular_values", vec![3]),
        ("rot.volume", vec![]),
        ("rot.isotropy", vec![]),
    ]
}

/// The measures' flags.
pub const MEASURE_FLAGS: [&str; 3] = ["reachable", "singular", "solved"];

/// What to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum What {
    /// Leg lengths `(N)` and `solved`.
    InverseKinematics,
    /// The full pose `(6)` and `solved`.
    PlatformPose,
    /// Every Jacobian, `singular` and `solved`.
    Jacobians,
    /// Lengths, both parts' measures, `reachable`, `singular`, `solved`.
    Measures,
}

/// A batch over rows of task coordinates from any [`Source`](super::table::Source).
pub struct Batch<'s, S> {
    /// What to compute.
    pub what: What,
    /// The rows.
    pub source: &'s S,
    /// Rows per chunk.
    pub chunk: usize,
}

/// The [`Source`](super::table::Source) of a batch at compile-time size: flat rows, or a grid.
pub trait Rows: Sync {
    /// The number of rows.
    fn count(&self, n: usize) -> usize;
    /// Fills `table` for `N`-coordinate rows.
    fn fill<const N: usize, T: Task<N>, O: Op<N>>(
        &self,
        task: &T,
        op: &O,
        table: &mut Table,
        chunk: usize,
    ) -> Result<()>;
}

impl Rows for Flat<'_> {
    fn count(&self, n: usize) -> usize {
        self.values.len() / n.max(1)
    }
    fn fill<const N: usize, T: Task<N>, O: Op<N>>(
        &self,
        task: &T,
        op: &O,
        table: &mut Table,
        chunk: usize,
    ) -> Result<()> {
        fill::<N, _, _>(self, task, op, table, chunk)
    }
}

impl<S: Rows> Visit for Batch<'_, S> {
    type Output = Table;
    fn visit<const N: usize, const C: usize, T: Task<N>>(
        self,
        frame: &Frame<N>,
        task: &T,
    ) -> Result<Table> {
        let rows = self.source.count(N);
        let argument = "poses";
        match self.what {
            What::InverseKinematics => {
                let mut t = Table::new(rows, &[("lengths", vec![N])], &["solved"])?;
                let op = Ik {
                    frame,
                    task,
                    argument,
                };
                self.source.fill::<N, _, _>(task, &op, &mut t, self.chunk)?;
                Ok(t)
            }
            What::PlatformPose => {
                let mut t = Table::new(rows, &[("pose", vec![6])], &["solved"])?;
                self.source
                    .fill::<N, _, _>(task, &FullPose { task }, &mut t, self.chunk)?;
                Ok(t)
            }
            What::Jacobians => {
                let fields = [
                    ("J_b", vec![N, 6]),
                    ("G", vec![6, N]),
                    ("J_omega", vec![N, N]),
                    ("J_v", vec![N, C]),
                    ("J_T", vec![3, C]),
                    ("J_R", vec![3, C]),
                    ("lengths", vec![N]),
                    ("rcond", vec![]),
                ];
                let mut t = Table::new(rows, &fields, &["singular", "solved"])?;
                let op = Jacobians::<T, N, C> {
                    frame,
                    task,
                    argument,
                };
                self.source.fill::<N, _, _>(task, &op, &mut t, self.chunk)?;
                Ok(t)
            }
            What::Measures => {
                let mut t = Table::new(rows, &measure_fields(N), &MEASURE_FLAGS)?;
                let op = Measures::<T, N, C> {
                    frame,
                    task,
                    argument,
                };
                self.source.fill::<N, _, _>(task, &op, &mut t, self.chunk)?;
                Ok(t)
            }
        }
    }
}

/// Runs `what` over `values` (rows of the machine's task coordinates,
/// flat, row-major) on the current rayon pool.
pub fn batch(
    machine: &Machine,
    what: What,
    values: &[f64],
    inputs: Inputs,
    model: LineModel,
    chunk: usize,
) -> Result<Table> {
    let source = Flat::poses(values, machine.kind().legs())?;
    machine.visit(
        inputs,
        model,
        Batch {
            what,
            source: &source,
            chunk,
        },
    )
}
