//! The legs' passive-joint and collision limits (module docs).
//!
//! A leg is the segment from its base joint `B` to its platform joint `P`
//! (base frame). Its joint angle at either end is the angle between the
//! leg's direction `P − B` and that joint's axis (rad, in `[0, π]`): a
//! ball or universal joint allows a cone of half-angle `θ_max` about its
//! axis. Two legs collide when their segments come closer than the sum of
//! their radii; pairs that share a joint (an end within [`SHARED_JOINT`])
//! meet there by design and are not checked.

use rayon::prelude::*;

use super::{check_finite, check_values, CHUNK};
use crate::core::error::{Error, Result};

/// Two ends closer than this (m) are one joint.
pub const SHARED_JOINT: f64 = 1e-9;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// The angle between `u` and `a` (rad), `atan2(|u × a|, u · a)`.
pub fn angle(u: V3, a: V3) -> f64 {
    norm(cross(u, a)).atan2(dot(u, a))
}

/// The distance between the segments `[p1, q1]` and `[p2, q2]` (m): the
/// closest points by the clamped normal equations (Ericson, Real-Time
/// Collision Detection, 5.1.9).
pub fn segment_distance(p1: V3, q1: V3, p2: V3, q2: V3) -> f64 {
    let d1 = sub(q1, p1);
    let d2 = sub(q2, p2);
    let r = sub(p1, p2);
    let a = dot(d1, d1);
    let e = dot(d2, d2);
    let f = dot(d2, r);
    let tiny = 1e-300;
    let (s, t) = if a <= tiny && e <= tiny {
        (0.0, 0.0)
    } else if a <= tiny {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = dot(d1, r);
        if e <= tiny {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = dot(d1, d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let c1 = [p1[0] + d1[0] * s, p1[1] + d1[1] * s, p1[2] + d1[2] * s];
    let c2 = [p2[0] + d2[0] * t, p2[1] + d2[1] * t, p2[2] + d2[2] * t];
    norm(sub(c1, c2))
}

/// One pose's legs (each slice `3 n` values, leg after leg).
#[derive(Debug, Clone, Copy)]
pub struct Legs<'a> {
    /// Base joints `B_i` (m, base frame).
    pub base: &'a [f64],
    /// Platform joints `P_i` (m, base frame).
    pub platform: &'a [f64],
    /// The base joints' axes (base frame; any length but zero).
    pub base_axes: &'a [f64],
    /// The platform joints' axes (base frame).
    pub platform_axes: &'a [f64],
}

fn v(s: &[f64], i: usize) -> V3 {
    [s[3 * i], s[3 * i + 1], s[3 * i + 2]]
}

/// The joint angles `(base, platform)` of each of `n` legs into `angles`
/// (`2 n`), and the least clearance between two legs (distance minus the
/// two radii, m) with that pair (`[-1, -1]` and +inf when no pair is
/// checked).
pub fn leg_limits(
    legs: Legs<'_>,
    n: usize,
    diameter: &[f64],
    angles: &mut [f64],
) -> (f64, [i32; 2]) {
    for i in 0..n {
        let u = sub(v(legs.platform, i), v(legs.base, i));
        angles[2 * i] = angle(u, v(legs.base_axes, i));
        angles[2 * i + 1] = angle(u, v(legs.platform_axes, i));
    }
    let mut least = f64::INFINITY;
    let mut pair = [-1, -1];
    for i in 0..n {
        let (bi, pi) = (v(legs.base, i), v(legs.platform, i));
        for j in i + 1..n {
            let (bj, pj) = (v(legs.base, j), v(legs.platform, j));
            let shared = [(bi, bj), (bi, pj), (pi, bj), (pi, pj)]
                .iter()
                .any(|&(x, y)| norm(sub(x, y)) <= SHARED_JOINT);
            if shared {
                continue;
            }
            let c = segment_distance(bi, pi, bj, pj) - 0.5 * (diameter[i] + diameter[j]);
            if c < least || c.is_nan() {
                least = c;
                pair = [i as i32, j as i32];
                if c.is_nan() {
                    return (f64::NAN, [-1, -1]);
                }
            }
        }
    }
    (least, pair)
}

/// The outputs of [`limits_batch`], one entry (or block) per pose.
pub struct LimitBuffers<'a> {
    /// Joint angles `(base, platform)` per leg, `2 n` per pose (rad).
    pub angles: &'a mut [f64],
    /// The least clearance (m).
    pub clearance: &'a mut [f64],
    /// The pair of legs with it, 2 per pose.
    pub pair: &'a mut [i32],
}

/// [`leg_limits`] at every pose: each of `base`, `platform`, `base_axes`,
/// `platform_axes` holds `3 n` values per pose; `diameter` the `n` legs'
/// diameters (m, at least 0). Errors name the argument and flat index.
pub fn limits_batch(
    n: usize,
    base: &[f64],
    platform: &[f64],
    base_axes: &[f64],
    platform_axes: &[f64],
    diameter: &[f64],
    out: LimitBuffers<'_>,
) -> Result<()> {
    if n == 0 || !base.len().is_multiple_of(3 * n) {
        return Err(Error::Shape {
            argument: "base",
            expected: format!("poses of {n} legs"),
            got: base.len().to_string(),
        });
    }
    let poses = base.len() / (3 * n);
    for (name, a) in [
        ("base", base),
        ("platform", platform),
        ("base_axes", base_axes),
        ("platform_axes", platform_axes),
    ] {
        if a.len() != poses * 3 * n {
            return Err(Error::Shape {
                argument: name,
                expected: format!("{poses} poses of {n} legs"),
                got: a.len().to_string(),
            });
        }
        check_finite(name, a)?;
    }
    for (name, a) in [("base_axes", base_axes), ("platform_axes", platform_axes)] {
        if let Some(index) = a.chunks(3).position(|x| x.iter().all(|&c| c == 0.0)) {
            return Err(Error::Invalid {
                argument: name,
                message: format!("axis [{index}] is zero"),
            });
        }
    }
    check_values("leg_diameter", diameter, n, 0.0, false)?;
    if out.angles.len() != poses * 2 * n
        || out.clearance.len() != poses
        || out.pair.len() != 2 * poses
    {
        return Err(Error::Shape {
            argument: "out",
            expected: format!("{poses} poses"),
            got: "another size".into(),
        });
    }
    let w = 3 * n;
    out.angles
        .par_chunks_mut(CHUNK * 2 * n)
        .zip(out.clearance.par_chunks_mut(CHUNK))
        .zip(out.pair.par_chunks_mut(CHUNK * 2))
        .enumerate()
        .for_each(|(k, ((an, cl), pa))| {
            for r in 0..cl.len() {
                let p = k * CHUNK + r;
                let s = p * w..(p + 1) * w;
                let legs = Legs {
                    base: &base[s.clone()],
                    platform: &platform[s.clone()],
                    base_axes: &base_axes[s.clone()],
                    platform_axes: &platform_axes[s],
                };
                let (c, pr) = leg_limits(legs, n, diameter, &mut an[r * 2 * n..(r + 1) * 2 * n]);
                cl[r] = c;
                pa[2 * r] = pr[0];
                pa[2 * r + 1] = pr[1];
            }
        });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_of_known_segments() {
        let o = [0.0; 3];
        // crossing at right angles 1 apart
        let d = segment_distance(o, [2.0, 0.0, 0.0], [1.0, -1.0, 1.0], [1.0, 1.0, 1.0]);
        assert!((d - 1.0).abs() < 1e-15);
        // parallel, offset by 3, overlapping
        let d = segment_distance(o, [1.0, 0.0, 0.0], [0.5, 3.0, 0.0], [2.0, 3.0, 0.0]);
        assert!((d - 3.0).abs() < 1e-15);
        // collinear, apart by 1 end to end
        let d = segment_distance(o, [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]);
        assert!((d - 1.0).abs() < 1e-15);
        // a point and a segment
        let d = segment_distance(o, o, [1.0, 1.0, 0.0], [1.0, -1.0, 0.0]);
        assert!((d - 1.0).abs() < 1e-15);
    }

    #[test]
    fn angles_and_pairs() {
        // two vertical legs 1 apart, diameters 0.2 and 0.4; a third sharing leg 0's base
        let base = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let platform = [0.0, 0.0, 1.0, 1.0, 0.0, 1.0, -1.0, 0.0, 1.0];
        let z = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0];
        let legs = Legs {
            base: &base,
            platform: &platform,
            base_axes: &z,
            platform_axes: &z,
        };
        let mut angles = [0.0; 6];
        let (c, pair) = leg_limits(legs, 3, &[0.2, 0.4, 0.0], &mut angles);
        assert!((c - 0.7).abs() < 1e-15, "{c}");
        assert_eq!(pair, [0, 1]);
        assert_eq!(angles[..4], [0.0; 4]);
        assert!((angles[4] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }
}
