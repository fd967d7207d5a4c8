//! The arm's closed loop simulated over a batch of desired trajectories
//! (the inputs' shapes checked against each other, the RK4 grid, the
//! controller's saturation and failures).

use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::params::{arm, Arm};
use crate::core::batch::pool::with_threads;
use crate::core::parallel_drive::batch::Model;
use crate::core::parallel_drive::design::{linearized3, linearized6};
use crate::core::parallel_drive::simulate::{
    default_chunk, simulate, Buffers, Control, Controller, Grid, Trajectories, INPUTS,
};
use crate::core::parallel_drive::{Arm3, SixAxisArm};
use crate::python::convert::{array, give, rows, shape_str, values, vector, with_tail, Row};
use crate::python::errors::{ArgShape, Locate};
use crate::python::options::{threads, Opt, Threads};

/// The shape the next simulation input should have, if `lead` (its shape
/// without the joint axis) is not it, given the leading shapes `before` of
/// the inputs before it (in `INPUTS` order).
fn shape_problem(
    lead: &[usize],
    before: &[Vec<usize>],
    samples: usize,
    n: usize,
) -> Option<String> {
    match before {
        [] => (lead.last() != Some(&samples))
            .then(|| format!("(..., {samples}, {n}) (T = len(t) = {samples})")),
        [first, ..] if before.len() < 3 => (lead != first.as_slice())
            .then(|| format!("{} like q_desired", shape_str(&with_tail(first, &[n])))),
        [first, ..] => {
            let batch = &first[..first.len() - 1];
            (lead != batch).then(|| {
                format!(
                    "{} (q_desired's without its time axis)",
                    shape_str(&with_tail(batch, &[n]))
                )
            })
        }
    }
}

/// What [`arm_simulate`] returns: q, q̇, τ (`(..., T, n)`), saturated
/// (`(..., T, n)`), failed (`(...)`) and the RK4 step.
type Simulated<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<bool>>,
    Bound<'py, PyArrayDyn<bool>>,
    f64,
);

/// The arrays of one simulation call.
struct SimArgs<'a, 'py> {
    t: &'a PyReadonlyArrayDyn<'py, f64>,
    /// q_desired, qd_desired, qdd_desired, q0, qd0 (in `INPUTS` order).
    arrays: [&'a PyReadonlyArrayDyn<'py, f64>; 5],
    /// kp, kd, tau_max.
    gains: [&'a PyReadonlyArrayDyn<'py, f64>; 3],
    controller: Controller,
    dt: Option<f64>,
    threads: Option<usize>,
}

