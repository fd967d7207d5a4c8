//! Batched, parallel inverse kinematics and Jacobians over a slice of poses
//! (each with its l5, where the geometry has one), written into
//! caller-owned row-major buffers (NumPy's layout).

use super::general;
use super::geometry::{Geometry, ACTUATORS};
use super::jacobian::{jacobians_with, Constraint};
use super::kinematics::{check_l5, check_lengths, check_pose, legs_of};
use super::pose::Pose;
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, split_opt, Rows};
use crate::core::error::{Error, Result};

/// Errors name the poses argument so.
const POSES: &str = "poses";

/// One l5 per pose, or none (every pose at the geometry's mid-stroke).
#[derive(Debug, Clone, Copy)]
pub struct PerPose<'a>(pub Option<&'a [f64]>);

impl<'a> PerPose<'a> {
    /// Checks that there is one value per pose of `n`, and that the geometry
    /// has an l5 to give them to.
    pub fn check(self, geo: &Geometry, n: usize) -> Result<Self> {
        if let Some(v) = self.0 {
            if geo.l5().is_none() {
                return Err(no_l5());
            }
            check_len("l5", v, n, 1)?;
        }
        Ok(self)
    }

    /// The values of rows `row..`.
    pub fn skip(self, row: usize) -> Self {
        PerPose(self.0.map(|v| &v[row..]))
    }

    /// The validated l5 of row `k` (`first + k` in errors).
    pub fn at(self, geo: &Geometry, first: usize, k: usize) -> Result<f64> {
        match self.0 {
            Some(v) => check_l5("l5", first + k, v[k]),
            None => Ok(geo.default_l5()),
        }
    }
}

/// The error for an l5 given to a geometry without one.
pub fn no_l5() -> Error {
    Error::Invalid {
        argument: "l5",
        message: "the geometry has no l5 actuator".into(),
    }
}

struct IkRows<'a> {
    poses: &'a [[f64; 4]],
    l5: PerPose<'a>,
    lengths: &'a mut [f64],
}

impl Rows for IkRows<'_> {
    fn rows(&self) -> usize {
        self.poses.len()
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (p0, p1) = self.poses.split_at(row);
        let (l0, l1) = self.lengths.split_at_mut(row * ACTUATORS);
        (
            IkRows {
                poses: p0,
                l5: self.l5,
                lengths: l0,
            },
            IkRows {
                poses: p1,
                l5: self.l5.skip(row),
                lengths: l1,
            },
        )
    }
}

/// Actuator lengths for every pose: `lengths[4 i + k] = L_k` of `poses[i]`,
/// with l5 at `l5[i]` (mid-stroke if `None`). Runs on the current rayon pool.
pub fn inverse_kinematics_batch(
    geo: &Geometry,
    poses: &[[f64; 4]],
    l5: PerPose<'_>,
    lengths: &mut [f64],
    chunk: usize,
) -> Result<()> {
    check_len("lengths", lengths, poses.len(), ACTUATORS)?;
    let l5 = l5.check(geo, poses.len())?;
    let rows = IkRows { poses, l5, lengths };
    for_each_chunk(rows, chunk, &|first, r: IkRows<'_>| {
        for (k, (p, out)) in r
            .poses
            .iter()
            .zip(r.lengths.chunks_exact_mut(ACTUATORS))
            .enumerate()
        {
            let t = check_pose(POSES, first + k, &Pose::from_array(*p))?;
            let legs = legs_of(geo, &t, r.l5.at(geo, first, k)?);
            check_lengths(POSES, first + k, &legs.length)?;
            out.copy_from_slice(&legs.length);
        }
        Ok(())
    })
}

/// Row-major output buffers of [`jacobians_batch`], `N` poses each.
pub struct JacobianBuffers<'a> {
    /// `N × 4 × 6`.
    pub j_b: &'a mut [f64],
    /// `N × 6 × 4`.
    pub g: &'a mut [f64],
    /// `N × 4 × 4`.
    pub j_omega: &'a mut [f64],
    /// `N × 4 × 4`.
    pub j_v: &'a mut [f64],
    /// `N × 3 × 4`.
    pub j_t: &'a mut [f64],
    /// `N × 3 × 4`.
    pub j_r: &'a mut [f64],
    /// `N × 4`.
    pub lengths: &'a mut [f64],
    /// `N`.
    pub rcond: &'a mut [f64],
    /// `N`.
    pub singular: &'a mut [bool],
    /// `N × 4 × 5`, for a geometry with an l5.
    pub j_v5: Option<&'a mut [f64]>,
    /// `N × 3 × 5`, for a geometry with an l5.
    pub j_t5: Option<&'a mut [f64]>,
    /// `N × 3 × 5`, for a geometry with an l5.
    pub j_r5: Option<&'a mut [f64]>,
}

impl JacobianBuffers<'_> {
    fn check(&self, geo: &Geometry, n: usize) -> Result<()> {
        check_len("j_b", self.j_b, n, 24)?;
        check_len("g", self.g, n, 24)?;
        check_len("j_omega", self.j_omega, n, 16)?;
        check_len("j_v", self.j_v, n, 16)?;
        check_len("j_t", self.j_t, n, 12)?;
        check_len("j_r", self.j_r, n, 12)?;
        check_len("lengths", self.lengths, n, ACTUATORS)?;
        check_len("rcond", self.rcond, n, 1)?;
        check_len("singular", self.singular, n, 1)?;
        let five = [
            ("j_v5", &self.j_v5, 20),
            ("j_t5", &self.j_t5, 15),
            ("j_r5", &self.j_r5, 15),
        ];
        for (name, buf, width) in five {
            match (buf, geo.l5()) {
                (Some(b), Some(_)) => check_len(name, b, n, width)?,
                (None, None) => {}
                _ => {
                    return Err(Error::Invalid {
                        argument: name,
                        message: "is given exactly when the geometry has an l5".into(),
                    })
                }
            }
        }
        Ok(())
    }
}

