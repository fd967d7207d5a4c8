//! The oscillator as a machine of the general model (task "casing line"):
//! the same Jacobians and measures as this module's kernel, bit for bit (up
//! to the sign of a zero), in both constraint models, with and without
//! l5's rate as an input.

use super::general;
use super::geometry::{Geometry, ON_L5};
use super::jacobian::{jacobians_at, Constraint};
use super::measures::{manipulability_at, Inputs};
use super::pose::{test_poses, Pose, Trig};
use crate::core::mechanism::ops::{batch, What};
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::{self, Guide, Kind, Leg, Machine};
use crate::core::numerics::dispatch::{run_on, Isa, Kernel};
use crate::core::numerics::real::Pack;

/// The machine of a geometry; its l5 a guide held at `l5`.
fn machine(geo: &Geometry, l5: f64) -> Machine {
    let legs = (0..4)
        .map(|i| Leg {
            base: geo.base()[i].into(),
            platform: geo.platform()[i].into(),
            stroke: geo.stroke()[i],
            max_rate: geo.max_rate()[i],
        })
        .collect();
    let guides = geo
        .l5()
        .map(|j| Guide {
            anchor: (*j.anchor()).into(),
            direction: (*j.direction()).into(),
            stroke: j.stroke(),
            max_rate: j.max_rate(),
            legs: ON_L5.to_vec(),
            position: l5,
        })
        .into_iter()
        .collect();
    Machine::new(Kind::CasingOscillator, legs, guides, vec![]).unwrap()
}

fn same(a: f64, b: f64, what: &str) {
    assert!(
        a == b || (a.is_nan() && b.is_nan()),
        "{what}: {a:e} vs {b:e}"
    );
}

fn check(geo: &Geometry, l5: f64) {
    let m = machine(geo, l5);
    let poses = test_poses(40);
    let flat: Vec<f64> = poses.iter().flatten().copied().collect();
    for (constraint, model) in [
        (Constraint::Exact, LineModel::Exact),
        (Constraint::Paper, LineModel::Paper),
    ] {
        let cases: &[(Inputs, mechanism::Inputs)] = if geo.l5().is_some() {
            &[
                (Inputs::FixedL5, mechanism::Inputs::Legs),
                (Inputs::WithL5, mechanism::Inputs::WithGuides),
            ]
        } else {
            &[(Inputs::FixedL5, mechanism::Inputs::Legs)]
        };
        for &(inputs, with) in cases {
            let t = batch(&m, What::Measures, &flat, with, model, 9).unwrap();
            let j = batch(&m, What::Jacobians, &flat, with, model, 9).unwrap();
            let c = m.inputs(with);
            for (k, p) in poses.iter().enumerate() {
                let pose = Pose::from_array(*p);
                let want = manipulability_at(geo, &pose, l5, constraint, inputs).unwrap();
                for (part, w) in [("trans", &want.trans), ("rot", &want.rot)] {
                    let sv = t.value(&format!("{part}.singular_values")).unwrap();
                    for s in 0..3 {
                        same(sv[3 * k + s], w.singular_values[s], part);
                    }
                    same(
                        t.value(&format!("{part}.volume")).unwrap()[k],
                        w.volume,
                        part,
                    );
                    same(
                        t.value(&format!("{part}.isotropy")).unwrap()[k],
                        w.isotropy,
                        part,
                    );
                }
                assert_eq!(t.flag("reachable").unwrap()[k], want.reachable);
                assert_eq!(t.flag("singular").unwrap()[k], want.singular);
                let jw = jacobians_at(geo, &pose, l5, constraint, "pose", 0).unwrap();
                let jv = j.value("J_v").unwrap();
                let jt = j.value("J_T").unwrap();
                let jr = j.value("J_R").unwrap();
                for r in 0..4 {
                    for col in 0..c {
                        let want = if col < 4 {
                            jw.j_v[(r, col)]
                        } else {
                            jw.j_v5.unwrap()[(r, col)]
                        };
                        same(jv[k * 4 * c + r * c + col], want, "J_v");
                    }
                }
                for r in 0..3 {
                    for col in 0..c {
                        let (t_want, r_want) = if col < 4 {
                            (jw.j_t[(r, col)], jw.j_r[(r, col)])
                        } else {
                            (jw.j_t5.unwrap()[(r, col)], jw.j_r5.unwrap()[(r, col)])
                        };
                        same(jt[k * 3 * c + r * c + col], t_want, "J_T");
                        same(jr[k * 3 * c + r * c + col], r_want, "J_R");
                    }
                }
                for r in 0..4 {
                    for col in 0..4 {
                        same(
                            j.value("J_omega").unwrap()[16 * k + 4 * r + col],
                            jw.j_omega[(r, col)],
                            "J_omega",
                        );
                    }
                }
                same(j.value("rcond").unwrap()[k], jw.rcond, "rcond");
            }
        }
    }
}

