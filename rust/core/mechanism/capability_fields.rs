//! What a machine delivers, per pose, in the kernel's own pass: the force
//! capability along named generalised forces, the load factor of one load
//! and its binding input, the smallest stiffness per part, and the legs'
//! joint and collision limits with the limit that binds (docs/model.md,
//! "What the machine delivers").
//!
//! A [`Capability`] says which of these to compute; [`batch`] evaluates them
//! at rows of task coordinates, [`grid`] beside the grid's measures (the
//! same native pass: one placement, one `J_ω⁻¹`, `J_v` from it). The
//! arithmetic is `core::capability`'s, in lanes ([`lanes`]) for the force
//! and stiffness kernels (bitwise the scalar kernels) and the scalar
//! [`leg_limits`] per lane for the limits; a field is computed only when
//! asked for, so the grid without a capability costs what it did.
//!
//! Generalised forces are conjugate to the task velocities `ė` (`f = J_vᵀ
//! w`): for a hexapod the force and torque `(F, τ)` at the platform origin,
//! for the casing line `(F_z, τ)`, for a 3-RPS `(F_z, τ_roll, τ_pitch)`.

use super::frame::Frame;
use super::grid::{check_axes, normalise, GridRows};
use super::kernel::{j_v_of, measures_from, state_of, Joints, PoseState};
use super::machine::{Inputs, Machine, Visit};
use super::ops::{check_lengths, measure_fields, write_measures, Rows, MEASURE_FLAGS};
use super::place::{rotate, Coords, Task};
use super::table::{Flat, Op, Source, Table, Writer};
use super::tasks::casing_line::LineModel;
use crate::core::batch::normalize::NormalizeOver;
use crate::core::capability::force::ForceLimits;
use crate::core::capability::limits::{leg_limits, Legs as LegSegments};
use crate::core::capability::{check_finite, check_values, MAX_DIM};
use crate::core::capability::{eigen, lanes};
use crate::core::error::{Error, Result};
use crate::core::numerics::real::Pack;

/// A generalised force along which to compute the capability:
/// `w = constant`, plus `R v` added at components `slot..slot + 3` (a
/// direction fixed in the platform: the casing's own axis, say).
#[derive(Debug, Clone, PartialEq)]
pub struct Direction {
    /// One value per task coordinate.
    pub constant: Vec<f64>,
    /// `(slot, v)`: `R v` (base frame) added at `w[slot..slot + 3]`.
    pub platform: Option<(usize, [f64; 3])>,
    /// Both senses, `±w`: the smaller capability (and its binding input).
    pub both: bool,
}

/// The legs' joint limits and diameters (per leg).
#[derive(Debug, Clone, PartialEq)]
pub struct LegLimits {
    /// Cone half-angles `[base, platform]` (rad), in `(0, π]`.
    pub joint: Vec<[f64; 2]>,
    /// Outer diameters (m), at least 0.
    pub diameter: Vec<f64>,
    /// The base joints' axes (base frame; not zero).
    pub base_axes: Vec<[f64; 3]>,
    /// The platform joints' axes (platform frame; not zero).
    pub platform_axes: Vec<[f64; 3]>,
    /// Also the joint angles `(N, 2)` and the clearance's pair of legs.
    pub detail: bool,
}

/// What to compute per pose; each part is optional.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Capability {
    /// Per input (the legs, then an input guide): `(push, pull)` (N).
    pub max_force: Option<Vec<[f64; 2]>>,
    /// Field `capability` (one per direction) and `capability_binding`.
    pub directions: Vec<Direction>,
    /// Fields `load_factor` and `load_binding` of this generalised force.
    pub wrench: Option<Vec<f64>>,
    /// Per input the axial stiffness (N/m): field `min_stiffness`, one per
    /// part of [`parts`](Self::parts).
    pub stiffness: Option<Vec<f64>>,
    /// Sets of task coordinates (the translations, the rotations, ...).
    pub parts: Vec<Vec<usize>>,
    /// Fields `stroke_margin`, `joint_margin`, `clearance`, `limit_margin`,
    /// `limit_binding` and flag `feasible`.
    pub limits: Option<LegLimits>,
}

