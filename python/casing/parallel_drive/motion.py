"""The arm in motion: forward dynamics and closed-loop simulation (docs/parallel_drive.md).

The methods :meth:`~casing.parallel_drive.ParallelDriveArm.forward_dynamics`,
:meth:`~casing.parallel_drive.ParallelDriveArm.simulate` and
:meth:`~casing.parallel_drive.ParallelDriveArm.pd_gains` of both arms are
implemented here; their results are the frozen dataclasses
:class:`ForwardDynamics` and :class:`Simulation`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, short_repr
from casing._display import ShortRepr
from casing._memory import check_fits

if TYPE_CHECKING:  # pragma: no cover
    import xarray

_F64 = NDArray[np.float64]
_Bool = NDArray[np.bool_]

#: The joint controllers of :meth:`~casing.parallel_drive.ParallelDriveArm.simulate`.
Controller = Literal["pd+ff", "pd", "computed_torque"]

#: Their names, the default first (defined in the Rust core).
CONTROLLERS: tuple[str, ...] = tuple(_casing.CONTROLLERS)

#: A Cholesky (LDLᵀ) pivot at or below ``PD_RTOL`` times the largest
#: diagonal entry of D means D is not positive definite.
PD_RTOL: float = _casing.PD_RTOL

#: Relative tolerance on the uniform spacing of ``t`` and on ``dt``
#: dividing its step.
GRID_RTOL: float = _casing.GRID_RTOL


#: Copies of a ``(..., T, n)`` array :func:`simulate` holds at once: the
#: native copies of the three desired arrays, the angles, rates and torques
#: it returns, the error (``q_desired - q``), the saturation flags (1/8),
#: and 3/8 for the start states, ``t`` and the allocator (measured: 10.1
#: copies at peak with the three desired arrays copied first).
SIMULATE_COPIES: float = 3 + 3 + 1 + 1 / 8 + 3 / 8


def simulation_bytes(shape: tuple[int, ...], contiguous: int = 0) -> dict[str, int]:
    """The memory :func:`simulate` holds for desired arrays of ``shape``
    ``(..., T, n)`` (bytes, by part; see ``SIMULATE_COPIES``), of which
    ``contiguous`` (0 to 3) are float64 C-contiguous arrays of that shape
    already (the others are copied first)."""
    one = 8 * int(np.prod(shape, dtype=object))
    return {
        "desired trajectories' copies": (3 - contiguous) * one + 3 * one,
        "simulated trajectories": int((SIMULATE_COPIES - 3) * one),
    }


class _Arm(Protocol):
    """What the functions here use of an arm: its public parameters."""

    DOF: ClassVar[int]

    @property
    def I1a(self) -> float: ...
    @property
    def g(self) -> float: ...

    def table(self) -> _F64: ...
    def linearized_inertias(self) -> _F64: ...


@dataclass(frozen=True, eq=False, repr=False)
class ForwardDynamics(ShortRepr):
    """Joint accelerations under given torques.

    Attributes
    ----------
    qdd : ndarray, shape (..., n)
        ``q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − ∂P/∂q)`` (rad/s²); NaN where
        ``singular``.
    singular : ndarray of bool, shape (...)
        Where D(q) is not positive definite: an LDLᵀ pivot at or below
        :data:`PD_RTOL` times D's largest diagonal entry. Only link tables
        that are not sets of rigid bodies, or that have massless links, do
        this (D is a sum of positive semidefinite link terms). Also where
        the accelerations overflow (a rate or torque near 1e300).
    """

    qdd: _F64
    singular: _Bool


def forward_dynamics(qdd: _F64) -> ForwardDynamics:
    """The result of the native forward dynamics (NaN rows where singular).

    A row that overflowed (rates or torques so large that a term is
    infinite) is made NaN and flagged too, never returned as infinities.
    """
    bad = ~np.isfinite(qdd).all(axis=-1)
    if bad.any():
        qdd = qdd.copy()
        qdd[bad] = np.nan
    return ForwardDynamics(qdd, np.asarray(bad, dtype=np.bool_))


@dataclass(frozen=True, eq=False, repr=False)
class Simulation(ShortRepr):
    """A closed-loop simulation of a batch of trajectories.

    Attributes
    ----------
    t : ndarray, shape (T,)
        Sample times (s).
    q, qd : ndarray, shape (..., T, n)
        Joint angles (rad) and rates (rad/s) at the sample times; NaN from
        the first sample of a failed trajectory on.
    tau : ndarray, shape (..., T, n)
        The applied torque at the sample times, after the limits (N·m).
    error : ndarray, shape (..., T, n)
        The tracking error ``q_desired − q`` (rad).
    saturated : ndarray of bool, shape (..., T, n)
        Whether the joint's torque was clipped to its limit at ``t[j]`` or
        at any RK4 evaluation before ``t[j + 1]``.
    failed : ndarray of bool, shape (...)
        Whether D was not positive definite at some evaluation (or the state
        stopped being finite: an unstable gain or step).
    controller : str
        The controller.
    dt : float
        The RK4 step (s).
    """

    t: _F64
    q: _F64
    qd: _F64
    tau: _F64
    error: _F64
    saturated: _Bool
    failed: _Bool
    controller: str
    dt: float

    def to_xarray(self) -> xarray.Dataset:
        """The simulation as an ``xarray.Dataset``: ``q``, ``qd``, ``tau``,
        ``error`` and ``saturated`` over ``(trajectory..., t, joint)`` and
        ``failed`` over the trajectories (dimension ``trajectory`` for one
        leading axis, ``trajectory_0``, ``trajectory_1``, ... for more; none
        for a single trajectory), with units; the controller and ``dt`` as
        attributes. Needs xarray (``pip install "casing[xarray]"``)."""
        try:
            import xarray as xr
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_xarray() needs xarray: pip install 'casing[xarray]' (or pip install xarray)"
            ) from None
        lead = self.failed.ndim
        batch = ("trajectory",) if lead == 1 else tuple(f"trajectory_{k}" for k in range(lead))
        dims = (*batch, "t", "joint")
        fields = {
            "q": ("rad", "joint angles"),
            "qd": ("rad s-1", "joint rates"),
            "tau": ("N m", "applied torque, after the limits"),
            "error": ("rad", "tracking error q_desired - q"),
        }
        data: dict[str, Any] = {
            name: (dims, getattr(self, name), {"units": unit, "long_name": long})
            for name, (unit, long) in fields.items()
        }
        data["saturated"] = (dims, self.saturated, {"long_name": "torque clipped to its limit"})
        data["failed"] = (batch, self.failed, {"long_name": "D not positive definite, or unstable"})
        coords = {
            "t": ("t", self.t, {"units": "s", "long_name": "time"}),
            "joint": ("joint", np.arange(1, self.q.shape[-1] + 1)),
        }
        attrs = {"source": "casing simulate", "controller": self.controller, "dt": self.dt}
        return xr.Dataset(data, coords=coords, attrs=attrs)

    @property
    def max_error(self) -> _F64:
        """The largest ``|error|`` over time per joint (rad), shape ``(..., n)``."""
        out: _F64 = np.abs(self.error).max(axis=-2)
        return out

    @property
    def rms_error(self) -> _F64:
        """The root-mean-square error over the samples per joint (rad), shape ``(..., n)``."""
        out: _F64 = np.sqrt(np.mean(self.error**2, axis=-2))
        return out


def _per_joint(name: str, value: ArrayLike, n: int) -> _F64:
    """``value`` as an ``(n,)`` array (a scalar is the same for every joint)."""
    arr = as_real(name, value)
    if arr.ndim > 1 or (arr.ndim == 1 and arr.shape != (n,)):
        raise ValueError(f"{name} must be a scalar or have shape ({n},), got {arr.shape}")
    return np.ascontiguousarray(np.broadcast_to(arr, (n,)), dtype=np.float64)


def _start(name: str, value: ArrayLike | None, default: _F64, shape: tuple[int, ...]) -> _F64:
    """An initial state broadcast to ``shape`` (``(..., n)``), by default ``default``."""
    if value is None:
        return np.ascontiguousarray(default)
    arr = as_real(name, value)
    try:
        return np.ascontiguousarray(np.broadcast_to(arr, shape))
    except ValueError:
        raise ValueError(
            f"{name} has shape {arr.shape}, which does not broadcast to {shape} "
            "(q_desired's shape without its time axis)"
        ) from None


def simulate(
    arm: _Arm,
    t: ArrayLike,
    q_desired: ArrayLike,
    qd_desired: ArrayLike,
    qdd_desired: ArrayLike,
    *,
    kp: ArrayLike,
    kd: ArrayLike,
    controller: Controller,
    q0: ArrayLike | None,
    qd0: ArrayLike | None,
    dt: float | None,
    tau_max: ArrayLike | None,
    threads: int | None,
) -> Simulation:
    """:meth:`~casing.parallel_drive.ParallelDriveArm.simulate` of ``arm``;
    ``MemoryError`` before anything is allocated for trajectories that would
    not fit (``simulation_bytes``)."""
    n = arm.DOF
    t_ = np.ascontiguousarray(as_real("t", t))
    desired = {"q_desired": q_desired, "qd_desired": qd_desired, "qdd_desired": qdd_desired}
    real = [as_real(name, a) for name, a in desired.items()]
    try:
        full = np.broadcast_shapes(*(a.shape for a in real))
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in zip(desired, real, strict=True))
        raise ValueError(
            f"q_desired, qd_desired and qdd_desired do not broadcast: {shapes}"
        ) from None
    if len(full) >= 2:
        # Checked from the shapes before the broadcast arrays are copied.
        kept = sum(a.shape == full and a.flags.c_contiguous for a in real)
        batch = int(np.prod(full[:-2], dtype=object))
        check_fits(
            f"the simulation of {batch:,} trajector{'y' if batch == 1 else 'ies'} of "
            f"{full[-2]:,} samples",
            simulation_bytes(full, kept),
            "give fewer trajectories (the leading axes of q_desired, qd_desired and "
            "qdd_desired) or fewer samples (t)",
        )
    q_d, qd_d, qdd_d = (np.ascontiguousarray(a) for a in np.broadcast_arrays(*real))
    # The rest of the shapes (T = len(t) >= 2) are checked by the native layer.
    if q_d.ndim < 2 or q_d.shape[-1] != n or q_d.shape[-2] == 0:
        raise ValueError(f"q_desired must have shape (..., T, {n}) with T >= 2, got {q_d.shape}")
    start_shape = q_d.shape[:-2] + (n,)
    q0_ = _start("q0", q0, q_d[..., 0, :], start_shape)
    qd0_ = _start("qd0", qd0, qd_d[..., 0, :], start_shape)
    limits = np.inf if tau_max is None else tau_max
    if dt is not None and (isinstance(dt, bool) or not isinstance(dt, (int, float, np.number))):
        raise TypeError(f"dt must be a real number, got {type(dt).__name__}")
    try:
        step_in = None if dt is None else float(dt)
    except OverflowError:
        raise ValueError(f"dt must divide t's step; got {short_repr(dt)}") from None
    q, qd, tau, saturated, failed, step = _casing.arm_simulate(
        arm.table(),
        arm.I1a,
        arm.g,
        controller,
        t_,
        q_d,
        qd_d,
        qdd_d,
        q0_,
        qd0_,
        _per_joint("kp", kp, n),
        _per_joint("kd", kd, n),
        _per_joint("tau_max", limits, n),
        dt=step_in,
        threads=threads,
    )
    return Simulation(
        t=t_,
        q=q,
        qd=qd,
        tau=tau,
        error=q_d - q,
        saturated=saturated,
        failed=failed,
        controller=controller,
        dt=step,
    )


def pd_gains(arm: _Arm, omega: ArrayLike, zeta: ArrayLike = 1.0) -> tuple[_F64, _F64]:
    """:meth:`~casing.parallel_drive.ParallelDriveArm.pd_gains` of ``arm``."""
    n = arm.DOF
    w = _per_joint("omega", omega, n)
    z = _per_joint("zeta", zeta, n)
    for name, x, ok in (("omega", w, w > 0), ("zeta", z, z >= 0)):
        bad = np.flatnonzero(~(ok & np.isfinite(x)))
        if bad.size:
            what = "a positive" if name == "omega" else "a non-negative"
            k = int(bad[0])
            raise ValueError(f"{name}[{k}] is {x[k]}; it must be {what} finite number")
    inertia = arm.linearized_inertias()
    bad = np.flatnonzero(~(inertia > 0))
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"the constant inertia of joint {k + 1} (linearized_inertias) is {inertia[k]}; "
            "gains from a natural frequency need positive inertias"
        )
    with np.errstate(over="ignore"):
        kp, kd = inertia * w**2, 2.0 * z * w * inertia
    bad = np.flatnonzero(~(np.isfinite(kp) & np.isfinite(kd)))
    if bad.size:
        k = int(bad[0])
        raise ValueError(f"omega[{k}] = {w[k]} and zeta[{k}] = {z[k]} give gains that overflow")
    return kp, kd
