"""The two arms: link parameters, vectorised dynamics and the design conditions.

See :mod:`casing.parallel_drive` for the conventions.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, short_repr
from casing._display import link_table
from casing.parallel_drive import motion
from casing.parallel_drive.motion import Controller, ForwardDynamics, Simulation

#: Standard gravity (m/s²), the default ``g``.
STANDARD_GRAVITY: float = _casing.STANDARD_GRAVITY

#: Table 1 gives no ``I1a``; :meth:`ParallelDriveArm.table1` uses this value
#: (kg·m²): a solid cylinder of 40 kg and 0.3 m radius about its axis, a
#: turret sized to the 93 kg of links 2–5. It only adds to D11.
TABLE1_I1A: float = _casing.TABLE1_I1A

#: The columns of a link table, in the order of the paper's Table 1.
COLUMNS: tuple[str, ...] = tuple(_casing.COLUMNS)

#: Units of the design residuals, by name (defined in the Rust core).
RESIDUAL_UNITS: Mapping[str, str] = dict(_casing.RESIDUAL_UNITS)

_F64 = NDArray[np.float64]


class NonPhysicalInertiaWarning(UserWarning):
    """A link's principal moments cannot belong to a rigid body.

    About its centre of mass a body's principal moments are non-negative
    and obey the triangle inequality ``I_i <= I_j + I_k``. Table 1's link 4
    breaks it (``I_a = 2.45 > I_t1 + I_t2 = 1.00``); so do its links 2 and 3 once their moments,
    given about O, are moved to the centre of mass (``I_t − m ρ²``). Such
    arms are accepted, since they are the paper's example.
    """


def _scalar(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise ValueError(f"{name} is too large for a float: {short_repr(value)}") from None


def _broadcast(**arrays: ArrayLike) -> list[_F64]:
    real = [as_real(name, a) for name, a in arrays.items()]
    if all(a.shape == real[0].shape for a in real):
        return real
    try:
        return list(np.broadcast_arrays(*real))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in zip(arrays, real, strict=True))
        raise ValueError(f"{' and '.join(arrays)} do not broadcast: {shapes}") from None


@dataclass(frozen=True, eq=False, init=False)
class _Arm:
    """Link parameters and the vectorised dynamics shared by both arms."""

    I_a: _F64
    I_t1: _F64
    I_t2: _F64
    m: _F64
    rho: _F64
    a: _F64
    I1a: float
    g: float
    _params: tuple[_F64, float, float] = dataclasses.field(init=False, repr=False)

    #: Number of links from link 2 on.
    LINKS: ClassVar[int]
    #: Degrees of freedom.
    DOF: ClassVar[int]

    def __init__(
        self,
        I_a: ArrayLike,
        I_t1: ArrayLike,
        I_t2: ArrayLike,
        m: ArrayLike,
        rho: ArrayLike,
        a: ArrayLike,
        I1a: float,
        g: float = STANDARD_GRAVITY,
    ) -> None:
        columns = dict(zip(COLUMNS, (I_a, I_t1, I_t2, m, rho, a), strict=True))
        for name, value in columns.items():
            arr = np.array(as_real(name, value), dtype=np.float64, copy=True)
            if arr.shape != (self.LINKS,):
                raise ValueError(
                    f"{name} must have shape ({self.LINKS},) (links 2-{self.LINKS + 1}), "
                    f"got {arr.shape}"
                )
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "I1a", _scalar("I1a", I1a))
        object.__setattr__(self, "g", _scalar("g", g))
        table = self.table()
        table.setflags(write=False)
        object.__setattr__(self, "_params", (table, self.I1a, self.g))
        problems = _casing.arm_check(table, self.I1a, self.g)
        if problems:
            warnings.warn("; ".join(problems), NonPhysicalInertiaWarning, stacklevel=2)

    @classmethod
    def from_table(cls, table: ArrayLike, I1a: float, g: float = STANDARD_GRAVITY) -> Self:
        """An arm from a link table, rows links 2, 3, …, columns :data:`COLUMNS`."""
        t = as_real("table", table)
        if t.shape != (cls.LINKS, len(COLUMNS)):
            raise ValueError(f"table must have shape ({cls.LINKS}, 6), got {t.shape}")
        return cls(t[:, 0], t[:, 1], t[:, 2], t[:, 3], t[:, 4], t[:, 5], I1a=I1a, g=g)

    def table(self) -> _F64:
        """The link table, shape ``(LINKS, 6)``: rows links 2, 3, …, columns :data:`COLUMNS`."""
        return np.stack([getattr(self, name) for name in COLUMNS], axis=1)

    def _native(self) -> tuple[_F64, float, float]:
        return self._params

    def _repr_html_(self) -> str:
        """The link table for Jupyter: one row per link (kg·m², kg, m), and
        ``I1a`` and ``g`` in the title."""
        units = {"I_a": "kg m²", "I_t1": "kg m²", "I_t2": "kg m²", "m": "kg", "rho": "m", "a": "m"}
        header = ["link", *(f"{c} ({units.get(c, '')})" for c in COLUMNS)]
        body = [[str(k + 2), *(f"{v:.4g}" for v in row)] for k, row in enumerate(self.table())]
        title = f"{type(self).__name__} (I1a = {self.I1a:.4g} kg m², g = {self.g:.6g} m/s²)"
        return link_table(title, header, body)

    def mass_matrix(self, q: ArrayLike, *, threads: int | None = None) -> _F64:
        """The mass matrix D(q), ``2K = q̇ᵀ D q̇`` (kg·m²).

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint angles (rad).
        threads : int, optional
            Worker threads (default: all cores, or ``RAYON_NUM_THREADS``).

        Returns
        -------
        ndarray, shape (..., n, n)
            Symmetric positive definite for physical parameters.

        Raises
        ------
        ValueError
            For a wrong last axis or a non-finite angle; the message names
            ``q`` and the first bad index.
        """
        return _casing.arm_dynamics(
            *self._native(), "mass_matrix", as_real("q", q), threads=threads
        )

    def coriolis(self, q: ArrayLike, qd: ArrayLike, *, threads: int | None = None) -> _F64:
        """The Coriolis matrix from the Christoffel symbols (N·m·s).

        ``C_ij = Σ_k Γ_ijk q̇_k`` with ``Γ_ijk = ½(∂D_ij/∂q_k + ∂D_ik/∂q_j −
        ∂D_jk/∂q_i)``; with it ``Ḋ − 2C`` is skew-symmetric.

        Parameters
        ----------
        q, qd : array_like, shape (..., n)
            Joint angles (rad) and rates (rad/s), broadcast together.
        threads : int, optional

        Returns
        -------
        ndarray, shape (..., n, n)
        """
        q_, qd_ = _broadcast(q=q, qd=qd)
        return _casing.arm_dynamics(*self._native(), "coriolis", q_, qd_, threads=threads)

    def gravity(self, q: ArrayLike, *, threads: int | None = None) -> _F64:
        """The gravity torque ``∂P/∂q`` (N·m), shape ``(..., n)``."""
        return _casing.arm_dynamics(*self._native(), "gravity", as_real("q", q), threads=threads)

    def potential_energy(self, q: ArrayLike, *, threads: int | None = None) -> _F64:
        """The potential energy P(q) (J), shape ``(...)``.

        Zero with every centre of mass at the height of O; gravity acts
        along −z with magnitude ``g``.
        """
        return _casing.arm_dynamics(
            *self._native(), "potential_energy", as_real("q", q), threads=threads
        )

    def inverse_dynamics(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, threads: int | None = None
    ) -> _F64:
        """Joint torques ``τ = D(q) q̈ + C(q, q̇) q̇ + ∂P/∂q`` (N·m).

        Parameters
        ----------
        q, qd, qdd : array_like, shape (..., n)
            Joint angles (rad), rates (rad/s) and accelerations (rad/s²),
            broadcast together.
        threads : int, optional

        Returns
        -------
        ndarray, shape (..., n)

        Raises
        ------
        ValueError
            For a wrong last axis, arrays that do not broadcast, or a
            non-finite value (the message names the array and the index).
        """
        q_, qd_, qdd_ = _broadcast(q=q, qd=qd, qdd=qdd)
        return _casing.arm_dynamics(
            *self._native(), "inverse_dynamics", q_, qd_, qdd_, threads=threads
        )

    def design_residuals(self) -> dict[str, float]:
        """``left − right`` of each of the paper's design conditions, by name.

        Units are in :data:`RESIDUAL_UNITS` (kg·m² for inertia conditions,
        kg·m for mass balance, m for (25) and (26)); a condition holds when
        its residual is zero.
        """
        return {name: value for name, value, _ in _casing.arm_design_residuals(*self._native())}

    def balance(self, *, rho5: float | None = None, rho4: float | None = None) -> Self:
        """The arm with its centres of mass moved so that it is mass-balanced.

        Keeps ``rho5`` (or ``rho4``) at the given value, by default the
        arm's own ρ5, and solves the paper's balance conditions for the other
        centres of mass; moments and masses are kept.

        Parameters
        ----------
        rho5, rho4 : float, optional
            The centre of mass to keep (m); give at most one.

        Raises
        ------
        ValueError
            When both are given, or a condition cannot be solved (a zero
            mass or length in its denominator).
        """
        rho = _casing.arm_balance(
            *self._native(),
            rho5=None if rho5 is None else _scalar("rho5", rho5),
            rho4=None if rho4 is None else _scalar("rho4", rho4),
        )
        return dataclasses.replace(self, rho=np.array(rho))

    def linearized_inertias(self) -> _F64:
        """The constant joint inertias of the linearised arm (kg·m²), shape ``(n,)``."""
        return np.array(_casing.arm_linearized_inertias(*self._native()))

    def physical_violations(self) -> dict[str, float]:
        """The rigid-body triangle inequalities the links break, and by how much.

        About its centre of mass a rigid body's principal moments obey
        ``I_a <= I_t1 + I_t2``, ``I_t1 <= I_a + I_t2`` and
        ``I_t2 <= I_a + I_t1`` (which make them non-negative too). Links 2
        and 3 are checked on their moments about O moved to the centre of
        mass (``I_t1 − m ρ²``, ``I_t2 − m ρ²``).

        Returns
        -------
        dict
            ``{"link 4: I_a <= I_t1 + I_t2": 1.45, ...}``: each broken
            inequality and its excess (left − right, kg·m², positive); empty
            for a realisable arm.
        """
        return {
            f"link {link}: {inequality}": amount
            for link, inequality, amount in _casing.arm_physical_violations(*self._native())
        }

    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *, threads: int | None = None
    ) -> ForwardDynamics:
        """Joint accelerations ``q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − ∂P/∂q)`` (rad/s²).

        Solved by an LDLᵀ (Cholesky) factorisation of D, never by inverting
        it; where D is not positive definite the accelerations are NaN and
        ``singular`` is set.

        Parameters
        ----------
        q, qd, tau : array_like, shape (..., n)
            Joint angles (rad), rates (rad/s) and torques (N·m), broadcast
            together.
        threads : int, optional

        Returns
        -------
        ForwardDynamics
            ``qdd`` of shape ``(..., n)`` and ``singular`` of shape ``(...)``.

        Raises
        ------
        ValueError
            For a wrong last axis, arrays that do not broadcast, or a
            non-finite value (the message names the array and the index).
        """
        q_, qd_, tau_ = _broadcast(q=q, qd=qd, tau=tau)
        qdd = _casing.arm_dynamics(
            *self._native(), "forward_dynamics", q_, qd_, tau_, threads=threads
        )
        return motion.forward_dynamics(qdd)

    def pd_gains(self, omega: ArrayLike, zeta: ArrayLike = 1.0) -> tuple[_F64, _F64]:
        """Joint gains for a natural frequency and damping ratio, from the constant inertias.

        With the constant inertias J (:meth:`linearized_inertias`),
        ``kp = J ω²`` and ``kd = 2 ζ ω J``: every controller of
        :meth:`simulate` then aims at ``ë + 2 ζ ω ė + ω² e = 0`` on each
        joint, which computed torque achieves exactly and PD plus
        feedforward achieves on a linearised arm.

        Parameters
        ----------
        omega : float or array_like, shape (n,)
            Natural frequency (rad/s), positive.
        zeta : float or array_like, shape (n,), optional
            Damping ratio, non-negative (default 1: critical damping).

        Returns
        -------
        kp, kd : ndarray, shape (n,)
            N·m/rad and N·m·s/rad.

        Raises
        ------
        ValueError
            For a non-positive ``omega``, a negative ``zeta``, or a constant
            inertia that is not positive.
        """
        return motion.pd_gains(self, omega, zeta)

    def simulate(
        self,
        t: ArrayLike,
        q_desired: ArrayLike,
        qd_desired: ArrayLike,
        qdd_desired: ArrayLike,
        *,
        kp: ArrayLike,
        kd: ArrayLike,
        controller: Controller = "pd+ff",
        q0: ArrayLike | None = None,
        qd0: ArrayLike | None = None,
        dt: float | None = None,
        tau_max: ArrayLike | None = None,
        threads: int | None = None,
    ) -> Simulation:
        """Simulates the arm tracking desired trajectories under a joint controller.

        Fixed-step RK4 of ``q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − ∂P/∂q)``, in the
        Rust core, in parallel over the trajectories. With ``e = q_d − q``
        and the constant inertias J (:meth:`linearized_inertias`), the
        controller's torque is

        - ``"pd"``: ``Kp e + Kd ė`` (independent-joint PD);
        - ``"pd+ff"``: ``J q̈_d + Kp e + Kd ė`` (PD plus the constant-inertia
          feedforward the linearised design is for);
        - ``"computed_torque"``: ``D(q) (q̈_d + J⁻¹(Kp e + Kd ė)) + C q̇ +
          ∂P/∂q`` (the full model; the gains are scaled by J⁻¹ so that the
          same gains mean the same nominal error dynamics for every
          controller, see :meth:`pd_gains`),

        clipped to ``±tau_max`` per joint.

        Parameters
        ----------
        t : array_like, shape (T,)
            Sample times (s), increasing and uniformly spaced (to
            :data:`~casing.parallel_drive.GRID_RTOL` of the step), T >= 2.
        q_desired, qd_desired, qdd_desired : array_like, shape (..., T, n)
            The desired angles (rad), rates (rad/s) and accelerations
            (rad/s²) at ``t``, broadcast together; the leading axes are the
            batch of trajectories. Between samples the desired trajectory
            is their quintic Hermite interpolant (exact for polynomials of
            degree five or less), which is where RK4's half steps read it.
        kp, kd : float or array_like, shape (n,)
            Gains per joint (N·m/rad, N·m·s/rad), non-negative; see
            :meth:`pd_gains`.
        controller : {"pd+ff", "pd", "computed_torque"}, optional
        q0, qd0 : array_like, shape (..., n), optional
            The initial state (default: the desired one at ``t[0]``),
            broadcast to the batch.
        dt : float, optional
            The RK4 step (s): ``t[1] − t[0]`` (the default) or that divided
            by a whole number.
        tau_max : float or array_like, shape (n,), optional
            Symmetric actuator torque limits (N·m), positive (``inf``: none;
            the default).
        threads : int, optional

        Returns
        -------
        Simulation
            ``q``, ``qd``, ``tau``, ``error`` and ``saturated`` at the sample
            times (shape ``(..., T, n)``), ``failed`` per trajectory,
            ``max_error`` and ``rms_error`` per joint.

        Raises
        ------
        ValueError
            For shapes that do not fit, a non-finite input (the message
            names the array and the index), a ``t`` that is not uniform, a
            ``dt`` that does not divide its step, negative gains,
            non-positive limits, an unknown controller, or
            ``"pd+ff"``/``"computed_torque"`` with a constant inertia that
            is not positive.
        MemoryError
            When the trajectories would not fit in the memory available
            (``casing.available_memory()``): computed from the broadcast
            shape before anything is copied (a broadcast view of 10¹²
            trajectories is refused, not copied; see
            :func:`~casing.parallel_drive.motion.simulation_bytes`), the
            message gives the GB needed.
        """
        return motion.simulate(
            self,
            t,
            q_desired,
            qd_desired,
            qdd_desired,
            kp=kp,
            kd=kd,
            controller=controller,
            q0=q0,
            qd0=qd0,
            dt=dt,
            tau_max=tau_max,
            threads=threads,
        )


@dataclass(frozen=True, eq=False, init=False)
class ParallelDriveArm(_Arm):
    """The 3-DOF parallel-drive arm (docs/parallel_drive.md; the paper's Fig. 1).

    Parameters
    ----------
    I_a, I_t1, I_t2 : array_like, shape (4,)
        Principal moments of links 2–5 (kg·m²): along the link, about the
        joint axis, in-plane transverse. Links 2 and 3 about O (the paper's
        choice), links 4 and 5 about their centres of mass.
    m : array_like, shape (4,)
        Masses (kg).
    rho : array_like, shape (4,)
        Centres of mass (m): link 2 at ``ρ2 u2`` and link 3 at ``ρ3 u3``
        from O, link 4 at ``P + ρ4 u2``, link 5 at ``Q − ρ5 u3``.
    a : array_like, shape (4,)
        Link lengths (m); ``a4 = a2`` (a parallelogram), ``a5`` from Q to
        the end of link 5.
    I1a : float
        Moment of inertia of joint 1 about the vertical (kg·m²).
    g : float, optional
        Gravitational acceleration (m/s²), along −z.

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite value, a negative moment, mass,
        length or ``I1a``, or ``a4 != a2``; the message names the field and
        the element (element k is link k + 2).

    Warns
    -----
    NonPhysicalInertiaWarning
        When a link's moments cannot belong to a rigid body (Table 1 does).

    Notes
    -----
    The model is ``τ = D q̈ + C q̇ + ∂P/∂q`` with

    - ``D11 = I1a + Σ I_a + c2·sin²q2 + c3·cos²q3 − 2A·sin q2·cos q3``,
      ``c2``, ``c3`` the residuals of (11), (12);
    - ``D22 = I2t1 + I4t1 + m4 ρ4² + m5 a2²``,
      ``D33 = I3t1 + I5t1 + m4 a3² + m5 ρ5²``;
    - ``D23 = A·sin(q2 + q3)``, ``A = m5 a2 ρ5 − m4 a3 ρ4`` (the residual of
      (9)), ``D12 = D13 = 0``;
    - ``P = g·(B2 cos q2 + B3 sin q3)``, B2, B3 the residuals of (14), (15).

    This is the paper's (10) and (13) with θ3 = π − q3; the printed (6) and
    (8) have typos (``θ̇2`` for ``θ̇1``, ``I4t2`` for ``I4t1`` in D22).
    """

    LINKS: ClassVar[int] = 4
    DOF: ClassVar[int] = 3

    @classmethod
    def table1(cls, I1a: float = TABLE1_I1A, g: float = STANDARD_GRAVITY) -> ParallelDriveArm:
        """The paper's Table 1 arm, with :data:`TABLE1_I1A` for the missing ``I1a``.

        Warns
        -----
        NonPhysicalInertiaWarning
            Always: links 2, 3 and 4 of the table are not rigid bodies.
        """
        return ParallelDriveArm.from_table(np.array(_casing.TABLE1), I1a=I1a, g=g)

    @classmethod
    def realisable(cls, I1a: float = TABLE1_I1A, g: float = STANDARD_GRAVITY) -> ParallelDriveArm:
        """The nearest realisable arm to Table 1 that the paper's conditions linearise.

        Table 1's links 2, 3 and 4 are not rigid bodies. This arm keeps the
        table's masses and lengths and moves its moments and centres of
        mass the least (in the weighted least-squares sense of
        :func:`~casing.parallel_drive.design_arm`, rounded to 1e-4) so that
        (9), (11), (12), (14), (15) hold and every link obeys the
        rigid-body triangle inequalities: D is then constant and diagonal,
        ``τ = diag(linearized_inertias()) q̈`` with no gravity torque.
        docs/parallel_drive.md lists how far each entry moved (link 2's
        moment about its joint axis most: from 5.04 to 11.50 kg·m²).
        """
        return ParallelDriveArm.from_table(np.array(_casing.TABLE1_REALISABLE), I1a=I1a, g=g)

    def design_residuals(self) -> dict[str, float]:
        """Residuals of (9), (11), (12), (14), (15) (``left − right``), by name.

        ``eq9``: ``m5 a2 ρ5 − m4 a3 ρ4`` (kg·m², the amplitude A of D23);
        ``eq11``: ``I2t2 + I4t2 + m4 ρ4² + m5 a2² − I2a − I4a`` and
        ``eq12``: ``I3t2 + I5t2 + m4 a3² + m5 ρ5² − I3a − I5a`` (kg·m², the
        coefficients of sin²q2 and cos²q3 in D11); ``eq14``:
        ``m2 ρ2 + m4 ρ4 + m5 a2`` and ``eq15``: ``m3 ρ3 + m4 a3 − m5 ρ5``
        (kg·m, the first moments of mass in P).
        """
        return super().design_residuals()

    def balance(self, *, rho5: float | None = None, rho4: float | None = None) -> Self:
        """The arm with (9), (14), (15) solved for ρ2, ρ3, ρ4 (or ρ5).

        As the paper's section 3: ``ρ4 = m5 a2 ρ5 / (m4 a3)``,
        ``ρ2 = −(m4 ρ4 + m5 a2) / m2``, ``ρ3 = (m5 ρ5 − m4 a3) / m3``; given
        ρ4 instead, ``ρ5 = m4 a3 ρ4 / (m5 a2)``. Then D is diagonal and
        gravity vanishes; D11 is constant only if (11) and (12) hold too.

        Parameters
        ----------
        rho5, rho4 : float, optional
            The centre of mass to keep (m); give at most one (default: the
            arm's ρ5).
        """
        return super().balance(rho5=rho5, rho4=rho4)

    def linearized_inertias(self) -> _F64:
        """The constants of eq. (18) (kg·m²), shape ``(3,)``.

        ``I1a + I2a + I3a + I4a + I5a``, ``I2t1 + I4t1 + I2a + I4a − I2t2 −
        I4t2``, ``I3t1 + I5t1 + I3a + I5a − I3t2 − I5t2``: the diagonal of D
        when (9), (11), (12) hold, and then ``τ = diag(...) q̈`` once (14),
        (15) hold too.
        """
        return super().linearized_inertias()


@dataclass(frozen=True, eq=False, init=False)
class SixAxisArm(_Arm):
    """The six-axis parallel-drive arm (the paper's Fig. 4, appendix A1–A2).

    The 3-DOF arm plus wrist links 6, 7, 8. Link 6 starts at the end
    ``R = Q − a5 u3`` of link 5 and turns in the arm plane by q4 relative
    to link 5 (direction ``−(cos(q3+q4), sin(q3+q4))``); link 7's joint, at
    ``a6`` along link 6, turns it by q5 about link 6's in-plane transverse
    axis; link 8, at ``a7`` along link 7, turns by q6 about link 7's axis.
    Centres of mass at ``ρ6``, ``ρ7``, ``a7 + ρ8`` along those links.

    Parameters
    ----------
    I_a, I_t1, I_t2, m, rho, a : array_like, shape (7,)
        Links 2–8, as for :class:`ParallelDriveArm`; the wrist's moments are
        about each link's centre of mass. ``I_t1`` is about the joint axis:
        joint 4's (the plane normal) for link 6, joint 5's for link 7, and
        for link 8 the axis that is joint 5's at q6 = 0 (link 8 rolls about
        its own axis, so its ``I_a`` meets q̇6); ``I_t2`` is the third axis.
    I1a : float
    g : float, optional

    Notes
    -----
    With (19)–(28) and ``I8t1 = I8t2`` (which the appendix assumes when it
    writes link 8's transverse moments on link 7's axes) gravity vanishes
    and the diagonal of D is :meth:`linearized_inertias`; what remains of
    the coupling is, in this convention (``φ = q3 + q4``),
    ``D34 = D44``, ``D16 = −I8a sin φ cos q5``, ``D36 = D46 = −I8a sin q5``
    and ``D15 = −(I7t1 + I8t1) cos φ``. The paper's eq. (29) omits the last
    (A1's own ``I7t1 (C_{4−3} θ̇1 + θ̇5)²`` contains it) and prints ``m8 a8²``
    for ``m8 a6²``; see ``docs/parallel_drive.md``.
    """

    LINKS: ClassVar[int] = 7
    DOF: ClassVar[int] = 6

    def design_residuals(self) -> dict[str, float]:
        """Residuals of (19)–(28) and of ``link8_axisymmetric`` (``I8t1 − I8t2``), by name.

        Names ``eq19`` … ``eq28`` (``left − right`` as printed, units in
        :data:`RESIDUAL_UNITS`). ``link8_axisymmetric`` is not in the paper:
        link 8 turns with q6 about its own axis, so unless its transverse
        moments are equal D depends on q6.
        """
        return super().design_residuals()

    def balance(self, *, rho5: float | None = None, rho4: float | None = None) -> Self:
        """The arm with the mass-balance conditions (23)–(28) solved.

        ``ρ6 = −(m7 + m8) a6 / m6``, ``ρ7 = 0``, ``ρ8 = −a7``; ρ4 (or ρ5) from
        (23), ρ2 from (27), ρ3 from (28). Then gravity vanishes; the inertia
        conditions (19)–(22) are not touched.

        Parameters
        ----------
        rho5, rho4 : float, optional
            The centre of mass to keep (m); give at most one (default: the
            arm's ρ5).
        """
        return super().balance(rho5=rho5, rho4=rho4)

    def linearized_inertias(self) -> _F64:
        """The constant diagonal of the simplified D, eq. (29) (kg·m²), shape ``(6,)``.

        ``I1a + Σ_{2..8} I_a``; ``I2t1 + I4t1 + I2a + I4a − I2t2 − I4t2``;
        ``I3a + I5a + I3t1 + I5t1 − I3t2 − I5t2 + D44``;
        ``D44 = I6a + 2 I7a + 2 I8a + I6t1 − I7t1 − I8t1 − I6t2``;
        ``I7t1 + I8t1``; ``I8a``. The diagonal of D at every q when (19)–(28)
        and ``I8t1 = I8t2`` hold.
        """
        return super().linearized_inertias()