/// The [`Capability`] checked against a machine of `n` legs (task
/// coordinates) and `c` inputs, with what the kernel reads.
struct Prepared {
    /// Per direction: the opposite of the one before it (its projections
    /// negated), both without a platform axis.
    opposite: Vec<bool>,
    push: Vec<f64>,
    pull: Vec<f64>,
    inv_k: Vec<f64>,
}

fn invalid(argument: &'static str, message: String) -> Error {
    Error::Invalid { argument, message }
}

fn shape(argument: &'static str, expected: String, got: usize) -> Error {
    Error::Shape {
        argument,
        expected,
        got: got.to_string(),
    }
}

impl Capability {
    /// True when nothing is asked for.
    pub fn is_empty(&self) -> bool {
        self.directions.is_empty()
            && self.wrench.is_none()
            && self.stiffness.is_none()
            && self.limits.is_none()
    }

    fn prepare(&self, n: usize, c: usize) -> Result<Prepared> {
        let needs_force = !self.directions.is_empty() || self.wrench.is_some();
        let (mut push, mut pull) = (Vec::new(), Vec::new());
        match &self.max_force {
            Some(f) => {
                if f.len() != c {
                    return Err(shape(
                        "max_force",
                        format!("({c}, 2), one row per input"),
                        f.len(),
                    ));
                }
                let lim = ForceLimits::new(
                    f.iter().map(|x| x[0]).collect(),
                    f.iter().map(|x| x[1]).collect(),
                )?;
                debug_assert_eq!(lim.len(), c);
                push = f.iter().map(|x| x[0]).collect();
                pull = f.iter().map(|x| x[1]).collect();
            }
            None if needs_force => {
                return Err(invalid(
                    "max_force",
                    "the force capability and load factor need the inputs' max_force".into(),
                ))
            }
            None => {}
        }
        for (i, d) in self.directions.iter().enumerate() {
            if d.constant.len() != n {
                return Err(shape("direction", format!("{n} values"), d.constant.len()));
            }
            check_finite("direction", &d.constant)?;
            let turned = match d.platform {
                Some((slot, v)) => {
                    if slot + 3 > n {
                        return Err(invalid(
                            "direction",
                            format!("a platform axis at {slot}..{} of {n} values", slot + 3),
                        ));
                    }
                    check_finite("direction", &v)?;
                    v.iter().any(|&x| x != 0.0)
                }
                None => false,
            };
            if !turned && d.constant.iter().all(|&x| x == 0.0) {
                return Err(invalid("direction", format!("direction [{i}] is zero")));
            }
        }
        if let Some(w) = &self.wrench {
            if w.len() != n {
                return Err(shape("wrench", format!("{n} values"), w.len()));
            }
            check_finite("wrench", w)?;
        }
        let mut inv_k = Vec::new();
        if let Some(k) = &self.stiffness {
            check_values("stiffness", k, c, 0.0, true)?;
            inv_k = k.iter().map(|x| 1.0 / x).collect();
            if self.parts.is_empty() {
                return Err(invalid("parts", "at least one part is needed".into()));
            }
            for part in &self.parts {
                if part.is_empty() || part.len() > MAX_DIM || part.iter().any(|&i| i >= n) {
                    return Err(invalid(
                        "parts",
                        format!("{part:?} is not a set of task coordinates below {n}"),
                    ));
                }
            }
        }
        if let Some(l) = &self.limits {
            let lens = [
                ("joint_limits", l.joint.len()),
                ("leg_diameter", l.diameter.len()),
                ("base_axes", l.base_axes.len()),
                ("platform_axes", l.platform_axes.len()),
            ];
            for (name, len) in lens {
                if len != n {
                    return Err(shape(name, format!("{n} legs"), len));
                }
            }
            for (i, j) in l.joint.iter().enumerate() {
                for &a in j {
                    if !(a > 0.0 && a <= std::f64::consts::PI) {
                        return Err(invalid(
                            "joint_limits",
                            format!("leg [{i}]: {a} rad; a cone half-angle is in (0, π]"),
                        ));
                    }
                }
            }
            check_values("leg_diameter", &l.diameter, n, 0.0, false)?;
            for (name, axes) in [
                ("base_axes", &l.base_axes),
                ("platform_axes", &l.platform_axes),
            ] {
                for (i, a) in axes.iter().enumerate() {
                    check_finite(name, a)?;
                    if a.iter().all(|&x| x == 0.0) {
                        return Err(invalid(name, format!("axis [{i}] is zero")));
                    }
                }
            }
        }
        let mut opposite = vec![false; self.directions.len()];
        for k in 1..opposite.len() {
            let (a, b) = (&self.directions[k - 1], &self.directions[k]);
            opposite[k] = !opposite[k - 1]
                && a.platform.is_none()
                && b.platform.is_none()
                && a.constant.iter().zip(&b.constant).all(|(x, y)| *x == -*y);
        }
        Ok(Prepared {
            opposite,
            push,
            pull,
            inv_k,
        })
    }

