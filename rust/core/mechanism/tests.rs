//! The model's tests: a hexapod's Jacobians against finite differences of
//! its inverse kinematics, invariance under relabelling the legs, lanes
//! independent of their neighbours, the 3-RPS in batches, and the grid.

use super::machine::{Inputs, Kind, Machine};
use super::model::Leg;
use super::ops::{batch, What};
use super::table::Table;
use super::tasks::casing_line::LineModel;
use crate::core::batch::normalize::NormalizeOver;

fn radial(n: usize, rb: f64, rp: f64, gap_b: f64, gap_p: f64) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let mut base = Vec::new();
    let mut platform = Vec::new();
    for i in 0..n {
        let pair = (i / 2) as f64 * 2.0 * std::f64::consts::PI / (n / 2) as f64;
        let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
        let tb = pair + sign * gap_b / 2.0;
        // The platform's pairs sit between the base's (rotated by 60°).
        let tp = pair + std::f64::consts::PI / 3.0 * sign + -sign * gap_p / 2.0;
        base.push([rb * tb.cos(), rb * tb.sin(), 0.0]);
        platform.push([rp * tp.cos(), rp * tp.sin(), 0.0]);
    }
    (base, platform)
}

pub fn hexapod() -> Machine {
    let (base, platform) = radial(6, 1.0, 0.6, 0.3, 0.25);
    let legs = base
        .iter()
        .zip(&platform)
        .enumerate()
        .map(|(i, (&b, &p))| Leg {
            base: b,
            platform: p,
            stroke: [0.6, 1.6],
            max_rate: 0.1 + 0.01 * i as f64,
        })
        .collect();
    Machine::new(Kind::Stewart, legs, vec![], vec![]).unwrap()
}

pub fn rps3(rb: f64, rp: f64) -> Machine {
    let mut legs = Vec::new();
    let mut axes = Vec::new();
    for i in 0..3 {
        let (s, c) = (2.0 * std::f64::consts::PI * i as f64 / 3.0).sin_cos();
        legs.push(Leg {
            base: [rb * c, rb * s, 0.0],
            platform: [rp * c, rp * s, 0.0],
            stroke: [0.4, 1.4],
            max_rate: 0.1,
        });
        axes.push([-s, c, 0.0]);
    }
    Machine::new(Kind::Rps3, legs, vec![], axes).unwrap()
}

fn run(m: &Machine, what: What, rows: &[f64]) -> Table {
    batch(m, what, rows, Inputs::Legs, LineModel::Exact, 7).unwrap()
}

