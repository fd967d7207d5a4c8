//! Checks of the arm in motion inside the core: the model terms against the
//! inverse dynamics, forward dynamics against its inverse, the Hermite
//! interpolant against polynomials, and the simulation's batching, limits,
//! failures and errors. The integrator against scipy and energy
//! conservation, and the design, are checked from Python
//! (tests/parallel_drive/).

use super::batch::{evaluate, Model, Quantity};
use super::forward::Terms;
use super::hermite::{Hermite, Sample};
use super::simulate::{default_chunk, simulate, Buffers, Control, Controller, Grid, Trajectories};
use super::tests::{random_arm3, random_six, Rng};
use super::wide::{gather, Wide, LANES};
use super::*;
use crate::core::error::Error;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// `terms(q, q̇)` is D(q) and `τ(q, q̇, 0)`, and inverts the inverse dynamics.
fn check_terms<const N: usize, M: Model<N>>(model: &M, rng: &mut Rng) {
    let q: [f64; N] = rng.angles();
    let qd: [f64; N] = rng.angles();
    let qdd: [f64; N] = rng.angles();
    let t = model.terms(&q, &qd);
    let d = model.mass_matrix(&q);
    let h = model.inverse_dynamics(&q, &qd, &[0.0; N]);
    let scale = d.abs().max() * 10.0;
    for i in 0..N {
        for j in 0..N {
            assert!(close(t.d[i][j], d[(i, j)], 1e-13), "D{i}{j}");
        }
        assert!(
            close(t.h[i], h[i], 1e-12 * scale),
            "h{i}: {} vs {}",
            t.h[i],
            h[i]
        );
    }
    let tau = model.inverse_dynamics(&q, &qd, &qdd);
    let (back, ok) = t.acceleration(&tau);
    assert!(ok);
    for i in 0..N {
        assert!(close(back[i], qdd[i], 1e-10), "qdd{i}: {back:?} vs {qdd:?}");
    }
}

#[test]
fn terms_are_the_mass_matrix_and_the_bias_torque() {
    let mut rng = Rng(11);
    for _ in 0..30 {
        let arm = random_arm3(&mut rng);
        check_terms(&arm, &mut rng);
        let six = random_six(&mut rng);
        check_terms(&six, &mut rng);
    }
}

/// `terms_wide` of a block of states is `terms` of each, bitwise.
fn check_blocks<const N: usize, M: Model<N>>(model: &M, q: &[[f64; N]], qd: &[[f64; N]]) {
    let block = model.terms_wide(&gather(q), &gather(qd));
    for k in 0..LANES {
        let one: Terms<N> = model.terms(&q[k], &qd[k]);
        for i in 0..N {
            for j in 0..N {
                assert_eq!(
                    block.d[i][j].lane(k).to_bits(),
                    one.d[i][j].to_bits(),
                    "D{i}{j} lane {k}"
                );
            }
            assert_eq!(
                block.h[i].lane(k).to_bits(),
                one.h[i].to_bits(),
                "h{i} lane {k}"
            );
        }
    }
}

#[test]
fn blocks_of_terms_equal_one_state_at_a_time_bitwise() {
    let mut rng = Rng(12);
    let mut q: Vec<[f64; 3]> = (0..LANES).map(|_| rng.angles()).collect();
    q[2][1] = 3e6; // beyond the polynomial reduction: the standard library
    let qd: Vec<[f64; 3]> = (0..LANES).map(|_| rng.angles()).collect();
    check_blocks(&table1(), &q, &qd);
    let six = random_six(&mut rng);
    let mut q: Vec<[f64; 6]> = (0..LANES).map(|_| rng.angles()).collect();
    q[5][3] = -2e6;
    let qd: Vec<[f64; 6]> = (0..LANES).map(|_| rng.angles()).collect();
    check_blocks(&six, &q, &qd);
}