    /// The value fields (name, tail) for `n` legs, in the order written.
    fn value_fields(&self, n: usize) -> Vec<(&'static str, Vec<usize>)> {
        let mut out = Vec::new();
        let d = self.directions.len();
        if d > 0 {
            out.push(("capability", vec![d]));
            out.push(("capability_binding", vec![d]));
        }
        if self.wrench.is_some() {
            out.push(("load_factor", vec![]));
            out.push(("load_binding", vec![]));
        }
        if self.stiffness.is_some() {
            out.push(("min_stiffness", vec![self.parts.len()]));
        }
        if let Some(l) = &self.limits {
            for name in [
                "stroke_margin",
                "joint_margin",
                "clearance",
                "limit_margin",
                "limit_binding",
            ] {
                out.push((name, vec![]));
            }
            if l.detail {
                out.push(("joint_angles", vec![n, 2]));
                out.push(("clearance_pair", vec![2]));
            }
        }
        out
    }

    fn flag_fields(&self) -> Vec<&'static str> {
        if self.limits.is_some() {
            vec!["feasible"]
        } else {
            Vec::new()
        }
    }
}

/// The per-block computation: the measures (in the grid) and the capability.
struct CapabilityOp<'f, T, const N: usize, const C: usize> {
    frame: &'f Frame<N>,
    task: &'f T,
    spec: &'f Capability,
    prepared: &'f Prepared,
    /// Write the measures first (the grid), or the three flags alone.
    measures: bool,
}

/// `min(a, b)`, NaN if either is (NumPy's `minimum`).
fn min_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.min(b)
    }
}

/// Per lane: the legs' limits of one pose and the binding one (see
/// [`Capability::limits`]); `angles` receives the `2 N` joint angles.
struct LaneLimits {
    stroke_margin: f64,
    joint_margin: f64,
    clearance: f64,
    pair: [i32; 2],
    margin: f64,
    binding: f64,
}

fn lane_limits(
    lim: &LegLimits,
    stroke: &[[f64; 2]],
    lengths: &[f64],
    legs: LegSegments<'_>,
    angles: &mut [f64],
) -> LaneLimits {
    let n = lengths.len();
    let (clearance, pair) = leg_limits(legs, n, &lim.diameter, angles);
    let mut shares = [0.0; 3 * MAX_DIM + 1];
    let mut stroke_margin = f64::INFINITY;
    for (i, (&x, &[lo, hi])) in lengths.iter().zip(stroke).enumerate() {
        let m = min_nan(x - lo, hi - x);
        // a NaN length (unsolved) leaves the least margin NaN
        stroke_margin = if m.is_nan() || stroke_margin.is_nan() {
            f64::NAN
        } else {
            stroke_margin.min(m)
        };
        shares[i] = m / (hi - lo);
    }
    let mut joint_margin = f64::INFINITY;
    for i in 0..n {
        for e in 0..2 {
            let j = lim.joint[i][e] - angles[2 * i + e];
            joint_margin = min_nan(joint_margin, j);
            shares[n + 2 * i + e] = j / lim.joint[i][e];
        }
    }
    let radii = if pair[0] >= 0 {
        0.5 * (lim.diameter[pair[0] as usize] + lim.diameter[pair[1] as usize])
    } else {
        1.0
    };
    let share = if clearance == f64::INFINITY {
        f64::INFINITY
    } else if radii > 0.0 {
        clearance / radii
    } else if clearance > 0.0 {
        f64::INFINITY
    } else if clearance < 0.0 {
        f64::NEG_INFINITY
    } else {
        f64::NAN
    };
    shares[3 * n] = share;
    let mut margin = f64::INFINITY;
    let mut best = f64::INFINITY;
    let mut binding = 0;
    for (k, &s) in shares.iter().enumerate().take(3 * n + 1) {
        margin = min_nan(margin, s);
        let s = if s.is_nan() { f64::INFINITY } else { s };
        if s < best {
            best = s;
            binding = k;
        }
    }
    LaneLimits {
        stroke_margin,
        joint_margin,
        clearance,
        pair,
        margin,
        binding: binding as f64,
    }
}

