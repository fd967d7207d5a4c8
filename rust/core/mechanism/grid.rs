//! The manipulability grid of any machine: the Cartesian product of one
//! axis per task coordinate (C order, the last axis fastest), the measures
//! at every pose, and the normalised fields `Π`, `Ω` and `M = Π·Ω` per
//! part over the reachable (or every solved, non-singular) pose.

use super::machine::{Inputs, Machine};
use super::ops::{Batch, Rows, What};
use super::place::{Coords, Task};
use super::table::{fill, Field, Op, Source, Table};
use super::tasks::casing_line::LineModel;
use crate::core::batch::normalize::{finish_part, NormOut, NormalizeOver};
use crate::core::error::{Error, Result};

/// The rows of a grid over `axes`, each axis's sines and cosines computed
/// once (for the coordinates the task reads as angles).
pub struct GridRows<'a> {
    /// One axis per task coordinate.
    pub axes: &'a [Vec<f64>],
    /// `(sin, cos)` of every value of each angle axis (empty for others).
    trig: Vec<Vec<(f64, f64)>>,
}

impl<'a> GridRows<'a> {
    /// The rows over `axes`; `angles[k]` where axis k is an angle.
    pub fn new(axes: &'a [Vec<f64>], angles: &[bool]) -> Self {
        let trig = axes
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if angles.get(k).copied().unwrap_or(false) {
                    a.iter().map(|x| x.sin_cos()).collect()
                } else {
                    Vec::new()
                }
            })
            .collect();
        Self { axes, trig }
    }
}

impl<const N: usize> Source<N> for GridRows<'_> {
    fn rows(&self) -> usize {
        self.axes.iter().map(Vec::len).product()
    }
    #[inline(always)]
    fn fill(&self, first: usize, angles: &[bool; N], out: &mut [Coords<f64, N>]) {
        if self.axes.len() != N || out.is_empty() {
            return;
        }
        // The index of `first` along each axis, then an odometer (the last
        // axis fastest).
        let mut at = [0usize; N];
        let mut rest = first;
        for (k, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.len().max(1);
            at[k] = rest % n;
            rest /= n;
        }
        for o in out.iter_mut() {
            for k in 0..N {
                let i = at[k];
                o.value[k] = self.axes[k][i];
                if angles[k] {
                    (o.sin[k], o.cos[k]) = self.trig[k][i];
                }
            }
            for k in (0..N).rev() {
                at[k] += 1;
                if at[k] < self.axes[k].len() {
                    break;
                }
                at[k] = 0;
            }
        }
    }
    fn argument(&self) -> &'static str {
        "axes"
    }
}

impl Rows for GridRows<'_> {
    fn count(&self, _n: usize) -> usize {
        Source::<1>::rows(self)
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

/// Checks the axes: one per task coordinate, each non-empty and finite
/// (errors name the coordinate).
pub(super) fn check_axes(machine: &Machine, axes: &[Vec<f64>]) -> Result<()> {
    let names = machine.kind().names();
    if axes.len() != names.len() {
        return Err(Error::Invalid {
            argument: "axes",
            message: format!("{} axes, one per task coordinate {names:?}", axes.len()),
        });
    }
    for (axis, name) in axes.iter().zip(names) {
        if axis.is_empty() {
            return Err(Error::Invalid {
                argument: "axes",
                message: format!("the {name} axis is empty"),
            });
        }
        if let Some((i, v)) = axis.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::Invalid {
                argument: "axes",
                message: format!("{name}[{i}] is {v}; it must be finite"),
            });
        }
    }
    Ok(())
}

/// The grid's fields: the measures of every pose (`lengths`, per part
/// `singular_values`, `volume`, `isotropy`) and flags, then per part
/// `volume_norm`, `isotropy_norm` and `index`.
pub fn grid(
    machine: &Machine,
    axes: &[Vec<f64>],
    inputs: Inputs,
    model: LineModel,
    over: NormalizeOver,
    chunk: usize,
) -> Result<Table> {
    check_axes(machine, axes)?;
    let source = GridRows::new(axes, machine.kind().angles());
    let mut t = machine.visit(
        inputs,
        model,
        Batch {
            what: What::Measures,
            source: &source,
            chunk,
        },
    )?;
    normalise(&mut t, over, Source::<1>::rows(&source))?;
    Ok(t)
}

/// Adds per part `volume_norm`, `isotropy_norm` and `index` to `t` (the
/// measures of `rows` poses).
pub(super) fn normalise(t: &mut Table, over: NormalizeOver, rows: usize) -> Result<()> {
    let include = match over {
        NormalizeOver::Reachable => t.flag("reachable").map(<[bool]>::to_vec),
        NormalizeOver::All => None,
    };
    for part in ["trans", "rot"] {
        let volume = t.value(&format!("{part}.volume")).map(<[f64]>::to_vec);
        let isotropy = t.value(&format!("{part}.isotropy")).map(<[f64]>::to_vec);
        let mut pi = vec![0.0; rows];
        let mut omega = vec![0.0; rows];
        let mut index = vec![0.0; rows];
        finish_part(
            volume.as_deref(),
            isotropy.as_deref(),
            NormOut {
                volume_norm: Some(&mut pi),
                isotropy_norm: Some(&mut omega),
                index: Some(&mut index),
            },
            include.as_deref(),
            None,
            None,
        )?;
        let (a, b, c) = match part {
            "trans" => ("trans.volume_norm", "trans.isotropy_norm", "trans.index"),
            _ => ("rot.volume_norm", "rot.isotropy_norm", "rot.index"),
        };
        for (name, data) in [(a, pi), (b, omega), (c, index)] {
            t.values.push(Field {
                name,
                tail: Vec::new(),
                data,
            });
        }
    }
    Ok(())
}
