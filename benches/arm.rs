//! Criterion benches of the parallel-drive arm: inverse dynamics of the
//! 3-DOF arm (Table 1) over 10⁶ samples on the rayon pool and one sample at
//! a time, and of the six-axis arm over 10⁴ samples; closed-loop RK4
//! simulation of batches of trajectories of both arms (throughput in
//! trajectory-steps: trajectories × RK4 steps).

use std::hint::black_box;

use casing::core::parallel_drive::batch::{evaluate, Model, Quantity};
use casing::core::parallel_drive::design::{linearized3, linearized6};
use casing::core::parallel_drive::params::{Params, STANDARD_GRAVITY};
use casing::core::parallel_drive::simulate::{
    default_chunk, simulate, Buffers, Control, Controller, Grid, Trajectories,
};
use casing::core::parallel_drive::{table1, SixAxisArm, TABLE1};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

/// Deterministic samples in [−π, π) (a multiplicative congruential sequence).
fn samples<const N: usize>(n: usize, seed: u64) -> Vec<[f64; N]> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * std::f64::consts::TAU
    };
    (0..n).map(|_| [0.0; N].map(|_| next())).collect()
}

fn arm3(c: &mut Criterion) {
    let arm = table1();
    let n = 1_000_000;
    let (q, qd, qdd) = (samples::<3>(n, 1), samples::<3>(n, 2), samples::<3>(n, 3));
    let mut out = vec![0.0; 3 * n];
    let mut group = c.benchmark_group("arm3_inverse_dynamics");
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(20);
    group.bench_function("batch_1e6", |b| {
        b.iter(|| {
            evaluate(
                black_box(&arm),
                Quantity::InverseDynamics,
                &[&q, &qd, &qdd],
                &mut out,
                4096,
            )
        })
    });
    group.throughput(Throughput::Elements(1));
    group.bench_function("one_sample", |b| {
        b.iter(|| arm.inverse_dynamics(black_box(&q[7]), black_box(&qd[7]), black_box(&qdd[7])))
    });
    group.finish();
}

/// The six-axis bench arm: Table 1 with a light wrist.
fn six_axis_arm() -> Option<SixAxisArm> {
    let mut table = [[0.0; 6]; 7];
    table[..4].copy_from_slice(&TABLE1);
    table[4] = [0.05, 0.04, 0.03, 4.0, 0.05, 0.15];
    table[5] = [0.02, 0.02, 0.02, 2.0, 0.0, 0.1];
    table[6] = [0.01, 0.01, 0.01, 1.0, -0.1, 0.05];
    Params::new(table, 1.8, STANDARD_GRAVITY)
        .ok()
        .map(SixAxisArm::new)
}

fn six_axis(c: &mut Criterion) {
    let Some(arm) = six_axis_arm() else {
        return;
    };
    let n = 10_000;
    let (q, qd, qdd) = (samples::<6>(n, 4), samples::<6>(n, 5), samples::<6>(n, 6));
    let mut out = vec![0.0; 6 * n];
    let mut group = c.benchmark_group("six_axis");
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(20);
    group.bench_function("inverse_dynamics_1e4", |b| {
        b.iter(|| {
            evaluate(
                black_box(&arm),
                Quantity::InverseDynamics,
                &[&q, &qd, &qdd],
                &mut out,
                256,
            )
        })
    });
    let mut mass = vec![0.0; 36 * n];
    group.bench_function("mass_matrix_1e4", |b| {
        b.iter(|| evaluate(black_box(&arm), Quantity::MassMatrix, &[&q], &mut mass, 256))
    });
    group.finish();
}

/// `trajectories` desired trajectories `q_d = c + A sin(ω t)` of `samples`
/// samples 1 ms apart, as `(q_d, q̇_d, q̈_d, q0, q̇0)` rows.
type Desired<const N: usize> = [Vec<[f64; N]>; 5];

fn desired<const N: usize>(trajectories: usize, length: usize) -> Desired<N> {
    let c = samples::<N>(trajectories, 7);
    let mut out: Desired<N> = Default::default();
    for ck in &c {
        for j in 0..length {
            let t = j as f64 * 1e-3;
            let w: [f64; N] = std::array::from_fn(|i| 2.0 + i as f64);
            out[0].push(std::array::from_fn(|i| ck[i] + 0.5 * (w[i] * t).sin()));
            out[1].push(std::array::from_fn(|i| 0.5 * w[i] * (w[i] * t).cos()));
            out[2].push(std::array::from_fn(|i| {
                -0.5 * w[i] * w[i] * (w[i] * t).sin()
            }));
        }
        out[3].push(*ck);
        out[4].push([0.0; N]);
    }
    out
}

fn bench_simulation<const N: usize, M: Model<N>>(
    c: &mut Criterion,
    name: &str,
    model: &M,
    inertia: [f64; N],
    trajectories: usize,
    samples: usize,
) {
    let t: Vec<f64> = (0..samples).map(|j| j as f64 * 1e-3).collect();
    let Ok(grid) = Grid::new(&t, None) else {
        return;
    };
    let d = desired::<N>(trajectories, samples);
    let inputs = Trajectories {
        q: &d[0],
        qd: &d[1],
        qdd: &d[2],
        q0: &d[3],
        qd0: &d[4],
    };
    let Ok(mut out) = Buffers::zeroed(trajectories, samples * N) else {
        return;
    };
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements((trajectories * grid.steps()) as u64));
    group.sample_size(10);
    for kind in [Controller::PdFf, Controller::ComputedTorque] {
        let kp = inertia.map(|j| j * 400.0);
        let kd = inertia.map(|j| j * 40.0);
        let Ok(control) = Control::new(kind, kp, kd, inertia, [f64::INFINITY; N]) else {
            return;
        };
        let label = format!("{}_{trajectories}x{}", kind_name(kind), grid.steps());
        group.bench_function(label, |b| {
            b.iter(|| {
                simulate(
                    black_box(model),
                    &control,
                    &grid,
                    &inputs,
                    out.outputs(),
                    default_chunk(&grid, trajectories),
                )
            })
        });
    }
    group.finish();
}

fn kind_name(kind: Controller) -> &'static str {
    match kind {
        Controller::PdFf => "pd_ff",
        Controller::Pd => "pd",
        Controller::ComputedTorque => "computed_torque",
    }
}

fn simulation(c: &mut Criterion) {
    let arm = table1();
    let lin = linearized3(arm.params());
    bench_simulation(c, "arm3_simulate", &arm, lin, 1024, 1001);
    if let Some(six) = six_axis_arm() {
        let lin6 = linearized6(six.params()).map(|j| j.abs().max(0.01));
        bench_simulation(c, "six_axis_simulate", &six, lin6, 64, 501);
    }
}

criterion_group!(benches, arm3, six_axis, simulation);
criterion_main!(benches);
