//! Criterion benches of the parallel-drive arm: inverse dynamics of the
//! 3-DOF arm (Table 1) over 10⁶ samples on the rayon pool and one sample at
//! a time, and of the six-axis arm over 10⁴ samples.

use std::hint::black_box;

use casing::core::parallel_drive::batch::{evaluate, Quantity};
use casing::core::parallel_drive::params::{Params, STANDARD_GRAVITY};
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

fn six_axis(c: &mut Criterion) {
    let mut table = [[0.0; 6]; 7];
    table[..4].copy_from_slice(&TABLE1);
    table[4] = [0.05, 0.04, 0.03, 4.0, 0.05, 0.15];
    table[5] = [0.02, 0.02, 0.02, 2.0, 0.0, 0.1];
    table[6] = [0.01, 0.01, 0.01, 1.0, -0.1, 0.05];
    let Ok(params) = Params::new(table, 1.8, STANDARD_GRAVITY) else {
        return;
    };
    let arm = SixAxisArm::new(params);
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

criterion_group!(benches, arm3, six_axis);
criterion_main!(benches);