struct JacRows<'a> {
    poses: &'a [[f64; 4]],
    l5: PerPose<'a>,
    out: JacobianBuffers<'a>,
}

impl Rows for JacRows<'_> {
    fn rows(&self) -> usize {
        self.poses.len()
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (p0, p1) = self.poses.split_at(row);
        let o = self.out;
        let (j_b0, j_b1) = o.j_b.split_at_mut(row * 24);
        let (g0, g1) = o.g.split_at_mut(row * 24);
        let (jw0, jw1) = o.j_omega.split_at_mut(row * 16);
        let (jv0, jv1) = o.j_v.split_at_mut(row * 16);
        let (jt0, jt1) = o.j_t.split_at_mut(row * 12);
        let (jr0, jr1) = o.j_r.split_at_mut(row * 12);
        let (l0, l1) = o.lengths.split_at_mut(row * ACTUATORS);
        let (rc0, rc1) = o.rcond.split_at_mut(row);
        let (s0, s1) = o.singular.split_at_mut(row);
        let (v50, v51) = split_opt(o.j_v5, row * 20);
        let (t50, t51) = split_opt(o.j_t5, row * 15);
        let (r50, r51) = split_opt(o.j_r5, row * 15);
        (
            JacRows {
                poses: p0,
                l5: self.l5,
                out: JacobianBuffers {
                    j_b: j_b0,
                    g: g0,
                    j_omega: jw0,
                    j_v: jv0,
                    j_t: jt0,
                    j_r: jr0,
                    lengths: l0,
                    rcond: rc0,
                    singular: s0,
                    j_v5: v50,
                    j_t5: t50,
                    j_r5: r50,
                },
            },
            JacRows {
                poses: p1,
                l5: self.l5.skip(row),
                out: JacobianBuffers {
                    j_b: j_b1,
                    g: g1,
                    j_omega: jw1,
                    j_v: jv1,
                    j_t: jt1,
                    j_r: jr1,
                    lengths: l1,
                    rcond: rc1,
                    singular: s1,
                    j_v5: v51,
                    j_t5: t51,
                    j_r5: r51,
                },
            },
        )
    }
}

/// Copies a column-major nalgebra matrix into a row-major buffer.
fn write_row_major<R, C, S>(dst: &mut [f64], m: &nalgebra::Matrix<f64, R, C, S>)
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<f64, R, C>,
{
    let cols = m.ncols();
    for (k, x) in dst.iter_mut().enumerate() {
        *x = m[(k / cols, k % cols)];
    }
}

/// All Jacobians for every pose (with l5 at `l5[i]`, mid-stroke if
/// `None`), into `out`. Runs on the current rayon pool.
pub fn jacobians_batch(
    geo: &Geometry,
    poses: &[[f64; 4]],
    l5: PerPose<'_>,
    constraint: Constraint,
    out: JacobianBuffers<'_>,
    chunk: usize,
) -> Result<()> {
    out.check(geo, poses.len())?;
    let l5 = l5.check(geo, poses.len())?;
    let rows = JacRows { poses, l5, out };
    let frame = general::jacobian_frame(geo)?;
    let frame = &frame;
    for_each_chunk(rows, chunk, &|first, r: JacRows<'_>| {
        let mut o = r.out;
        for (k, p) in r.poses.iter().enumerate() {
            let at = r.l5.at(geo, first, k)?;
            let pose = Pose::from_array(*p);
            let j = jacobians_with(geo, frame, constraint, &pose, at, POSES, first + k)?;
            write_row_major(&mut o.j_b[k * 24..(k + 1) * 24], &j.j_b);
            write_row_major(&mut o.g[k * 24..(k + 1) * 24], &j.g);
            write_row_major(&mut o.j_omega[k * 16..(k + 1) * 16], &j.j_omega);
            write_row_major(&mut o.j_v[k * 16..(k + 1) * 16], &j.j_v);
            write_row_major(&mut o.j_t[k * 12..(k + 1) * 12], &j.j_t);
            write_row_major(&mut o.j_r[k * 12..(k + 1) * 12], &j.j_r);
            o.lengths[k * ACTUATORS..(k + 1) * ACTUATORS].copy_from_slice(&j.lengths);
            o.rcond[k] = j.rcond;
            o.singular[k] = j.singular;
            if let (Some(b), Some(m)) = (o.j_v5.as_deref_mut(), &j.j_v5) {
                write_row_major(&mut b[k * 20..(k + 1) * 20], m);
            }
            if let (Some(b), Some(m)) = (o.j_t5.as_deref_mut(), &j.j_t5) {
                write_row_major(&mut b[k * 15..(k + 1) * 15], m);
            }
            if let (Some(b), Some(m)) = (o.j_r5.as_deref_mut(), &j.j_r5) {
                write_row_major(&mut b[k * 15..(k + 1) * 15], m);
            }
        }
        Ok(())
    })
}