/// A 3-DOF arm whose D11 vanishes: no joint-1 inertia, and links with
/// neither axial nor transverse moments nor translating mass.
fn degenerate_arm() -> Arm3 {
    let mut t = TABLE1;
    for row in t.iter_mut() {
        row[0] = 0.0;
        row[2] = 0.0;
    }
    t[2][3] = 0.0;
    t[3][3] = 0.0;
    Arm3::new(Params::new(t, 0.0, STANDARD_GRAVITY).unwrap())
}

#[test]
fn forward_dynamics_batches_and_flags_a_singular_mass_matrix_with_nan() {
    let arm = table1();
    let mut rng = Rng(13);
    let n = 37;
    let q: Vec<[f64; 3]> = (0..n).map(|_| rng.angles()).collect();
    let qd: Vec<[f64; 3]> = (0..n).map(|_| rng.angles()).collect();
    let tau: Vec<[f64; 3]> = (0..n).map(|_| rng.angles()).collect();
    for model_is_degenerate in [false, true] {
        let arm = if model_is_degenerate {
            degenerate_arm()
        } else {
            arm
        };
        let mut out = vec![0.0; 3 * n];
        let inputs: [&[[f64; 3]]; 3] = [&q, &qd, &tau];
        evaluate(&arm, Quantity::ForwardDynamics, &inputs, &mut out, 5).unwrap();
        for (k, row) in out.chunks_exact(3).enumerate() {
            let (want, ok) = arm.terms(&q[k], &qd[k]).acceleration(&tau[k]);
            if ok {
                assert_eq!(row, want, "row {k}");
            } else {
                assert!(row.iter().all(|x| x.is_nan()), "row {k}");
            }
            assert_eq!(!ok, model_is_degenerate);
        }
    }
    let mut bad = tau.clone();
    bad[9][2] = f64::NAN;
    let mut out = vec![0.0; 3 * n];
    let inputs: [&[[f64; 3]]; 3] = [&q, &qd, &bad];
    match evaluate(&arm, Quantity::ForwardDynamics, &inputs, &mut out, 5) {
        Err(Error::NonFinite {
            argument, index, ..
        }) => assert_eq!((argument, index), ("tau", 29)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_hermite_interpolant_reproduces_quintics() {
    let mut rng = Rng(14);
    for _ in 0..20 {
        let c: [f64; 6] = std::array::from_fn(|_| rng.next(-2.0, 2.0));
        let (t0, h) = (rng.next(-1.0, 1.0), rng.next(0.01, 2.0));
        let p = |t: f64| (0..6).map(|k| c[k] * t.powi(k as i32)).sum::<f64>();
        let dp = |t: f64| {
            (1..6)
                .map(|k| k as f64 * c[k] * t.powi(k as i32 - 1))
                .sum::<f64>()
        };
        let ddp = |t: f64| {
            (2..6)
                .map(|k| (k * (k - 1)) as f64 * c[k] * t.powi(k as i32 - 2))
                .sum::<f64>()
        };
        let at = |t: f64| Sample {
            q: [p(t)],
            v: [dp(t)],
            a: [ddp(t)],
        };
        let (start, end) = (at(t0), at(t0 + h));
        for s in [0.0, 0.25, 0.5, rng.next(0.0, 1.0), 1.0] {
            let got = Hermite::at(s, h).apply(&start, &end);
            let want = at(t0 + s * h);
            let scale = 1e-12 * (1.0 + t0.abs() + h).powi(5) * 10.0;
            assert!((got.q[0] - want.q[0]).abs() < scale, "q at {s}");
            assert!((got.v[0] - want.v[0]).abs() < scale / h, "v at {s}");
            assert!((got.a[0] - want.a[0]).abs() < scale / (h * h), "a at {s}");
        }
        let ends = [
            Hermite::at(0.0, h).apply(&start, &end),
            Hermite::at(1.0, h).apply(&start, &end),
        ];
        assert_eq!(ends, [start, end]);
    }
}

/// `B` desired trajectories `q_d = c + A sin(ω t)` on `t = j·step`, and
/// initial states off them.
struct Batch<const N: usize> {
    q: Vec<[f64; N]>,
    qd: Vec<[f64; N]>,
    qdd: Vec<[f64; N]>,
    q0: Vec<[f64; N]>,
    qd0: Vec<[f64; N]>,
}

impl<const N: usize> Batch<N> {
    fn new(rng: &mut Rng, b: usize, samples: usize, step: f64) -> Self {
        let mut out = Batch {
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            q0: Vec::new(),
            qd0: Vec::new(),
        };
        for _ in 0..b {
            let c: [f64; N] = rng.angles();
            let amp: [f64; N] = std::array::from_fn(|_| rng.next(0.1, 1.0));
            let w: [f64; N] = std::array::from_fn(|_| rng.next(1.0, 6.0));
            for j in 0..samples {
                let t = j as f64 * step;
                out.q
                    .push(std::array::from_fn(|i| c[i] + amp[i] * (w[i] * t).sin()));
                out.qd
                    .push(std::array::from_fn(|i| amp[i] * w[i] * (w[i] * t).cos()));
                out.qdd.push(std::array::from_fn(|i| {
                    -amp[i] * w[i] * w[i] * (w[i] * t).sin()
                }));
            }
            out.q0
                .push(std::array::from_fn(|i| c[i] + rng.next(-0.1, 0.1)));
            out.qd0.push(std::array::from_fn(|_| rng.next(-0.5, 0.5)));
        }
        out
    }

    fn inputs(&self) -> Trajectories<'_, N> {
        Trajectories {
            q: &self.q,
            qd: &self.qd,
            qdd: &self.qdd,
            q0: &self.q0,
            qd0: &self.qd0,
        }
    }
}

fn run<const N: usize, M: Model<N>>(
    model: &M,
    control: &Control<N>,
    grid: &Grid,
    batch: &Batch<N>,
    chunk: usize,
) -> Result<Buffers, Error> {
    let mut r = Buffers::zeroed(batch.q0.len(), grid.samples * N)?;
    simulate(model, control, grid, &batch.inputs(), r.outputs(), chunk).map(|()| r)
}

fn bits(r: &Buffers) -> Vec<u64> {
    r.q.iter()
        .chain(&r.qd)
        .chain(&r.tau)
        .map(|x| x.to_bits())
        .collect()
}

fn times(samples: usize, step: f64) -> Vec<f64> {
    (0..samples).map(|j| j as f64 * step).collect()
}

#[test]
fn simulations_do_not_depend_on_the_chunk_or_the_lanes() {
    let arm = table1();
    let mut rng = Rng(15);
    let grid = Grid::new(&times(40, 0.01), Some(0.005)).unwrap();
    assert_eq!((grid.substeps, grid.steps()), (2, 78));
    let batch = Batch::<3>::new(&mut rng, 19, 40, 0.01);
    let lin = design::linearized3(arm.params());
    for kind in [Controller::Pd, Controller::PdFf, Controller::ComputedTorque] {
        let control = Control::new(
            kind,
            [400.0; 3],
            [40.0; 3],
            lin,
            [30.0, f64::INFINITY, 20.0],
        )
        .unwrap();
        let reference = run(&arm, &control, &grid, &batch, 1).unwrap();
        for chunk in [3, 8, 16, default_chunk(&grid, 19)] {
            let other = run(&arm, &control, &grid, &batch, chunk).unwrap();
            assert_eq!(bits(&reference), bits(&other), "{kind:?}, chunk {chunk}");
            assert_eq!(reference.saturated, other.saturated);
        }
        assert!(reference.failed.iter().all(|f| !f));
        // The first sample is the initial state; torques respect the limits.
        for (k, q0) in batch.q0.iter().enumerate() {
            assert_eq!(&reference.q[k * 120..k * 120 + 3], q0);
        }
        for (k, (tau, sat)) in reference
            .tau
            .chunks_exact(3)
            .zip(reference.saturated.chunks_exact(3))
            .enumerate()
        {
            assert!(tau[0].abs() <= 30.0 && tau[2].abs() <= 20.0, "sample {k}");
            if tau[0].abs() == 30.0 {
                assert!(sat[0], "sample {k}");
            }
            assert!(!sat[1]);
        }
        assert!(
            reference.saturated.iter().any(|&s| s),
            "{kind:?}: the limits were never hit"
        );
    }
    // The six-axis arm too, with a block of eight and a remainder.
    let six = random_six(&mut rng);
    let batch = Batch::<6>::new(&mut rng, 10, 5, 0.01);
    let grid = Grid::new(&times(5, 0.01), None).unwrap();
    let control = Control::new(
        Controller::Pd,
        [50.0; 6],
        [5.0; 6],
        [1.0; 6],
        [f64::INFINITY; 6],
    )
    .unwrap();
    // Unoptimised, the six-axis kinematics of a block keep every temporary
    // on the stack (several MiB; optimised builds need under 256 KiB), more
    // than a test thread has.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .stack_size(64 << 20)
        .build()
        .unwrap();
    pool.install(|| {
        let one = run(&six, &control, &grid, &batch, 1).unwrap();
        assert_eq!(
            bits(&one),
            bits(&run(&six, &control, &grid, &batch, 64).unwrap())
        );
    });
}

#[test]
fn computed_torque_feedforward_on_the_exact_model_follows_a_quartic_to_rounding() {
    // Without feedback, computed torque makes q̈ = q̈_d(t) through the model
    // (D u + h, then D⁻¹(τ − h)), and RK4 integrates that exactly when q̈_d
    // is quadratic in t (its weights are Simpson's rule), so only rounding
    // is left. (With feedback, the stage states of RK4 are off the
    // trajectory by O(dt²) and the gains act on that: a truncation error,
    // checked against scipy in tests/parallel_drive/.)
    let mut rng = Rng(16);
    let arm = random_arm3(&mut rng);
    let step = 0.002;
    let samples = 501;
    let c: [[f64; 3]; 5] = std::array::from_fn(|_| std::array::from_fn(|_| rng.next(-1.0, 1.0)));
    let mut batch = Batch::<3> {
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        q0: Vec::new(),
        qd0: Vec::new(),
    };
    for j in 0..samples {
        let t = j as f64 * step;
        batch.q.push(std::array::from_fn(|i| {
            (0..5).map(|k| c[k][i] * t.powi(k as i32)).sum()
        }));
        batch.qd.push(std::array::from_fn(|i| {
            (1..5)
                .map(|k| k as f64 * c[k][i] * t.powi(k as i32 - 1))
                .sum()
        }));
        batch.qdd.push(std::array::from_fn(|i| {
            (2..5)
                .map(|k| (k * (k - 1)) as f64 * c[k][i] * t.powi(k as i32 - 2))
                .sum()
        }));
    }
    batch.q0.push(batch.q[0]);
    batch.qd0.push(batch.qd[0]);
    let grid = Grid::new(&times(samples, step), None).unwrap();
    let lin = design::linearized3(arm.params());
    let control = Control::new(
        Controller::ComputedTorque,
        [0.0; 3],
        [0.0; 3],
        lin,
        [f64::INFINITY; 3],
    )
    .unwrap();
    let r = run(&arm, &control, &grid, &batch, 1).unwrap();
    let worst =
        r.q.chunks_exact(3)
            .zip(&batch.q)
            .map(|(q, want)| (0..3).map(|i| (q[i] - want[i]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn a_singular_mass_matrix_fails_the_trajectory_not_the_batch() {
    let arm = degenerate_arm();
    let mut rng = Rng(17);
    let grid = Grid::new(&times(6, 0.01), None).unwrap();
    let batch = Batch::<3>::new(&mut rng, 3, 6, 0.01);
    let control = Control::new(
        Controller::Pd,
        [1.0; 3],
        [1.0; 3],
        [1.0; 3],
        [f64::INFINITY; 3],
    )
    .unwrap();
    let r = run(&arm, &control, &grid, &batch, 1).unwrap();
    assert_eq!(r.failed, [true; 3]);
    assert!(r.q.iter().chain(&r.tau).all(|x| x.is_nan()));
    // A healthy arm in the same batch layout does not fail.
    let r = run(&table1(), &control, &grid, &batch, 1).unwrap();
    assert_eq!(r.failed, [false; 3]);
}

#[test]
fn bad_grids_controls_and_inputs_are_errors() {
    let message = |e: Error| e.to_string();
    assert!(message(Grid::new(&[0.0], None).unwrap_err()).contains("at least 2"));
    assert!(message(Grid::new(&[0.0, 0.1, 0.25], None).unwrap_err()).contains("t[1] = 0.1"));
    assert!(message(Grid::new(&[0.0, -0.1], None).unwrap_err()).contains("must increase"));
    assert!(matches!(
        Grid::new(&[0.0, f64::NAN], None),
        Err(Error::NonFinite {
            argument: "t",
            index: 1,
            ..
        })
    ));
    let t = times(11, 0.01);
    assert_eq!(Grid::new(&t, Some(0.0025)).unwrap().substeps, 4);
    assert!(message(Grid::new(&t, Some(0.003)).unwrap_err()).contains("does not divide"));
    assert!(message(Grid::new(&t, Some(0.02)).unwrap_err()).contains("does not divide"));
    assert!(message(Grid::new(&t, Some(-1.0)).unwrap_err()).contains("positive time step"));

    let ok = [1.0; 3];
    let inf = [f64::INFINITY; 3];
    let pd = Controller::Pd;
    assert!(
        message(Control::new(pd, [1.0, -1.0, 1.0], ok, ok, inf).unwrap_err())
            .starts_with("kp: element 1 is -1")
    );
    assert!(matches!(
        Control::new(pd, ok, [1.0, 1.0, f64::NAN], ok, inf),
        Err(Error::NonFinite {
            argument: "kd",
            index: 2,
            ..
        })
    ));
    assert!(
        message(Control::new(pd, ok, ok, ok, [1.0, 0.0, 1.0]).unwrap_err())
            .starts_with("tau_max: element 1 is 0")
    );
    let ct = Controller::ComputedTorque;
    assert!(
        message(Control::new(ct, ok, ok, [1.0, 0.0, 1.0], inf).unwrap_err())
            .contains("joint 2 has 0")
    );
    assert!(Control::new(pd, ok, ok, [1.0, 0.0, 1.0], inf).is_ok());

    let arm = table1();
    let mut rng = Rng(18);
    let grid = Grid::new(&times(4, 0.01), None).unwrap();
    let control = Control::new(pd, ok, ok, ok, inf).unwrap();
    let mut batch = Batch::<3>::new(&mut rng, 5, 4, 0.01);
    batch.qd0[3][1] = f64::NAN;
    batch.qdd[2 * 4 + 3][0] = f64::INFINITY;
    for chunk in [1, 2, 8] {
        match run(&arm, &control, &grid, &batch, chunk) {
            Err(Error::NonFinite {
                argument, index, ..
            }) => {
                assert_eq!(
                    (argument, index),
                    ("qdd_desired", (2 * 4 + 3) * 3),
                    "chunk {chunk}"
                )
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn the_realisable_table1_is_linearised_and_rigid() {
    let p = Params::new(TABLE1_REALISABLE, TABLE1_I1A, STANDARD_GRAVITY).unwrap();
    for r in design::residuals3(&p) {
        assert!(r.value.abs() < 1e-13, "{r:?}");
    }
    assert_eq!(p.physical_violations(), []);
    assert!(p.non_physical_links().is_empty());
    // Same masses and lengths as Table 1.
    for (row, t1) in p.table().iter().zip(TABLE1) {
        assert_eq!((row[3], row[5]), (t1[3], t1[5]));
    }
    // Table 1 breaks I_a <= I_t1 + I_t2 on links 2, 3 and 4.
    let v = table1().params().physical_violations();
    assert_eq!(
        v.iter().map(|v| (v.row, v.inequality)).collect::<Vec<_>>(),
        [(0, 0), (1, 0), (2, 0)]
    );
    assert!((v[2].amount - 1.45).abs() < 1e-12);
}