impl<T: Task<N>, const N: usize, const C: usize> CapabilityOp<'_, T, N, C> {
    /// The capability fields from field index `f` and flag index `g` on.
    #[inline(always)]
    fn write<P: Pack>(
        &self,
        st: &PoseState<P, N>,
        reachable: P::Mask,
        w: &mut Writer<'_, '_>,
        mut f: usize,
        g: usize,
    ) {
        let spec = self.spec;
        let pre = self.prepared;
        let needs_jv =
            !spec.directions.is_empty() || spec.wrench.is_some() || spec.stiffness.is_some();
        if needs_jv {
            let j_v = j_v_of::<P, N, C>(self.frame, st);
            let dn = spec.directions.len();
            // the projections of the last direction, for its opposite
            let mut last = [P::splat(0.0); C];
            for (k, d) in spec.directions.iter().enumerate() {
                let negate = pre.opposite[k];
                if !negate {
                    let mut v = [P::splat(0.0); N];
                    for (x, &c) in v.iter_mut().zip(&d.constant) {
                        *x = P::splat(c);
                    }
                    if let Some((slot, a)) = d.platform {
                        let turned = rotate(&st.pl.r, &a.map(P::splat));
                        for (i, &t) in turned.iter().enumerate() {
                            v[slot + i] = v[slot + i] + t;
                        }
                    }
                    last = lanes::projections(&j_v, &v);
                }
                let (mut alpha, mut binding) =
                    lanes::capability_of(&last, &pre.push, &pre.pull, negate);
                if d.both {
                    let (a2, b2) = lanes::capability_of(&last, &pre.push, &pre.pull, !negate);
                    let second = a2.lt(alpha);
                    alpha = P::select(second, a2, alpha);
                    binding = P::select(second, b2, binding);
                }
                w.value(f, k, alpha);
                w.value(f + 1, k, binding);
            }
            if dn > 0 {
                f += 2;
            }
            if let Some(wr) = &spec.wrench {
                let mut v = [P::splat(0.0); N];
                for (x, &c) in v.iter_mut().zip(wr) {
                    *x = P::splat(c);
                }
                let (factor, binding) = lanes::load_factor(&j_v, &pre.push, &pre.pull, &v);
                w.value(f, 0, factor);
                w.value(f + 1, 0, binding);
                f += 2;
            }
            if spec.stiffness.is_some() {
                self.write_stiffness(&j_v, w, f);
                f += 1;
            }
        }
        if let Some(lim) = &spec.limits {
            self.write_limits::<P>(lim, st, reachable, w, f, g);
        }
    }

    /// Field `min_stiffness` (index `f`): `1 / λ_max` of each part's
    /// compliance block, formed alone; two parts of three solved together.
    /// (Out of line in debug builds, whose frames would not share slots and
    /// overflow a worker's stack; inlined, as every kernel, in release.)
    #[cfg_attr(not(debug_assertions), inline(always))]
    #[cfg_attr(debug_assertions, inline(never))]
    fn write_stiffness<P: Pack>(&self, j_v: &[[P; C]; N], w: &mut Writer<'_, '_>, f: usize) {
        let inv_k = &self.prepared.inv_k;
        let parts = &self.spec.parts;
        let one = P::splat(1.0);
        let mut q = 0;
        while q < parts.len() {
            let part = &parts[q];
            match part.len() {
                1 => {
                    let [l] = eigen::largest_eigenvalues::<P, 1, 1>(
                        [lanes::compliance_block(j_v, inv_k, part)],
                        1,
                    );
                    w.value(f, q, one / l);
                }
                2 => {
                    let [l] = eigen::largest_eigenvalues::<P, 2, 1>(
                        [lanes::compliance_block(j_v, inv_k, part)],
                        2,
                    );
                    w.value(f, q, one / l);
                }
                3 if parts.get(q + 1).is_some_and(|p| p.len() == 3) => {
                    let next = &parts[q + 1];
                    let [a, b] = eigen::largest_eigenvalues::<P, 3, 2>(
                        [
                            lanes::compliance_block(j_v, inv_k, part),
                            lanes::compliance_block(j_v, inv_k, next),
                        ],
                        3,
                    );
                    w.value(f, q, one / a);
                    w.value(f, q + 1, one / b);
                    q += 1;
                }
                3 => {
                    let [l] = eigen::largest_eigenvalues::<P, 3, 1>(
                        [lanes::compliance_block(j_v, inv_k, part)],
                        3,
                    );
                    w.value(f, q, one / l);
                }
                _ => {
                    let cm = lanes::compliance(j_v, inv_k);
                    w.value(f, q, one / lanes::largest_eigenvalue(&cm, part));
                }
            }
            q += 1;
        }
    }

    #[inline(always)]
    fn write_limits<P: Pack>(
        &self,
        lim: &LegLimits,
        st: &PoseState<P, N>,
        reachable: P::Mask,
        w: &mut Writer<'_, '_>,
        f: usize,
        g: usize,
    ) {
        let frame = self.frame;
        let mut turned = [[P::splat(0.0); 3]; N];
        for (t, a) in turned.iter_mut().zip(&lim.platform_axes) {
            *t = rotate(&st.pl.r, &a.map(P::splat));
        }
        let store3 = |v: &[[P; 3]; N]| -> Vec<[P::Array; 3]> {
            v.iter()
                .map(|x| [x[0].store(), x[1].store(), x[2].store()])
                .collect()
        };
        let (rb, p, ax) = (
            store3(&st.legs.rb),
            st.pl.p.map(|x| x.store()),
            store3(&turned),
        );
        let lengths: Vec<P::Array> = st.legs.length.iter().map(|x| x.store()).collect();
        let mut base = [0.0; 3 * MAX_DIM];
        for (i, b) in frame.base.iter().enumerate() {
            base[3 * i..3 * i + 3].copy_from_slice(b);
        }
        let mut base_axes = [0.0; 3 * MAX_DIM];
        for (i, a) in lim.base_axes.iter().enumerate() {
            base_axes[3 * i..3 * i + 3].copy_from_slice(a);
        }
        let width = P::splat(0.0).store().as_ref().len();
        let nan = P::splat(f64::NAN).store();
        let mut out: [P::Array; 5] = [nan; 5];
        let mut angles_out = vec![nan; 2 * N];
        let mut pair_out = [nan; 2];
        for lane in 0..width {
            let mut platform = [0.0; 3 * MAX_DIM];
            let mut platform_axes = [0.0; 3 * MAX_DIM];
            let mut len = [0.0; MAX_DIM];
            for i in 0..N {
                for k in 0..3 {
                    platform[3 * i + k] = p[k].as_ref()[lane] + rb[i][k].as_ref()[lane];
                    platform_axes[3 * i + k] = ax[i][k].as_ref()[lane];
                }
                len[i] = lengths[i].as_ref()[lane];
            }
            let legs = LegSegments {
                base: &base[..3 * N],
                platform: &platform[..3 * N],
                base_axes: &base_axes[..3 * N],
                platform_axes: &platform_axes[..3 * N],
            };
            let mut angles = [0.0; 2 * MAX_DIM];
            let r = lane_limits(lim, &frame.stroke, &len[..N], legs, &mut angles[..2 * N]);
            let values = [
                r.stroke_margin,
                r.joint_margin,
                r.clearance,
                r.margin,
                r.binding,
            ];
            for (o, v) in out.iter_mut().zip(values) {
                o.as_mut()[lane] = v;
            }
            for (o, &a) in angles_out.iter_mut().zip(&angles[..2 * N]) {
                o.as_mut()[lane] = a;
            }
            for (o, &q) in pair_out.iter_mut().zip(&r.pair) {
                o.as_mut()[lane] = f64::from(q);
            }
        }
        let [stroke_margin, joint_margin, clearance, margin, binding] = out.map(|a| P::load(&a));
        let zero = P::splat(0.0);
        for (k, &x) in [stroke_margin, joint_margin, clearance, margin, binding]
            .iter()
            .enumerate()
        {
            w.value(f + k, 0, x);
        }
        if lim.detail {
            for (k, a) in angles_out.iter().enumerate() {
                w.value(f + 5, k, P::load(a));
            }
            for (k, a) in pair_out.iter().enumerate() {
                w.value(f + 6, k, P::load(a));
            }
        }
        let feasible = reachable & zero.le(joint_margin) & zero.le(clearance);
        w.flag::<P>(g, feasible);
    }
}

