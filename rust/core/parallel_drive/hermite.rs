//! The desired trajectory between its samples: the quintic Hermite
//! interpolant of the sampled angles, rates and accelerations (the one C²
//! piecewise quintic through them), which reproduces any polynomial of
//! degree at most five between two samples exactly.

use super::wide::Wide;

/// Desired joint values at one time (or at one time of a block of
/// trajectories): angle, rate, acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<const N: usize, T = f64> {
    /// `q_d` (rad).
    pub q: [T; N],
    /// `q̇_d` (rad/s).
    pub v: [T; N],
    /// `q̈_d` (rad/s²).
    pub a: [T; N],
}

impl<const N: usize, T: Wide> Sample<N, T> {
    /// Zeros.
    pub fn zero() -> Self {
        let z = [T::splat(0.0); N];
        Sample { q: z, v: z, a: z }
    }
}

/// Weights of the quintic Hermite interpolant at a fraction `s` of an
/// interval of length `h`: the value, rate and acceleration there are
/// `Σ w_k y_k` over `y = (q_0, q̇_0, q̈_0, q_1, q̇_1, q̈_1)` of its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hermite {
    /// For the value.
    pub q: [f64; 6],
    /// For the rate.
    pub v: [f64; 6],
    /// For the acceleration.
    pub a: [f64; 6],
}

impl Hermite {
    /// The weights at `s` in `[0, 1]` of an interval of `h` seconds.
    pub fn at(s: f64, h: f64) -> Self {
        let (s2, s3) = (s * s, s * s * s);
        let (s4, s5) = (s3 * s, s3 * s2);
        // Basis of the value: h0, h1 (rate), h2 (acceleration) at s = 0 and
        // h3, h4, h5 at s = 1; each is 1 in its own slot and 0 in the others.
        let b = [
            1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5,
            10.0 * s3 - 15.0 * s4 + 6.0 * s5,
            -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
            0.5 * s3 - s4 + 0.5 * s5,
        ];
        let db = [
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4,
            30.0 * s2 - 60.0 * s3 + 30.0 * s4,
            -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
            1.5 * s2 - 4.0 * s3 + 2.5 * s4,
        ];
        let ddb = [
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            1.0 - 9.0 * s + 18.0 * s2 - 10.0 * s3,
            60.0 * s - 180.0 * s2 + 120.0 * s3,
            -24.0 * s + 84.0 * s2 - 60.0 * s3,
            3.0 * s - 12.0 * s2 + 10.0 * s3,
        ];
        // The rate slots carry h, the acceleration slots h², and d/dt = (1/h) d/ds.
        let power = [0, 1, 2, 0, 1, 2];
        let scaled =
            |w: [f64; 6], shift: i32| std::array::from_fn(|k| w[k] * h.powi(power[k] - shift));
        Hermite {
            q: scaled(b, 0),
            v: scaled(db, 1),
            a: scaled(ddb, 2),
        }
    }

    /// The interpolated sample between `start` and `end`.
    #[inline(always)]
    pub fn apply<const N: usize, T: Wide>(
        &self,
        start: &Sample<N, T>,
        end: &Sample<N, T>,
    ) -> Sample<N, T> {
        let mut out = Sample::zero();
        for (o, w) in [
            (&mut out.q, &self.q),
            (&mut out.v, &self.v),
            (&mut out.a, &self.a),
        ] {
            let w = w.map(T::splat);
            for (i, o) in o.iter_mut().enumerate() {
                *o = w[0] * start.q[i]
                    + w[1] * start.v[i]
                    + w[2] * start.a[i]
                    + w[3] * end.q[i]
                    + w[4] * end.v[i]
                    + w[5] * end.a[i];
            }
        }
        out
    }
}