fn run_simulation<'py, const N: usize, M: Model<N> + Send>(
    py: Python<'py>,
    model: M,
    inertia: [f64; N],
    args: SimArgs<'_, 'py>,
) -> PyResult<Simulated<'py>>
where
    [f64; N]: Row,
{
    let (t_shape, t) = values(args.t)?;
    if t_shape.len() != 1 {
        return Err(PyValueError::new_err(format!(
            "t must have shape (T,), got {}",
            shape_str(&t_shape)
        )));
    }
    let t_shapes = [ArgShape {
        name: "t",
        shape: &t_shape,
        row: 1,
    }];
    let grid = Grid::new(&t, args.dt).at(&t_shapes)?;
    let [kp, kd, tau_max] =
        [("kp", 0), ("kd", 1), ("tau_max", 2)].map(|(name, k)| vector::<N>(name, args.gains[k]));
    let control = Control::new(args.controller, kp?, kd?, inertia, tau_max?);
    let gain_shapes = ["kp", "kd", "tau_max"].map(|name| ArgShape {
        name,
        shape: &[N],
        row: 1,
    });
    let control = control.at(&gain_shapes)?;
    let mut leads: Vec<Vec<usize>> = Vec::new();
    let mut data: Vec<Vec<[f64; N]>> = Vec::with_capacity(INPUTS.len());
    for (name, a) in INPUTS.iter().zip(args.arrays) {
        let (lead, rows) = match rows::<[f64; N]>(name, a, args.threads) {
            Ok(x) => x,
            Err(e) => {
                data.into_iter().for_each(give);
                return Err(e);
            }
        };
        if let Some(want) = shape_problem(&lead, &leads, grid.samples, N) {
            give(rows);
            data.into_iter().for_each(give);
            return Err(PyValueError::new_err(format!(
                "{name} must have shape {want}, got {}",
                shape_str(&with_tail(&lead, &[N]))
            )));
        }
        leads.push(lead);
        data.push(rows);
    }
    let batch = leads[3].iter().product::<usize>();
    let width = grid.samples * N;
    let result = py.detach(move || {
        let [q, qd, qdd, q0, qd0] = [0, 1, 2, 3, 4].map(|k| data[k].as_slice());
        let inputs = Trajectories {
            q,
            qd,
            qdd,
            q0,
            qd0,
        };
        let result = with_threads(args.threads, || {
            let mut out = Buffers::zeroed(batch, width)?;
            let chunk = default_chunk(&grid, batch);
            simulate(&model, &control, &grid, &inputs, out.outputs(), chunk).map(|()| out)
        });
        data.into_iter().for_each(give);
        result.and_then(|r| r)
    });
    let full = with_tail(&leads[0], &[N]);
    let start = with_tail(&leads[3], &[N]);
    let shapes = INPUTS.map(|name| ArgShape {
        name,
        shape: if name.ends_with("desired") {
            &full
        } else {
            &start
        },
        row: N,
    });
    let out = result.at(&shapes)?;
    Ok((
        array(py, out.q, &full)?,
        array(py, out.qd, &full)?,
        array(py, out.tau, &full)?,
        array(py, out.saturated, &full)?,
        array(py, out.failed, &leads[3])?,
        grid.dt(),
    ))
}

/// Simulates the arm's closed loop over a batch of desired trajectories:
/// `t` `(T,)`, `q_desired`, `qd_desired`, `qdd_desired` `(..., T, n)`,
/// `q0`, `qd0` `(..., n)`, `kp`, `kd`, `tau_max` `(n,)`.
#[pyfunction]
#[pyo3(signature = (
    table, i1a, g, controller, t, q_desired, qd_desired, qdd_desired, q0, qd0, kp, kd, tau_max,
    dt=None, threads=None
))]
#[allow(clippy::too_many_arguments)]
pub(super) fn arm_simulate<'py>(
    py: Python<'py>,
    table: PyReadonlyArrayDyn<'py, f64>,
    i1a: f64,
    g: f64,
    controller: Opt<Controller>,
    t: PyReadonlyArrayDyn<'py, f64>,
    q_desired: PyReadonlyArrayDyn<'py, f64>,
    qd_desired: PyReadonlyArrayDyn<'py, f64>,
    qdd_desired: PyReadonlyArrayDyn<'py, f64>,
    q0: PyReadonlyArrayDyn<'py, f64>,
    qd0: PyReadonlyArrayDyn<'py, f64>,
    kp: PyReadonlyArrayDyn<'py, f64>,
    kd: PyReadonlyArrayDyn<'py, f64>,
    tau_max: PyReadonlyArrayDyn<'py, f64>,
    dt: Option<f64>,
    threads: Option<Threads>,
) -> PyResult<Simulated<'py>> {
    let args = SimArgs {
        t: &t,
        arrays: [&q_desired, &qd_desired, &qdd_desired, &q0, &qd0],
        gains: [&kp, &kd, &tau_max],
        controller: controller.0,
        dt,
        threads: self::threads(threads),
    };
    match arm(&table, i1a, g)? {
        Arm::Three(p) => run_simulation::<3, _>(py, Arm3::new(p), linearized3(&p), args),
        Arm::Six(p) => run_simulation::<6, _>(py, SixAxisArm::new(p), linearized6(&p), args),
    }
}
