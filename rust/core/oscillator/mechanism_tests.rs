//! The oscillator as a machine of the general model (task "casing line"):
//! the same Jacobians and measures as this module's kernel, bit for bit (up
//! to the sign of a zero), in both constraint models, with and without
//! l5's rate as an input.

use super::geometry::{Geometry, ON_L5};
use super::jacobian::Constraint;
use super::measures::Inputs;
use super::own_kernel::{jacobians_own, manipulability_own};
use super::pose::{test_poses, Pose};
use crate::core::mechanism::ops::{batch, What};
use crate::core::mechanism::tasks::casing_line::LineModel;
use crate::core::mechanism::{self, Guide, Kind, Leg, Machine};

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
                let want = manipulability_own(geo, &pose, l5, constraint, inputs).unwrap();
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
                let jw = jacobians_own(geo, &pose, l5, constraint, "pose", 0).unwrap();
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

/// The oscillator's one-pose calls, now on the general kernel, give what
/// its own kernel gave: every Jacobian (the five-input ones included), the
/// measures, and the ellipsoids' semi-axes, bit for bit (up to the sign of
/// a zero).
#[test]
fn the_one_pose_calls_are_the_own_kernel() {
    use super::jacobian::jacobians_at;
    use super::measures::{ellipsoid_at, manipulability_at, Part};
    let geo = Geometry::default_oscillator();
    let close = |a: &[f64], b: &[f64], what| {
        assert_eq!(a.len(), b.len(), "{what}");
        for (x, y) in a.iter().zip(b) {
            same(*x, *y, what);
        }
    };
    for (k, p) in test_poses(40).iter().enumerate() {
        let pose = Pose::from_array(*p);
        let l5 = 0.16 + 0.3 * k as f64 / 40.0;
        for constraint in [Constraint::Exact, Constraint::Paper] {
            let a = jacobians_at(&geo, &pose, l5, constraint, "pose", 0).unwrap();
            let b = jacobians_own(&geo, &pose, l5, constraint, "pose", 0).unwrap();
            close(a.j_b.as_slice(), b.j_b.as_slice(), "J_b");
            close(a.g.as_slice(), b.g.as_slice(), "G");
            close(a.j_omega.as_slice(), b.j_omega.as_slice(), "J_omega");
            close(a.j_v.as_slice(), b.j_v.as_slice(), "J_v");
            close(a.j_t.as_slice(), b.j_t.as_slice(), "J_T");
            close(a.j_r.as_slice(), b.j_r.as_slice(), "J_R");
            close(
                a.j_v5.unwrap().as_slice(),
                b.j_v5.unwrap().as_slice(),
                "J_v5",
            );
            close(
                a.j_t5.unwrap().as_slice(),
                b.j_t5.unwrap().as_slice(),
                "J_T5",
            );
            close(
                a.j_r5.unwrap().as_slice(),
                b.j_r5.unwrap().as_slice(),
                "J_R5",
            );
            assert_eq!(a.lengths, b.lengths);
            same(a.rcond, b.rcond, "rcond");
            assert_eq!(a.singular, b.singular);
            for inputs in [Inputs::FixedL5, Inputs::WithL5] {
                let m = manipulability_at(&geo, &pose, l5, constraint, inputs).unwrap();
                let w = manipulability_own(&geo, &pose, l5, constraint, inputs).unwrap();
                assert_eq!(m.reachable, w.reachable);
                assert_eq!(m.singular, w.singular);
                assert_eq!(m.lengths, w.lengths);
                for (part, x, y) in [
                    (Part::Trans, &m.trans, &w.trans),
                    (Part::Rot, &m.rot, &w.rot),
                ] {
                    for s in 0..3 {
                        same(x.singular_values[s], y.singular_values[s], "sv");
                    }
                    same(x.volume, y.volume, "volume");
                    same(x.isotropy, y.isotropy, "isotropy");
                    let e = ellipsoid_at(&geo, &pose, l5, part, constraint, inputs).unwrap();
                    for s in 0..3 {
                        same(e.semi_axes[s], y.singular_values[s], "semi-axes");
                    }
                }
            }
        }
    }
    // Without an l5: no five-input Jacobians.
    let without = Geometry::new(
        geo.base().map(Into::into),
        geo.platform().map(Into::into),
        *geo.stroke(),
        *geo.max_rate(),
    )
    .unwrap();
    let pose = Pose::from_array(test_poses(1)[0]);
    let a = jacobians_at(&without, &pose, 0.0, Constraint::Exact, "pose", 0).unwrap();
    let b = jacobians_own(&without, &pose, 0.0, Constraint::Exact, "pose", 0).unwrap();
    assert!(a.j_v5.is_none() && b.j_v5.is_none());
    close(a.j_t.as_slice(), b.j_t.as_slice(), "J_T");
}
