#![allow(clippy::unwrap_used)]
//! Criterion benches of the oscillator core: one pose, a 10⁶-pose grid,
//! forward kinematics of 10⁶ poses and the best l5 of 10⁴ poses.

use std::hint::black_box;
use std::ops::ControlFlow;

use casing::core::batch::normalize::NormalizeOver;
use casing::core::batch::rows::DEFAULT_CHUNK;
use casing::core::mechanism;
use casing::core::mechanism::frame::Frame;
use casing::core::mechanism::tasks::casing_line::LineModel;
use casing::core::numerics::dispatch::{run_on, Isa, Kernel};
use casing::core::numerics::real::Pack;
use casing::core::oscillator::batched::{inverse_kinematics_batch, PerPose};
use casing::core::oscillator::fields::Fields;
use casing::core::oscillator::forward::{
    forward_kinematics_batch, ForwardBuffers, Measured, Settings,
};
use casing::core::oscillator::general;
use casing::core::oscillator::grid::{evaluate_grid, GridAxes, GridOptions};
use casing::core::oscillator::measures::{manipulability, Inputs};
use casing::core::oscillator::pose::Trig;
use casing::core::oscillator::redundancy::{
    best_l5_batch, BestBuffers, Objective, DEFAULT_SAMPLES,
};
use casing::core::oscillator::sweep::PoseList;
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
    let opts = GridOptions::new(Fields::ALL);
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
    let machine = general::machine(&geo, geo.default_l5()).unwrap();
    let m_axes = [
        linspace(0.6, 1.0, 10),
        linspace(-10.0 * d, 10.0 * d, 20),
        linspace(-10.0 * d, 10.0 * d, 50),
        linspace(-15.0 * d, 15.0 * d, 100),
    ];
    g.bench_function("10^6 poses, every field, general kernel", |b| {
        b.iter(|| {
            mechanism::grid::grid(
                &machine,
                black_box(&m_axes),
                mechanism::Inputs::Legs,
                LineModel::Exact,
                NormalizeOver::Reachable,
                DEFAULT_CHUNK,
            )
            .unwrap()
        })
    });
    g.finish();
}

/// The per-pose kernel alone (no output written) over `trig`, in blocks of
/// the path's lanes: what the grid's time per pose is bounded by. The
/// oscillator's kernel is the general model's ([`general`]).
struct KernelOnly<'a> {
    geo: &'a Geometry,
    frame: &'a Frame<4>,
    trig: &'a [Trig<f64>],
}

impl Kernel for KernelOnly<'_> {
    type Output = f64;
    #[inline(always)]
    fn run<P: Pack>(self) -> f64 {
        let width = P::splat(0.0).store().as_ref().len();
        let mut sum = P::splat(0.0);
        let l5 = P::splat(self.geo.default_l5());
        for block in self.trig.chunks_exact(width) {
            // A macro, not a closure: a closure left out of line would lose
            // the path's target features.
            macro_rules! lanes {
                ($field:ident) => {{
                    let mut a = P::splat(0.0).store();
                    for (x, t) in a.as_mut().iter_mut().zip(block) {
                        *x = t.$field;
                    }
                    P::load(&a)
                }};
            }
            let t = Trig {
                z: lanes!(z),
                sr: lanes!(sr),
                cr: lanes!(cr),
                sp: lanes!(sp),
                cp: lanes!(cp),
                sy: lanes!(sy),
                cy: lanes!(cy),
            };
            let line = general::line(Constraint::Exact);
            let m = general::pose_measures::<P, 4>(self.frame, &line, &t, l5);
            sum = sum + m.trans.isotropy + m.rot.volume;
        }
        sum.store().as_ref().iter().sum()
    }
}

