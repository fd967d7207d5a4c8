//! The RK4 kernel of [`super::simulate`]: a chunk of trajectories, stepped
//! [`LANES`] at a time side by side in SIMD lanes ([`Block`]) and the rest
//! one at a time, with the same IEEE operations either way, so a
//! trajectory's result does not depend on its block, chunk or thread.

use super::batch::{Evaluate, Model};
use super::control::Control;
use super::hermite::{Hermite, Sample};
use super::trajectories::{Grid, Outputs, Trajectories};
use super::wide::{Block, Wide, LANES};
use crate::core::batch::rows::Rows;
use crate::core::numerics::dispatch::Kernel;
use crate::core::numerics::real::{Mask, Pack};

/// What every block of one simulation shares.
pub struct Sim<'a, const N: usize, M> {
    /// The arm.
    pub model: &'a M,
    /// The controller.
    pub control: &'a Control<N>,
    /// The time grid.
    pub grid: &'a Grid,
    /// The desired trajectories and initial states.
    pub inputs: &'a Trajectories<'a, N>,
    /// Interpolation weights at `i / (2 k)` of a sample interval, `i =
    /// 0..=2k` (`k` substeps), from [`weights`].
    pub weights: &'a [Hermite],
}

/// Most substeps whose interpolation weights are kept; beyond, they are
/// computed as needed.
pub const KEEP_WEIGHTS: usize = 256;

/// The interpolation weights [`Sim`] keeps for `grid` (none for more than
/// [`KEEP_WEIGHTS`] substeps).
pub fn weights(grid: &Grid) -> Vec<Hermite> {
    let k = grid.substeps;
    if k > KEEP_WEIGHTS {
        return Vec::new();
    }
    (0..=2 * k)
        .map(|i| Hermite::at(i as f64 / (2 * k) as f64, grid.step))
        .collect()
}

/// One chunk of trajectories, `first..`, into `out`; run by the dispatch.
pub struct Chunk<'a, const N: usize, M> {
    /// The simulation.
    pub sim: Sim<'a, N, M>,
    /// Its first trajectory.
    pub first: usize,
    /// Its outputs.
    pub out: Outputs<'a>,
}

impl<const N: usize, M: Model<N>> Kernel for Chunk<'_, N, M> {
    type Output = ();
    #[inline(always)]
    fn run<P: Pack>(self) {
        let Chunk { sim, first, out } = self;
        let n = out.rows();
        let full = n / LANES * LANES;
        let (mut blocks, mut rest) = out.split_at_row(full);
        for start in (0..full).step_by(LANES) {
            let (block, tail) = blocks.split_at_row(LANES);
            blocks = tail;
            sim.block::<Block>(first + start, block);
        }
        for k in full..n {
            let (one, tail) = rest.split_at_row(1);
            rest = tail;
            sim.one(first + k, one);
        }
    }
}

/// `x + s y`, joint by joint.
#[inline(always)]
fn along<const N: usize, T: Wide>(x: &[T; N], s: T, y: &[T; N]) -> [T; N] {
    let mut out = *x;
    for (o, &y) in out.iter_mut().zip(y) {
        *o = *o + s * y;
    }
    out
}

/// What an RK4 stage reports besides the acceleration: failed lanes and
/// clipped joints, accumulated over the stages.
struct Flags<const N: usize, T: Wide> {
    failed: T::Mask,
    clipped: [T::Mask; N],
}

