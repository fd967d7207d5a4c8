//! Named row-major output fields of a batch, cut together at row
//! boundaries (one `split_at_row` for every batch of every machine), and
//! the chunk kernel that fills them: rows read from a [`Source`] in blocks
//! of lanes, an [`Op`] evaluated per block, its lanes written per field.

use super::place::{Coords, Task};
use crate::core::batch::buffers::zeroed;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::{dispatch, Kernel, MAX_LANES};
use crate::core::numerics::real::Pack;

/// One output field: its name, the shape of one row's value and the values
/// of every row.
#[derive(Debug, Clone, PartialEq)]
pub struct Field<T> {
    /// The field's name (as the Python results name it).
    pub name: &'static str,
    /// The shape of one row's value (`[]` for a scalar).
    pub tail: Vec<usize>,
    /// Row-major values, `rows × tail.product()`.
    pub data: Vec<T>,
}

/// The fields of a batch: floating-point ones and flags.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// `f64` fields.
    pub values: Vec<Field<f64>>,
    /// Boolean fields.
    pub flags: Vec<Field<bool>>,
}

impl Table {
    /// Zeroed fields for `rows` rows: `values` and `flags` as (name, tail).
    pub fn new(
        rows: usize,
        values: &[(&'static str, Vec<usize>)],
        flags: &[&'static str],
    ) -> Result<Self> {
        let mut t = Table::default();
        for (name, tail) in values {
            let width: usize = tail.iter().product();
            t.values.push(Field {
                name,
                tail: tail.clone(),
                data: zeroed(name, rows.saturating_mul(width))?,
            });
        }
        for name in flags {
            t.flags.push(Field {
                name,
                tail: Vec::new(),
                data: zeroed(name, rows)?,
            });
        }
        Ok(t)
    }

    /// The `f64` field `name`, if there is one.
    pub fn value(&self, name: &str) -> Option<&[f64]> {
        self.values
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.data.as_slice())
    }

    /// The flag `name`, if there is one.
    pub fn flag(&self, name: &str) -> Option<&[bool]> {
        self.flags
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.data.as_slice())
    }

    fn borrow(&mut self, rows: usize) -> Chunk<'_> {
        Chunk {
            widths: self
                .values
                .iter()
                .map(|f| f.tail.iter().product())
                .collect(),
            values: self
                .values
                .iter_mut()
                .map(|f| f.data.as_mut_slice())
                .collect(),
            flags: self
                .flags
                .iter_mut()
                .map(|f| f.data.as_mut_slice())
                .collect(),
            rows,
        }
    }
}

/// Rows of a [`Table`], borrowed for writing.
pub struct Chunk<'a> {
    values: Vec<&'a mut [f64]>,
    widths: Vec<usize>,
    flags: Vec<&'a mut [bool]>,
    rows: usize,
}

impl Rows for Chunk<'_> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let mut va = Vec::with_capacity(self.values.len());
        let mut vb = Vec::with_capacity(self.values.len());
        for (v, &w) in self.values.into_iter().zip(&self.widths) {
            let (a, b) = v.split_at_mut(row * w);
            va.push(a);
            vb.push(b);
        }
        let mut fa = Vec::with_capacity(self.flags.len());
        let mut fb = Vec::with_capacity(self.flags.len());
        for f in self.flags {
            let (a, b) = f.split_at_mut(row);
            fa.push(a);
            fb.push(b);
        }
        (
            Chunk {
                values: va,
                widths: self.widths.clone(),
                flags: fa,
                rows: row,
            },
            Chunk {
                values: vb,
                widths: self.widths,
                flags: fb,
                rows: self.rows - row,
            },
        )
    }
}

/// Writes one block's lanes into a chunk.
pub struct Writer<'c, 'a> {
    chunk: &'c mut Chunk<'a>,
    /// The block's first row within the chunk.
    row: usize,
    /// Rows in the block (the lanes beyond are padding).
    m: usize,
}

impl Writer<'_, '_> {
    /// Element `k` of value field `f`, every row of the block.
    #[inline(always)]
    pub fn value<P: Pack>(&mut self, f: usize, k: usize, x: P) {
        let a = x.store();
        let w = self.chunk.widths[f];
        let out = &mut self.chunk.values[f];
        for (lane, &v) in a.as_ref().iter().enumerate().take(self.m) {
            out[(self.row + lane) * w + k] = v;
        }
    }

    /// Every element of value field `f` (of width `K`), every row of the
    /// block: the rows are written whole, one slice per block.
    #[inline(always)]
    pub fn values<P: Pack, const K: usize>(&mut self, f: usize, x: &[P; K]) {
        let mut a = [P::splat(0.0).store(); K];
        for (s, v) in a.iter_mut().zip(x) {
            *s = v.store();
        }
        debug_assert_eq!(self.chunk.widths[f], K);
        let out = &mut self.chunk.values[f][self.row * K..(self.row + self.m) * K];
        for (lane, row) in out.chunks_exact_mut(K).enumerate() {
            for (o, s) in row.iter_mut().zip(&a) {
                *o = s.as_ref()[lane];
            }
        }
    }

    /// Scalar value field `f`, every row of the block.
    #[inline(always)]
    pub fn scalar<P: Pack>(&mut self, f: usize, x: P) {
        let a = x.store();
        debug_assert_eq!(self.chunk.widths[f], 1);
        let out = &mut self.chunk.values[f][self.row..self.row + self.m];
        out.copy_from_slice(&a.as_ref()[..self.m]);
    }

