//! Results over the whole accepted range of magnitudes (docs/model.md,
//! "Range of magnitudes"): scaled geometries and rates give exactly the
//! scaled results, and lengths beyond the range are refused.

use super::geometry::{Geometry, L5, MAX_LENGTH};
use super::jacobian::Constraint;
use super::kinematics::inverse_kinematics;
use super::measures::{ellipsoid_at, manipulability_at, Inputs, Part, PartMeasures, PoseMeasures};
use super::pose::Pose;
use crate::core::error::Error;

/// The default geometry with every length times `s` and every rate times `w`.
fn scaled(s: f64, w: f64) -> Geometry {
    let geo = Geometry::default_oscillator();
    let times = |v: &nalgebra::Vector3<f64>| [v.x * s, v.y * s, v.z * s];
    let stroke = geo.stroke().map(|[lo, hi]| [lo * s, hi * s]);
    let rates = geo.max_rate().map(|r| r * w);
    let base = Geometry::new(
        geo.base().map(|v| times(&v)),
        geo.platform().map(|v| times(&v)),
        stroke,
        rates,
    )
    .unwrap();
    let j = geo.l5().unwrap();
    let [lo, hi] = j.stroke();
    let d = j.direction();
    let l5 = L5::new(
        times(j.anchor()),
        [d.x, d.y, d.z],
        [lo * s, hi * s],
        j.max_rate() * w,
    )
    .unwrap();
    base.with_l5(l5).unwrap()
}

const POSES: [[f64; 4]; 3] = [
    [0.8, 0.0, 0.0, 0.0],
    [0.75, 0.04, -0.06, 0.2],
    [0.9, -0.1, 0.08, -0.5],
];

fn measures(geo: &Geometry, p: [f64; 4], s: f64, inputs: Inputs) -> PoseMeasures<f64> {
    let pose = Pose::new(p[0] * s, p[1], p[2], p[3]);
    let l5 = geo.default_l5();
    manipulability_at(geo, &pose, l5, Constraint::Exact, inputs).unwrap()
}

const INPUTS: [Inputs; 2] = [Inputs::FixedL5, Inputs::WithL5];

/// `check(unscaled, scaled)` for both parts of every test pose and both
/// inputs, with every rate times `f`.
fn for_rates_times(f: f64, check: impl Fn(PartMeasures<f64>, PartMeasures<f64>)) {
    let (base, geo) = (scaled(1.0, 1.0), scaled(1.0, f));
    for inputs in INPUTS {
        for p in POSES {
            let (a, b) = (
                measures(&base, p, 1.0, inputs),
                measures(&geo, p, 1.0, inputs),
            );
            check(a.trans, b.trans);
            check(a.rot, b.rot);
        }
    }
}

#[test]
fn rates_scaled_by_powers_of_two_scale_the_results_exactly() {
    for k in [-1000, -300, -60, 60, 300, 1000] {
        let f = 2f64.powi(k);
        for_rates_times(f, |x, y| {
            assert_eq!(x.isotropy.to_bits(), y.isotropy.to_bits(), "2^{k}");
            for i in 0..3 {
                assert_eq!(
                    (x.singular_values[i] * f).to_bits(),
                    y.singular_values[i].to_bits()
                );
            }
            // The true volume, rounded: inf where it overflows, 0 where it underflows.
            assert_eq!(x.volume * f * f * f, y.volume, "2^{k}");
            assert!(y.isotropy > 0.1 && y.singular_values[2] > 0.0);
        });
    }
}

#[test]
fn rates_scaled_by_powers_of_ten_keep_the_isotropy() {
    for k in [-300, -170, -100, 100, 200, 300] {
        let f = 10f64.powi(k);
        let rel = |u: f64, v: f64| ((u - v) / u).abs();
        for_rates_times(f, |x, y| {
            assert!(rel(x.isotropy, y.isotropy) < 1e-14, "10^{k}");
            for i in 0..3 {
                assert!(
                    rel(x.singular_values[i] * f, y.singular_values[i]) < 1e-14,
                    "10^{k}"
                );
            }
        });
    }
}

#[test]
fn scaled_geometries_scale_the_results_exactly() {
    // Lengths ×s: J_T is unchanged, J_R scales by 1/s (docs/model.md). The
    // singularity test's rcond of J_ω (columns in m and m²) changes by about
    // 1/s, so the scales stay within a few decades of metres.
    let base = scaled(1.0, 1.0);
    for k in [-16, -5, 7, 20] {
        let s = 2f64.powi(k);
        let geo = scaled(s, 1.0);
        for inputs in INPUTS {
            for p in POSES {
                let (a, b) = (
                    measures(&base, p, 1.0, inputs),
                    measures(&geo, p, s, inputs),
                );
                for i in 0..4 {
                    assert_eq!(
                        (a.lengths[i] * s).to_bits(),
                        b.lengths[i].to_bits(),
                        "2^{k}"
                    );
                }
                assert_eq!(a.trans.singular_values, b.trans.singular_values, "2^{k}");
                assert_eq!(a.trans.isotropy.to_bits(), b.trans.isotropy.to_bits());
                assert_eq!(a.rot.isotropy.to_bits(), b.rot.isotropy.to_bits());
                for i in 0..3 {
                    assert_eq!(
                        (a.rot.singular_values[i] / s).to_bits(),
                        b.rot.singular_values[i].to_bits()
                    );
                }
            }
            let pose = Pose::new(0.8 * s, 0.05, 0.02, 0.1);
            let e = ellipsoid_at(
                &geo,
                &pose,
                geo.default_l5(),
                Part::Rot,
                Constraint::Exact,
                inputs,
            )
            .unwrap();
            let e0 = ellipsoid_at(
                &base,
                &Pose::new(0.8, 0.05, 0.02, 0.1),
                base.default_l5(),
                Part::Rot,
                Constraint::Exact,
                inputs,
            )
            .unwrap();
            assert_eq!(e.directions, e0.directions);
            assert_eq!(e.semi_axes, e0.semi_axes / s);
        }
    }
}

#[test]
fn lengths_beyond_the_range_are_refused_by_name() {
    let geo = Geometry::default_oscillator();
    for z in [1e200, -1e31, 2.0 * MAX_LENGTH] {
        let e = inverse_kinematics(&geo, &Pose::new(z, 0.0, 0.0, 0.0));
        assert!(
            matches!(
                e,
                Err(Error::OutOfRange {
                    argument: "pose",
                    index: 0,
                    ..
                })
            ),
            "{e:?}"
        );
        let e = manipulability_at(
            &geo,
            &Pose::new(0.8, 0.0, 0.0, 0.0),
            z,
            Constraint::Exact,
            Inputs::WithL5,
        );
        assert!(
            matches!(e, Err(Error::OutOfRange { argument: "l5", .. })),
            "{e:?}"
        );
    }
    let ok = inverse_kinematics(&geo, &Pose::new(MAX_LENGTH, 0.0, 0.0, 0.0)).unwrap();
    assert!(ok
        .iter()
        .all(|l| l.is_finite() && (l / MAX_LENGTH - 1.0).abs() < 1e-12));
    let mut base = geo.base().map(|v| [v.x, v.y, v.z]);
    base[2][1] = -1e31;
    let e = Geometry::new(
        base,
        geo.platform().map(|v| [v.x, v.y, v.z]),
        *geo.stroke(),
        *geo.max_rate(),
    );
    assert!(
        matches!(
            e,
            Err(Error::OutOfRange {
                argument: "base",
                index: 7,
                ..
            })
        ),
        "{e:?}"
    );
}
