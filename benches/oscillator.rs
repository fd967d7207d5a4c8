#![allow(clippy::unwrap_used)]
//! Criterion benches of the oscillator core: one pose, and a 10⁶-pose grid.

use std::hint::black_box;
use std::ops::ControlFlow;

use casing::core::batch::rows::DEFAULT_CHUNK;
use casing::core::oscillator::fields::{Fields, NormalizeOver};
use casing::core::oscillator::grid::{evaluate_grid, GridAxes, GridOptions};
use casing::core::oscillator::measures::manipulability;
use casing::core::oscillator::{Constraint, Geometry, Pose};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn one_pose(c: &mut Criterion) {
    let geo = Geometry::default_oscillator();
    let pose = Pose::new(0.8, 0.05, -0.03, 0.1);
    c.bench_function("manipulability, one pose", |b| {
        b.iter(|| manipulability(black_box(&geo), black_box(&pose), Constraint::Exact))
    });
}

fn grid(c: &mut Criterion) {
    let geo = Geometry::default_oscillator();
    let d = std::f64::consts::PI / 180.0;
    // 10 × 20 × 50 × 100 = 10⁶ poses over the default workspace.
    let axes = GridAxes::new(
        &linspace(0.6, 1.0, 10),
        &linspace(-10.0 * d, 10.0 * d, 20),
        &linspace(-10.0 * d, 10.0 * d, 50),
        &linspace(-15.0 * d, 15.0 * d, 100),
    )
    .unwrap();
    let opts = GridOptions {
        constraint: Constraint::Exact,
        normalize_over: NormalizeOver::Reachable,
        fields: Fields::ALL,
        chunk: DEFAULT_CHUNK,
        max_bytes: None,
        threads: None,
    };
    let mut g = c.benchmark_group("grid");
    g.throughput(Throughput::Elements(1_000_000));
    g.sample_size(10);
    g.bench_function("10^6 poses, every field", |b| {
        b.iter(|| {
            evaluate_grid(&geo, black_box(&axes), &opts, &mut |_, _| {
                ControlFlow::Continue(())
            })
        })
    });
    g.finish();
}

criterion_group!(benches, one_pose, grid);
criterion_main!(benches);