impl<T: Task<N>, const N: usize, const C: usize> Op<N> for CapabilityOp<'_, T, N, C> {
    #[inline(always)]
    fn run<P: Pack>(&self, first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let joints = Joints::fixed(self.frame);
        let st = state_of(self.frame, self.task, e, &joints);
        check_lengths("poses", first, w.rows(), &st.legs.length)?;
        let reachable = if self.measures {
            let m = measures_from::<P, N, C, T>(self.frame, self.task, &st);
            write_measures(w, &m);
            m.reachable
        } else {
            let mut reachable = st.pl.solved;
            for (&l, &[lo, hi]) in st.legs.length.iter().zip(&self.frame.stroke) {
                reachable = reachable & P::splat(lo).le(l) & l.le(P::splat(hi));
            }
            w.flag::<P>(0, reachable);
            w.flag::<P>(1, st.singular);
            w.flag::<P>(2, st.pl.solved);
            reachable
        };
        let f = if self.measures {
            measure_fields(N).len()
        } else {
            0
        };
        self.write(&st, reachable, w, f, MEASURE_FLAGS.len());
        Ok(())
    }
}

/// The capability over any rows, with or without the measures.
struct CapabilityBatch<'s, S> {
    source: &'s S,
    spec: &'s Capability,
    measures: bool,
    chunk: usize,
}