    /// Flag field `f`, every row of the block.
    #[inline(always)]
    pub fn flag<P: Pack>(&mut self, f: usize, mask: P::Mask) {
        let out = &mut self.chunk.flags[f][self.row..self.row + self.m];
        for (lane, x) in out.iter_mut().enumerate() {
            *x = P::mask_lane(mask, lane);
        }
    }

    /// Rows in the block.
    pub fn rows(&self) -> usize {
        self.m
    }
}

/// Where the rows of task coordinates come from.
pub trait Source<const N: usize>: Sync {
    /// The number of rows.
    fn rows(&self) -> usize;
    /// Rows `first..first + out.len()`, with the sines and cosines of the
    /// coordinates that are `angles`.
    fn fill(&self, first: usize, angles: &[bool; N], out: &mut [Coords<f64, N>]);
    /// The argument named in errors.
    fn argument(&self) -> &'static str;
}

/// Rows of a flat row-major slice.
pub struct Flat<'a> {
    /// `rows × N` values.
    pub values: &'a [f64],
    /// Named in errors.
    pub argument: &'static str,
}

impl<'a> Flat<'a> {
    /// The `poses` of a batch call, checked to be whole rows of the
    /// machine's `n` task coordinates.
    pub fn poses(values: &'a [f64], n: usize) -> Result<Self> {
        if !values.len().is_multiple_of(n) {
            return Err(Error::Shape {
                argument: "poses",
                expected: format!("rows of {n} task coordinates"),
                got: format!("{} values", values.len()),
            });
        }
        Ok(Flat {
            values,
            argument: "poses",
        })
    }
}

impl<const N: usize> Source<N> for Flat<'_> {
    fn rows(&self) -> usize {
        self.values.len() / N
    }
    #[inline(always)]
    fn fill(&self, first: usize, angles: &[bool; N], out: &mut [Coords<f64, N>]) {
        let rows = self.values[N * first..].chunks_exact(N);
        for (o, r) in out.iter_mut().zip(rows) {
            let mut value = [0.0; N];
            value.copy_from_slice(r);
            *o = Coords::of(value, angles);
        }
    }
    fn argument(&self) -> &'static str {
        self.argument
    }
}

/// A computation per block of rows.
pub trait Op<const N: usize>: Sync {
    /// Evaluates rows `first..first + w.rows()` (global indices, for
    /// errors), given in lanes `e`, and writes them.
    fn run<P: Pack>(&self, first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()>;
}

/// One chunk's kernel. The source is a trait object: it is read once per
/// block of lanes, so the virtual call costs nothing measurable, and every
/// source (flat rows, grids) shares one compiled copy of each kernel
/// instead of one per source.
struct ChunkKernel<'s, 'c, 'a, const N: usize, T, O> {
    source: &'s dyn Source<N>,
    task: &'s T,
    op: &'s O,
    first: usize,
    chunk: &'c mut Chunk<'a>,
}

impl<const N: usize, T: Task<N>, O: Op<N>> Kernel for ChunkKernel<'_, '_, '_, N, T, O> {
    type Output = Result<()>;
    #[inline(always)]
    fn run<P: Pack>(self) -> Result<()> {
        let width = P::splat(0.0).store().as_ref().len();
        let chunk = self.chunk;
        let n = chunk.rows;
        let argument = self.source.argument();
        let blank = Coords {
            value: [0.0; N],
            sin: [0.0; N],
            cos: [1.0; N],
        };
        let mut rows = [blank; MAX_LANES];
        let mut done = 0;
        while done < n {
            let m = width.min(n - done);
            let first = self.first + done;
            self.source.fill(first, &T::ANGLES, &mut rows[..m]);
            for (k, r) in rows[..m].iter().enumerate() {
                self.task.check(argument, first + k, r)?;
            }
            let last = rows[m - 1];
            for r in rows[m..width].iter_mut() {
                *r = last;
            }
            let e = lanes_of::<P, N>(&rows[..width], &T::ANGLES);
            let mut w = Writer {
                chunk: &mut *chunk,
                row: done,
                m,
            };
            self.op.run(first, &e, &mut w)?;
            done += m;
        }
        Ok(())
    }
}

/// Rows (one per lane) as lanes; the sines and cosines only of `angles`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // c names a coordinate of four arrays
pub fn lanes_of<P: Pack, const N: usize>(
    rows: &[Coords<f64, N>],
    angles: &[bool; N],
) -> Coords<P, N> {
    let mut e = Coords {
        value: [P::splat(0.0); N],
        sin: [P::splat(0.0); N],
        cos: [P::splat(1.0); N],
    };
    for c in 0..N {
        let mut a = P::splat(0.0).store();
        for (v, r) in a.as_mut().iter_mut().zip(rows) {
            *v = r.value[c];
        }
        e.value[c] = P::load(&a);
        if angles[c] {
            for (v, r) in a.as_mut().iter_mut().zip(rows) {
                *v = r.sin[c];
            }
            e.sin[c] = P::load(&a);
            for (v, r) in a.as_mut().iter_mut().zip(rows) {
                *v = r.cos[c];
            }
            e.cos[c] = P::load(&a);
        }
    }
    e
}

/// Fills `table` (rows of `source`) by `op`, in chunks of `chunk` rows on
/// the current rayon pool; each row checked by `task` first.
pub fn fill<const N: usize, T: Task<N>, O: Op<N>>(
    source: &dyn Source<N>,
    task: &T,
    op: &O,
    table: &mut Table,
    chunk: usize,
) -> Result<()> {
    let rows = source.rows();
    let c = table.borrow(rows);
    for_each_chunk(c, chunk, &|first, mut c: Chunk<'_>| {
        dispatch(ChunkKernel {
            source,
            task,
            op,
            first,
            chunk: &mut c,
        })
    })
}