#[test]
fn the_casing_line_is_the_oscillator() {
    let geo = Geometry::default_oscillator();
    check(&geo, geo.default_l5());
    check(&geo, 0.21);
    let without = Geometry::new(
        geo.base().map(Into::into),
        geo.platform().map(Into::into),
        *geo.stroke(),
        *geo.max_rate(),
    )
    .unwrap();
    check(&without, without.default_l5());
}

/// The general kernel through the oscillator's bridge ([`general`]) in
/// blocks of lanes, every field into `out` (rows of 4 + 3 + 1 + 1 + 3 + 1 +
/// 1 values and 2 flags).
struct Bridge<'a, const C: usize> {
    frame: &'a crate::core::mechanism::frame::Frame<4>,
    line: &'a crate::core::mechanism::tasks::casing_line::CasingLine,
    trig: &'a [Trig<f64>],
    l5: &'a [f64],
}

impl<const C: usize> Kernel for Bridge<'_, C> {
    type Output = Vec<(Vec<f64>, [bool; 2])>;
    fn run<P: Pack>(self) -> Self::Output {
        let width = P::splat(0.0).store().as_ref().len();
        let mut out = Vec::new();
        for (block, l5) in self.trig.chunks(width).zip(self.l5.chunks(width)) {
            let m = block.len();
            let lane = |f: &dyn Fn(usize) -> f64| {
                let mut a = P::splat(0.0).store();
                for (k, x) in a.as_mut().iter_mut().enumerate() {
                    *x = f(k.min(m - 1));
                }
                P::load(&a)
            };
            let t = Trig {
                z: lane(&|k| block[k].z),
                sr: lane(&|k| block[k].sr),
                cr: lane(&|k| block[k].cr),
                sp: lane(&|k| block[k].sp),
                cp: lane(&|k| block[k].cp),
                sy: lane(&|k| block[k].sy),
                cy: lane(&|k| block[k].cy),
            };
            let r = general::pose_measures::<P, C>(self.frame, self.line, &t, lane(&|k| l5[k]));
            let mut values: Vec<P> = r.lengths.to_vec();
            for p in [&r.trans, &r.rot] {
                values.extend(p.singular_values);
                values.push(p.volume);
                values.push(p.isotropy);
            }
            let stored: Vec<_> = values.iter().map(|v| v.store()).collect();
            for k in 0..m {
                out.push((
                    stored.iter().map(|a| a.as_ref()[k]).collect(),
                    [P::mask_lane(r.reachable, k), P::mask_lane(r.singular, k)],
                ));
            }
        }
        out
    }
}

/// The general kernel, as the oscillator's bridge runs it, gives this
/// module's own kernel's every field (up to the sign of a zero) on every
/// instruction-set path, in both constraint models, with and without l5's
/// rate as an input, at an l5 per pose (some outside its stroke), a tail
/// block included.
#[test]
fn the_bridge_is_the_own_kernel_on_every_path() {
    let geo = Geometry::default_oscillator();
    let poses = test_poses(37);
    let n = poses.len();
    let trig: Vec<Trig<f64>> = poses.iter().map(|p| Pose::from_array(*p).trig()).collect();
    let l5: Vec<f64> = (0..n).map(|i| 0.12 + 0.36 * i as f64 / n as f64).collect();
    for (constraint, inputs) in [
        (Constraint::Exact, Inputs::FixedL5),
        (Constraint::Exact, Inputs::WithL5),
        (Constraint::Paper, Inputs::FixedL5),
        (Constraint::Paper, Inputs::WithL5),
    ] {
        let frame = general::frame(&geo, inputs).unwrap();
        let line = general::line(constraint);
        for isa in Isa::ALL.into_iter().filter(|isa| isa.supported()) {
            let got = match inputs {
                Inputs::FixedL5 => run_on(
                    isa,
                    Bridge::<4> {
                        frame: &frame,
                        line: &line,
                        trig: &trig,
                        l5: &l5,
                    },
                )
                .ok(),
                Inputs::WithL5 => run_on(
                    isa,
                    Bridge::<5> {
                        frame: &frame,
                        line: &line,
                        trig: &trig,
                        l5: &l5,
                    },
                )
                .ok(),
            }
            .unwrap();
            let mut reached = 0;
            for (i, (values, flags)) in got.iter().enumerate() {
                let pose = Pose::from_array(poses[i]);
                let w = manipulability_at(&geo, &pose, l5[i], constraint, inputs).unwrap();
                let mut want: Vec<f64> = w.lengths.to_vec();
                for p in [&w.trans, &w.rot] {
                    want.extend(p.singular_values);
                    want.push(p.volume);
                    want.push(p.isotropy);
                }
                let what = format!("{isa:?} {constraint:?} {inputs:?} pose {i}");
                for (&a, &b) in values.iter().zip(&want) {
                    same(a, b, &what);
                }
                assert_eq!(*flags, [w.reachable, w.singular], "{what}");
                reached += usize::from(w.reachable);
            }
            assert!(reached > 0 && reached < n, "{reached} of {n} reachable");
        }
    }
}