impl<S: Rows> Visit for CapabilityBatch<'_, S> {
    type Output = Table;
    fn visit<const N: usize, const C: usize, T: Task<N>>(
        self,
        frame: &Frame<N>,
        task: &T,
    ) -> Result<Table> {
        let prepared = self.spec.prepare(N, C)?;
        let rows = self.source.count(N);
        let mut values = if self.measures {
            measure_fields(N)
        } else {
            Vec::new()
        };
        values.extend(self.spec.value_fields(N));
        let mut flags: Vec<&'static str> = MEASURE_FLAGS.to_vec();
        flags.extend(self.spec.flag_fields());
        let mut t = Table::new(rows, &values, &flags)?;
        let op = CapabilityOp::<T, N, C> {
            frame,
            task,
            spec: self.spec,
            prepared: &prepared,
            measures: self.measures,
        };
        self.source.fill::<N, _, _>(task, &op, &mut t, self.chunk)?;
        Ok(t)
    }
}

/// The capability fields (and the flags `reachable`, `singular`, `solved`)
/// at `values` (rows of the machine's task coordinates, flat), on the
/// current rayon pool.
pub fn batch(
    machine: &Machine,
    spec: &Capability,
    values: &[f64],
    inputs: Inputs,
    model: LineModel,
    chunk: usize,
) -> Result<Table> {
    let source = Flat::poses(values, machine.kind().legs())?;
    machine.visit(
        inputs,
        model,
        CapabilityBatch {
            source: &source,
            spec,
            measures: false,
            chunk,
        },
    )
}