impl<const N: usize, M: Model<N>> Sim<'_, N, M> {
    /// Desired sample `j` of trajectories `first..first + T::WIDTH`.
    #[inline(always)]
    fn sample<T: Wide>(&self, first: usize, j: usize) -> Sample<N, T> {
        let mut out = Sample::<N, T>::zero();
        for l in 0..T::WIDTH {
            let r = (first + l) * self.grid.samples + j;
            let inputs = self.inputs;
            for i in 0..N {
                out.q[i].set_lane(l, inputs.q[r][i]);
                out.v[i].set_lane(l, inputs.qd[r][i]);
                out.a[i].set_lane(l, inputs.qdd[r][i]);
            }
        }
        out
    }

    /// The desired values at `i / (2 k)` of the interval from `start` to `end`.
    #[inline(always)]
    fn interpolate<T: Wide>(
        &self,
        i: usize,
        start: &Sample<N, T>,
        end: &Sample<N, T>,
    ) -> Sample<N, T> {
        match self.weights.get(i) {
            Some(w) => w.apply(start, end),
            None => {
                let s = i as f64 / (2 * self.grid.substeps) as f64;
                Hermite::at(s, self.grid.step).apply(start, end)
            }
        }
    }

    /// One RK4 stage at state `(q, v)` tracking `r`: the acceleration and
    /// the clipped torque (NaN in failed lanes).
    #[inline(always)]
    fn stage<T: Evaluate<N>>(
        &self,
        q: &[T; N],
        v: &[T; N],
        r: &Sample<N, T>,
        flags: &mut Flags<N, T>,
    ) -> ([T; N], [T; N]) {
        let terms = T::terms(self.model, q, v);
        let (mut tau, clipped) = self.control.torque(&terms, q, v, r);
        let (mut acc, ok) = terms.acceleration(&tau);
        flags.failed = flags.failed | !ok;
        let nan = T::splat(f64::NAN);
        for ((a, t), (all, c)) in acc
            .iter_mut()
            .zip(tau.iter_mut())
            .zip(flags.clipped.iter_mut().zip(clipped))
        {
            *a = T::select(flags.failed, nan, *a);
            *t = T::select(flags.failed, nan, *t);
            *all = *all | (c & !flags.failed);
        }
        (acc, tau)
    }

    /// [`Self::block`] of one trajectory, compiled once (outside the
    /// instruction-set paths of the dispatch: the few trajectories left
    /// over from whole blocks do not need them).
    #[inline(never)]
    fn one(&self, first: usize, out: Outputs<'_>) {
        self.block::<f64>(first, out);
    }

    /// Simulates trajectories `first..first + T::WIDTH` into `out`. Every
    /// model evaluation goes through one call of [`Self::stage`], so that
    /// the model is inlined once per instruction set (the kinematics are
    /// long to compile).
    #[inline(always)]
    fn block<T: Evaluate<N>>(&self, first: usize, mut out: Outputs<'_>) {
        let grid = self.grid;
        let (samples, k) = (grid.samples, grid.substeps);
        let dt = grid.dt();
        // Stage s evaluates at x + c[s] k_{s−1}; the step adds Σ b[s] k_s.
        let c = [0.0, 0.5 * dt, 0.5 * dt, dt].map(T::splat);
        let b = [dt / 6.0, dt / 3.0, dt / 3.0, dt / 6.0].map(T::splat);
        let mut q = [T::splat(0.0); N];
        let mut v = [T::splat(0.0); N];
        for l in 0..T::WIDTH {
            for i in 0..N {
                q[i].set_lane(l, self.inputs.q0[first + l][i]);
                v[i].set_lane(l, self.inputs.qd0[first + l][i]);
            }
        }
        let no = <T::Mask as Mask>::splat(false);
        let mut flags = Flags {
            failed: no,
            clipped: [no; N],
        };
        let mut end = self.sample::<T>(first, 0);
        for j in 0..samples {
            let start = end;
            let last = j + 1 == samples;
            if !last {
                end = self.sample::<T>(first, j + 1);
            }
            flags.clipped = [no; N];
            let (mut from, mut mid, mut to) = (start, start, start);
            let (mut q_next, mut v_next) = (q, v);
            let (mut rate, mut acc) = (v, v);
            // Stage s of substep m is step 4 m + s; the last sample has
            // only its first evaluation (for its torque).
            let evaluations = if last { 1 } else { 4 * k };
            for e in 0..evaluations {
                let (m, s) = (e / 4, e % 4);
                if s == 0 {
                    from = to;
                    if m > 0 {
                        (q, v) = (q_next, v_next);
                    }
                    mid = self.interpolate(2 * m + 1, &start, &end);
                    to = if m + 1 == k {
                        end
                    } else {
                        self.interpolate(2 * m + 2, &start, &end)
                    };
                }
                let r = match s {
                    0 => &from,
                    3 => &to,
                    _ => &mid,
                };
                let (qs, vs) = if s == 0 {
                    (q, v)
                } else {
                    (along(&q, c[s], &rate), along(&v, c[s], &acc))
                };
                let (a, tau) = self.stage(&qs, &vs, r, &mut flags);
                if e == 0 {
                    write(&mut out, j, [&q, &v, &tau], flags.failed);
                }
                (rate, acc) = (vs, a);
                if s == 0 {
                    (q_next, v_next) = (q, v);
                }
                q_next = along(&q_next, b[s], &rate);
                v_next = along(&v_next, b[s], &acc);
            }
            if !last {
                (q, v) = (q_next, v_next);
            }
            for l in 0..T::WIDTH {
                let at = l * out.per_trajectory + j * N;
                for (i, c) in flags.clipped.iter().enumerate() {
                    out.saturated[at + i] = T::mask_lane(*c, l);
                }
            }
        }
        for (l, f) in out.failed.iter_mut().enumerate() {
            *f = T::mask_lane(flags.failed, l);
        }
    }
}

/// Writes the state and the torque `[q, v, tau]` of sample `j` (the state
/// NaN in failed lanes).
#[inline(always)]
fn write<const N: usize, T: Wide>(
    out: &mut Outputs<'_>,
    j: usize,
    [q, v, tau]: [&[T; N]; 3],
    failed: T::Mask,
) {
    for l in 0..T::WIDTH {
        let at = l * out.per_trajectory + j * N;
        let nan = T::mask_lane(failed, l);
        for i in 0..N {
            out.q[at + i] = if nan { f64::NAN } else { q[i].lane(l) };
            out.qd[at + i] = if nan { f64::NAN } else { v[i].lane(l) };
            out.tau[at + i] = tau[i].lane(l);
        }
    }
}