/// The kernel alone on every instruction-set path this CPU has, the paths
/// interleaved sample by sample within one process (one thread).
fn kernel_paths(c: &mut Criterion) {
    let geo = Geometry::default_oscillator();
    let trig: Vec<Trig<f64>> = workspace_poses(16 * 4096)
        .into_iter()
        .map(|p| Pose::from_array(p).trig())
        .collect();
    let frame = general::frame(&geo, Inputs::FixedL5).unwrap();
    let mut g = c.benchmark_group("kernel");
    g.throughput(Throughput::Elements(trig.len() as u64));
    g.sample_size(20);
    for isa in Isa::ALL.into_iter().filter(|isa| isa.supported()) {
        g.bench_function(
            format!("{} poses, one thread, {}", trig.len(), isa.name()),
            |b| {
                b.iter(|| {
                    run_on(
                        isa,
                        KernelOnly {
                            geo: &geo,
                            frame: &frame,
                            trig: black_box(&trig),
                        },
                    )
                    .ok()
                })
            },
        );
    }
    g.finish();
}

/// `n` poses spread over the default workspace (deterministic).
fn workspace_poses(n: usize) -> Vec<[f64; 4]> {
    let d = std::f64::consts::PI / 180.0;
    (0..n)
        .map(|i| {
            let x = i as f64;
            [
                0.6 + 0.4 * (x * 0.618_034).fract(),
                10.0 * d * (2.0 * (x * 0.414_214).fract() - 1.0),
                10.0 * d * (2.0 * (x * 0.732_051).fract() - 1.0),
                15.0 * d * (2.0 * (x * 0.236_068).fract() - 1.0),
            ]
        })
        .collect()
}

fn forward(c: &mut Criterion) {
    let geo = Geometry::default_oscillator();
    let n = 1_000_000;
    let poses = workspace_poses(n);
    let mut flat = vec![0.0; 4 * n];
    inverse_kinematics_batch(&geo, &poses, PerPose(None), &mut flat, DEFAULT_CHUNK).unwrap();
    let lengths: Vec<[f64; 4]> = flat
        .chunks_exact(4)
        .map(|l| [l[0], l[1], l[2], l[3]])
        .collect();
    let (mut p, mut conv, mut it, mut res, mut within) = (
        vec![0.0; 4 * n],
        vec![false; n],
        vec![0i64; n],
        vec![0.0; n],
        vec![false; n],
    );
    let mut g = c.benchmark_group("forward_kinematics");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    g.bench_function("10^6 poses from the neutral pose", |b| {
        b.iter(|| {
            let input = Measured {
                lengths: black_box(&lengths),
                l5: PerPose(None),
                initial: None,
            };
            let out = ForwardBuffers {
                poses: &mut p,
                converged: &mut conv,
                iterations: &mut it,
                residual: &mut res,
                within_stroke: &mut within,
            };
            forward_kinematics_batch(&geo, input, Settings::default(), out, DEFAULT_CHUNK).unwrap()
        })
    });
    g.finish();
    // Only when the bench ran: a filter (`cargo bench -- kernel`) skips it
    // and leaves the buffers as they were.
    if it.iter().any(|&i| i > 0) {
        assert!(
            conv.iter().all(|&c| c),
            "forward kinematics did not converge"
        );
    }
}

fn best_l5(c: &mut Criterion) {
    let geo = Geometry::default_oscillator();
    let n = 10_000;
    let poses = workspace_poses(n);
    let mut l5 = vec![0.0; n];
    let mut g = c.benchmark_group("best_l5");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for objective in [Objective::Margin, Objective::RotIsotropy] {
        g.bench_function(format!("10^4 poses, {objective:?}"), |b| {
            b.iter(|| {
                let out = BestBuffers {
                    l5: Some(&mut l5),
                    ..Default::default()
                };
                let src = PoseList(black_box(&poses));
                best_l5_batch(
                    &geo,
                    &src,
                    objective,
                    Constraint::Exact,
                    DEFAULT_SAMPLES,
                    0,
                    n,
                    out,
                    256,
                )
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, one_pose, kernel_paths, grid, forward, best_l5);

criterion_main!(benches);