/// The grid's fields ([`grid`](super::grid::grid)) and the capability's,
/// in one pass over the poses.
pub fn grid(
    machine: &Machine,
    axes: &[Vec<f64>],
    spec: &Capability,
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
        CapabilityBatch {
            source: &source,
            spec,
            measures: true,
            chunk,
        },
    )?;
    normalise(&mut t, over, Source::<1>::rows(&source))?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::super::ops::{batch as plain_batch, What};
    use super::super::tests::{hexapod, rps3};
    use super::*;
    use crate::core::capability::force::{capability as scalar_capability, ForceLimits};
    use crate::core::capability::small::largest_eigenvalue;
    use crate::core::capability::stiffness::compliance;
    use crate::core::capability::Shape;

    fn spec(n: usize, c: usize, detail: bool) -> Capability {
        let mut up = vec![0.0; n];
        up[2.min(n - 1)] = 1.0;
        Capability {
            max_force: Some((0..c).map(|j| [1e5 + 1e3 * j as f64, 6e4]).collect()),
            directions: vec![
                Direction {
                    constant: up.clone(),
                    platform: None,
                    both: false,
                },
                Direction {
                    constant: vec![0.0; n],
                    platform: if n >= 6 {
                        Some((3, [0.0, 0.0, 1.0]))
                    } else {
                        None
                    },
                    both: true,
                }
                .or_constant(n),
            ],
            wrench: Some(up.iter().map(|x| -2e4 * x + 10.0).collect()),
            stiffness: Some((0..c).map(|j| 1e8 * (1.0 + j as f64)).collect()),
            parts: if n == 6 {
                vec![vec![0, 1, 2], vec![3, 4, 5]]
            } else {
                vec![vec![0], (1..n).collect()]
            },
            limits: Some(LegLimits {
                joint: vec![[0.7, 0.6]; n],
                diameter: vec![0.08; n],
                base_axes: vec![[0.0, 0.0, 1.0]; n],
                platform_axes: vec![[0.0, 0.0, 1.0]; n],
                detail,
            }),
        }
    }

    impl Direction {
        fn or_constant(mut self, n: usize) -> Self {
            if self.platform.is_none() {
                self.constant[n - 1] = 1.0;
            }
            self
        }
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) || (a == 0.0 && b == 0.0)
    }

    fn hexapod_rows() -> Vec<f64> {
        let mut rows = Vec::new();
        for k in 0..23 {
            let t = k as f64 * 0.37;
            rows.extend([
                0.05 * t.sin(),
                -0.04 * t.cos(),
                1.1 + 0.02 * k as f64,
                0.05 * (2.0 * t).sin(),
                -0.06 * t.cos(),
                0.1 * (3.0 * t).sin(),
            ]);
        }
        rows
    }

    #[test]
    fn the_batch_is_the_scalar_kernels_on_the_jacobians() {
        let m = hexapod();
        let rows = hexapod_rows();
        let s = spec(6, 6, true);
        let t = batch(&m, &s, &rows, Inputs::Legs, LineModel::Exact, 5).unwrap();
        let j = plain_batch(
            &m,
            What::Jacobians,
            &rows,
            Inputs::Legs,
            LineModel::Exact,
            5,
        )
        .unwrap();
        let jv = j.value("J_v").unwrap();
        let shape = Shape { m: 6, c: 6 };
        let f = s.max_force.clone().unwrap();
        let lim = ForceLimits::new(
            f.iter().map(|x| x[0]).collect(),
            f.iter().map(|x| x[1]).collect(),
        )
        .unwrap();
        let cap = t.value("capability").unwrap();
        let bind = t.value("capability_binding").unwrap();
        let stiff = t.value("min_stiffness").unwrap();
        let inv_k: Vec<f64> = s
            .stiffness
            .as_ref()
            .unwrap()
            .iter()
            .map(|x| 1.0 / x)
            .collect();
        for p in 0..rows.len() / 6 {
            let jp = &jv[36 * p..36 * p + 36];
            let (a, b) = scalar_capability(jp, shape, &lim, &s.directions[0].constant);
            assert!(same(cap[2 * p], a), "{p}: {} {a}", cap[2 * p]);
            assert_eq!(bind[2 * p], f64::from(b));
            let mut c = [0.0; 36];
            compliance(jp, shape, &inv_k, &mut c);
            for (q, part) in s.parts.iter().enumerate() {
                let want = 1.0 / largest_eigenvalue(&c, 6, part);
                assert!(same(stiff[2 * p + q], want), "{p} {q}");
            }
        }
        assert!(t.flag("feasible").unwrap().iter().any(|&x| x));
        assert_eq!(t.value("joint_angles").unwrap().len(), 12 * rows.len() / 6);
    }

    #[test]
    fn grid_fields_equal_the_batch_at_the_grid_poses() {
        for (m, axes) in [
            (
                hexapod(),
                vec![
                    vec![-0.05, 0.04],
                    vec![0.03],
                    vec![1.05, 1.2, 1.35],
                    vec![-0.05, 0.05],
                    vec![0.02],
                    vec![-0.1, 0.0, 0.15],
                ],
            ),
            (
                rps3(0.6, 0.35),
                vec![vec![0.7, 0.9], vec![-0.1, 0.0, 0.12], vec![-0.2, 0.05]],
            ),
        ] {
            let n = m.kind().legs();
            let s = spec(n, n, false);
            let g = grid(
                &m,
                &axes,
                &s,
                Inputs::Legs,
                LineModel::Exact,
                NormalizeOver::Reachable,
                3,
            )
            .unwrap();
            let plain = super::super::grid::grid(
                &m,
                &axes,
                Inputs::Legs,
                LineModel::Exact,
                NormalizeOver::Reachable,
                3,
            )
            .unwrap();
            for f in &plain.values {
                let v = g.value(f.name).unwrap();
                assert!(
                    v.iter().zip(&f.data).all(|(a, b)| same(*a, *b)),
                    "{}",
                    f.name
                );
            }
            let src = GridRows::new(&axes, &[]);
            let count = Source::<1>::rows(&src);
            let mut rows = Vec::new();
            match n {
                6 => {
                    let mut c = vec![Coords::of([0.0; 6], &[false; 6]); count];
                    Source::<6>::fill(&src, 0, &[false; 6], &mut c);
                    rows.extend(c.iter().flat_map(|r| r.value));
                }
                _ => {
                    let mut c = vec![Coords::of([0.0; 3], &[false; 3]); count];
                    Source::<3>::fill(&src, 0, &[false; 3], &mut c);
                    rows.extend(c.iter().flat_map(|r| r.value));
                }
            }
            let b = batch(&m, &s, &rows, Inputs::Legs, LineModel::Exact, 4).unwrap();
            for f in &b.values {
                let v = g.value(f.name).unwrap();
                assert!(
                    v.iter().zip(&f.data).all(|(a, b)| same(*a, *b)),
                    "{}",
                    f.name
                );
            }
            for name in ["feasible", "reachable", "singular", "solved"] {
                assert_eq!(g.flag(name), b.flag(name), "{name}");
            }
        }
    }

    #[test]
    fn missing_or_bad_data_is_refused() {
        let m = hexapod();
        let rows = hexapod_rows();
        let run = |s: &Capability| batch(&m, s, &rows, Inputs::Legs, LineModel::Exact, 5);
        let mut s = spec(6, 6, false);
        s.max_force = None;
        assert!(run(&s).is_err());
        let mut s = spec(6, 6, false);
        s.directions[0].constant = vec![0.0; 6];
        assert!(run(&s).is_err());
        let mut s = spec(6, 6, false);
        s.parts = vec![vec![6]];
        assert!(run(&s).is_err());
        let mut s = spec(6, 6, false);
        s.limits.as_mut().unwrap().joint[2] = [0.0, 1.0];
        assert!(run(&s).is_err());
        let mut s = spec(6, 6, false);
        s.max_force = Some(vec![[1.0, 1.0]; 5]);
        assert!(run(&s).is_err());
        assert!(run(&Capability::default()).is_ok());
    }
}