fn rotation(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A plain inverse kinematics of a hexapod, for the finite differences.
fn ik(m: &Machine, q: [f64; 6]) -> Vec<f64> {
    let r = rotation(q[3], q[4], q[5]);
    m.legs()
        .iter()
        .map(|leg| {
            let mut s = 0.0;
            for k in 0..3 {
                let rb: f64 = (0..3).map(|j| r[k][j] * leg.platform[j]).sum();
                let l = q[k] + rb - leg.base[k];
                s += l * l;
            }
            s.sqrt()
        })
        .collect()
}

/// `J_T`, `J_R` of a hexapod: a twist `T L̇` moves the pose so that the
/// lengths change by `L̇` (first order), checked on finite differences
/// of a plain inverse kinematics along the twist of each input.
#[test]
fn hexapod_jacobians_move_each_leg_alone() {
    let m = hexapod();
    let q = [0.02, -0.03, 1.1, 0.05, -0.04, 0.1];
    let t = run(&m, What::Jacobians, &q);
    let jt = t.value("J_T").unwrap();
    let jr = t.value("J_R").unwrap();
    let h = 1e-6;
    for c in 0..6 {
        let v = [jt[c], jt[6 + c], jt[12 + c]];
        let w = [jr[c], jr[6 + c], jr[12 + c]];
        // Euler rates of ω: ω = E q̇, E = [E_roll E_pitch E_yaw].
        let (sp, cp) = q[4].sin_cos();
        let (sy, cy) = q[5].sin_cos();
        let e = [[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]];
        // Solve E a = w by Cramer's rule.
        let det = |m: [[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det(e);
        let mut rates = [0.0; 3];
        for (k, r) in rates.iter_mut().enumerate() {
            let mut mk = e;
            for j in 0..3 {
                mk[j][k] = w[j];
            }
            *r = det(mk) / d;
        }
        let step = [v[0], v[1], v[2], rates[0], rates[1], rates[2]];
        let qp: [f64; 6] = std::array::from_fn(|k| q[k] + h * step[k]);
        let qm: [f64; 6] = std::array::from_fn(|k| q[k] - h * step[k]);
        let (lp, lm) = (ik(&m, qp), ik(&m, qm));
        for i in 0..6 {
            let rate = (lp[i] - lm[i]) / (2.0 * h);
            let want = if i == c { 1.0 } else { 0.0 };
            assert!((rate - want).abs() < 1e-7, "input {c}, leg {i}: {rate}");
        }
    }
    assert!(!t.flag("singular").unwrap()[0]);
}

/// Relabelling the legs permutes the inputs: the measures are the same.
#[test]
fn hexapod_measures_do_not_depend_on_leg_order() {
    let m = hexapod();
    let mut legs = m.legs().to_vec();
    legs.reverse();
    legs.swap(0, 3);
    let p = Machine::new(Kind::Stewart, legs, vec![], vec![]).unwrap();
    let q = [
        0.05, 0.02, 1.0, -0.1, 0.08, 0.2, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0,
    ];
    let a = run(&m, What::Measures, &q);
    let b = run(&p, What::Measures, &q);
    for f in [
        "trans.singular_values",
        "trans.volume",
        "rot.isotropy",
        "rot.volume",
    ] {
        for (x, y) in a.value(f).unwrap().iter().zip(b.value(f).unwrap()) {
            assert!((x - y).abs() <= 1e-12 * x.abs(), "{f}: {x} {y}");
        }
    }
}

/// A row's results do not depend on the rows beside it in its block.
#[test]
fn rows_are_independent_of_their_neighbours() {
    for m in [hexapod(), rps3(0.6, 0.35)] {
        let n = m.kind().legs();
        let rows: Vec<f64> = (0..n * 37)
            .map(|i| {
                let k = i % n;
                let x = (i as f64 * 0.37).sin();
                if m.kind().names()[k] == "z" {
                    1.0 + 0.1 * x
                } else {
                    0.1 * x
                }
            })
            .collect();
        for what in [What::Measures, What::Jacobians, What::PlatformPose] {
            let all = run(&m, what, &rows);
            for r in [0, 5, 36] {
                let one = run(&m, what, &rows[n * r..n * r + n]);
                for (fa, fo) in all.values.iter().zip(&one.values) {
                    let w = fo.data.len();
                    let got = &fa.data[w * r..w * r + w];
                    for (x, y) in got.iter().zip(&fo.data) {
                        assert!(x.to_bits() == y.to_bits(), "{} row {r}", fa.name);
                    }
                }
            }
        }
    }
}

/// The 3-RPS in a batch: solved poses with the parasitic yaw of the
/// closed form.
#[test]
fn rps3_batches_solve_or_flag() {
    let m = rps3(0.6, 0.35);
    let t = run(&m, What::PlatformPose, &[0.8, 0.1, 0.2]);
    let pose = t.value("pose").unwrap();
    let solved = t.flag("solved").unwrap();
    assert!(solved[0]);
    let yaw = (0.2f64.sin() * 0.1f64.sin()).atan2(0.2f64.cos() + 0.1f64.cos());
    assert!((pose[5] - yaw).abs() < 1e-14);
    let meas = run(&m, What::Measures, &[0.8, 0.1, 0.2]);
    assert!(meas.value("trans.volume").unwrap()[0].is_finite());
}

/// Bad rows are errors naming the argument and the flat index.
#[test]
fn bad_rows_name_the_argument() {
    let m = hexapod();
    let e = batch(
        &m,
        What::Measures,
        &[0.0, 0.0, 1.0, 0.0, f64::NAN, 0.0],
        Inputs::Legs,
        LineModel::Exact,
        7,
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "poses[4] is NaN; it must be finite");
    let e = batch(
        &m,
        What::Measures,
        &[0.0; 5],
        Inputs::Legs,
        LineModel::Exact,
        7,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("poses has shape"), "{e}");
    let e = batch(
        &m,
        What::Measures,
        &[0.0; 6],
        Inputs::WithGuides,
        LineModel::Exact,
        7,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("inputs:"), "{e}");
    let e = batch(
        &m,
        What::Measures,
        &[0.0; 6],
        Inputs::Legs,
        LineModel::Paper,
        7,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("constraint:"), "{e}");
}

#[test]
fn bad_machines_name_the_field_and_leg() {
    let mut legs = hexapod().legs().to_vec();
    legs[2].stroke = [1.0, 0.5];
    let e = Machine::new(Kind::Stewart, legs.clone(), vec![], vec![]).unwrap_err();
    assert!(e.to_string().starts_with("leg.stroke[2]:"), "{e}");
    legs.pop();
    let e = Machine::new(Kind::Stewart, legs, vec![], vec![]).unwrap_err();
    assert!(e.to_string().contains("has 6 legs, got 5"), "{e}");
    let mut legs = rps3(0.6, 0.3).legs().to_vec();
    legs[0].max_rate = 0.0;
    let e = Machine::new(Kind::Rps3, legs, vec![], vec![[0.0, 1.0, 0.0]; 3]).unwrap_err();
    assert!(e.to_string().starts_with("leg.max_rate[0]:"), "{e}");
}

/// The grid's fields: shapes, and the normalised index within [0, 1].
#[test]
fn grid_over_the_task_axes() {
    let m = rps3(0.6, 0.35);
    let axes = vec![vec![0.7, 0.9], vec![-0.1, 0.0, 0.1], vec![0.0, 0.05]];
    let t = super::grid::grid(
        &m,
        &axes,
        Inputs::Legs,
        LineModel::Exact,
        NormalizeOver::All,
        5,
    )
    .unwrap();
    let idx = t.value("trans.index").unwrap();
    assert_eq!(idx.len(), 12);
    assert!(idx.iter().all(|x| (0.0..=1.0).contains(x)));
    let pi = t.value("trans.volume_norm").unwrap();
    assert!(pi.contains(&1.0) && pi.contains(&0.0));
    // Row 7 = (0.9, -0.1, 0.05): its measures as a batch row.
    let one = run(&m, What::Measures, &[0.9, -0.1, 0.05]);
    assert_eq!(
        t.value("rot.volume").unwrap()[7].to_bits(),
        one.value("rot.volume").unwrap()[0].to_bits()
    );
    let e = super::grid::grid(
        &m,
        &axes[..2],
        Inputs::Legs,
        LineModel::Exact,
        NormalizeOver::All,
        5,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("axes:"), "{e}");
}
