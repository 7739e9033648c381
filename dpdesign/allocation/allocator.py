"""Thrust allocation from commanded force to set-points: force allocation (7.3.6,
7.4.2), inverse mapping (D.45)-(D.49), limits (:mod:`dpdesign.allocation.limits`).

>>> alloc = ThrustAllocator(load_vessel("specs/vessels/cybership2.yaml"))   # doctest: +SKIP
>>> res = alloc.allocate(tau_c)   # tau_c: (m, 3) [surge N, sway N, yaw N m]   # doctest: +SKIP
>>> one = alloc.allocate_one((0.5, 0.1, 0.02))   # one control step, plain floats   # doctest: +SKIP
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dpdesign.allocation.actuators import ActuatorModel, actuator_model
from dpdesign.allocation.force import (
    MODE_NO_SOLUTION,
    AllocationSettings,
    ForceAllocation,
    SectorAllocator,
    active_rudders,
    demand_array,
)
from dpdesign.allocation.limits import SLACK, check_limits, margin, scale_search, within_limits
from dpdesign.allocation.mapping import (
    DeviceConstants,
    SetPoints,
    device_setpoint,
    inscribed_sector_deg,
    inverse_map,
    produced_tau,
)
from dpdesign.core.backend import ARRAYS, FLOATS
from dpdesign.modelling.vessel import Vessel


@dataclass(frozen=True)
class AllocationResult:
    """Set-points and diagnostics for m demands (m samples, p devices): what :func:`allocate` and
    :meth:`ThrustAllocator.allocate` return.

    Parameters
    ----------
    tau_c : ndarray, shape (m, 3)
        The demands [surge N, sway N, yaw N m].
    tau_allocated : ndarray, shape (m, 3)
        The demand actually allocated after limit handling.
    tau_produced : ndarray, shape (m, 3)
        B F(omega, delta) through the forward model (E.5)-(E.8).
    omega_hz : ndarray, shape (m, p)
        Shaft speeds, rev/s.
    delta_rad : ndarray, shape (m, p)
        Rudder angles, rad.
    saturated : ndarray of bool, shape (m,)
        A limit changed the demand (scale < 1) or held a rudder.
    scale_xy, scale_yaw : ndarray, shape (m,)
        The factors applied to (surge, sway) and to yaw (the limits strategy).
    rudder_limited : ndarray of bool, shape (m,)
        A rudder was held at ``max_rudder_angle_deg``.
    rudder : ndarray of int, shape (m,)
        The index of the thruster whose rudder was used (7.4.2), -1 for none.
    names : tuple of str
        The devices, in the order of the columns.
    force : ForceAllocation
        The force allocation of ``tau_allocated``.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import numpy as np
    >>> r = allocate(vessel, np.array([[1.0, 0.0, 0.0], [0.5, 0.3, 0.05]]))
    >>> r.names, r.saturated.tolist(), r.rudder.tolist()
    (('port', 'starboard', 'bow'), [False, False], [0, 1])
    """

    tau_c: np.ndarray
    tau_allocated: np.ndarray
    tau_produced: np.ndarray
    omega_hz: np.ndarray
    delta_rad: np.ndarray
    saturated: np.ndarray
    scale_xy: np.ndarray
    scale_yaw: np.ndarray
    rudder_limited: np.ndarray
    rudder: np.ndarray
    names: tuple[str, ...]
    force: ForceAllocation = field(repr=False)


@dataclass(frozen=True)
class SingleForce:
    """Force allocation of one demand (7.3.6, 7.4.2): normalised extended thrust ``u``
    (n,), device forces ``F_N = F_u u`` (n,), ``tau = A u``, cost |u|^2, the kept
    configuration and its sector device (-1: none) and MODE_* code (one row of
    :class:`~dpdesign.allocation.force.ForceAllocation`)."""

    u: tuple[float, ...]
    F_N: tuple[float, ...]
    tau: tuple[float, float, float]
    cost: float
    config: int
    device: int
    mode: int

    @property
    def ok(self) -> bool:
        return self.mode != MODE_NO_SOLUTION


@dataclass(frozen=True)
class SinglePoint:
    """Set-points for one demand; the fields of :class:`AllocationResult` for one row.

    omega_hz, delta_rad: per thruster (rev/s, rad), within the spec's limits.
    tau_produced: B F(omega, delta) of the forward model (E.5)-(E.8).
    tau_allocated: the demand after limit handling; scale_xy, scale_yaw its factors.
    saturated: a limit changed the demand or held a rudder; rudder_limited: a rudder was
    held at max_rudder_angle_deg; rudder: thruster index of the rudder used (7.4.2), -1 none.
    """

    omega_hz: tuple[float, ...]
    delta_rad: tuple[float, ...]
    tau_produced: tuple[float, float, float]
    tau_allocated: tuple[float, float, float]
    saturated: bool
    rudder: int
    rudder_limited: bool
    scale_xy: float
    scale_yaw: float


def _make(cls, **fields):
    """A frozen dataclass instance without the per-field ``object.__setattr__`` of its
    generated ``__init__`` (2-3 us for these classes); no validation is skipped (none exists)."""
    obj = object.__new__(cls)
    obj.__dict__.update(fields)
    return obj


def demand3(tau_c) -> tuple[float, float, float]:
    """(surge N, sway N, yaw N m) as Python floats; ValueError unless 3 finite numbers."""
    if isinstance(tau_c, np.ndarray):
        if tau_c.shape != (3,):
            raise ValueError(f"tau_c must be 3 numbers [surge N, sway N, yaw N m]; got shape {tau_c.shape}")
        tau_c = tau_c.tolist()
    elif isinstance(tau_c, (str, bytes)):
        raise ValueError("tau_c must be 3 numbers [surge N, sway N, yaw N m]; got a string")
    try:
        X, Y, N = tau_c
        X, Y, N = float(X), float(Y), float(N)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"tau_c must be 3 numbers [surge N, sway N, yaw N m]; got {tau_c!r}") from exc
    if not (math.isfinite(X) and math.isfinite(Y) and math.isfinite(N)):
        raise ValueError("tau_c must be finite (no NaN or inf)")
    return X, Y, N


#: Up to this many demands of a batch are allocated one by one with the float backend: numpy's
#: per-call overhead makes the array backend dearer below it.  Either way the set-points are the same
#: to the last bit (the formulas are elementwise, with the same operations in the same order).
PER_DEMAND_MAX = 4
#: Up to this many demands of a batch outside the limits run the limit search one by one on
#: floats, more on arrays (a batch searches in lockstep: its iterations are those of its slowest
#: run, each costing numpy's per-call overhead).  Measured on Cybership II (2 cores, loaded):
#: 29 of 64 demands 14.7 ms one by one vs 23 ms on arrays, 112 of 256 52 ms vs 25 ms.
LIMIT_PER_DEMAND_MAX = 48
_NAN = float("nan")


class ThrustAllocator:
    """Allocation for one vessel: everything from the vessel spec and the settings.

    ``alpha_max_deg`` per rudder: ``settings.alpha_max_deg`` or, if ``None``, the sector
    inscribed in the attainable region at the rudder limit (Fig. 7.4).

    The pipeline (force allocation 7.3.6, 7.4.2, inverse mapping (D.45)-(D.49), the limits
    strategy of :mod:`.limits`, forward model (E.5)-(E.8)) is :meth:`run`, written once against
    the backend ``xp`` (:mod:`dpdesign.core.backend`): :meth:`allocate_one` runs it on floats
    (one demand, a simulator's control step), :meth:`allocate` and :meth:`setpoints` on (B,)
    arrays.

    Parameters
    ----------
    vessel : Vessel
        A vessel with propeller-rudder pairs and tunnels.
    settings : AllocationSettings, optional
        Sector half-width and layout, weights, rudders used (default: the thesis's).

    Raises
    ------
    ValueError
        A setting the vessel cannot take (a rudder that is not one of its propeller-rudder pairs).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import numpy as np
    >>> alloc = ThrustAllocator(vessel)
    >>> one = alloc.allocate_one([1.0, 0.0, 0.0])                 # one demand, on floats
    >>> many = alloc.allocate(np.array([[1.0, 0.0, 0.0]]))         # (m, 3) demands, on arrays
    >>> bool(np.allclose(one.omega_hz, many.omega_hz[0]))
    True
    """

    def __init__(self, vessel: Vessel, settings: AllocationSettings | None = None):
        self.settings = settings or AllocationSettings()
        self.model: ActuatorModel = actuator_model(vessel)
        self.alpha_max_deg = {k: (self.settings.alpha_max_deg if self.settings.alpha_max_deg is not None
                                  else inscribed_sector_deg(self.model.thrusters[k]))
                              for k in self.model.sector_devices}
        self.rudders = active_rudders(self.model, self.settings)
        self.force = SectorAllocator(self.model, self.settings,
                                     {k: np.deg2rad(a) for k, a in self.alpha_max_deg.items()})
        m = self.model
        self.devs = tuple(DeviceConstants(t) for t in m.thrusters)
        self._F_max = tuple(float(f) for f in m.F_max_N)
        self.n_per_demand = 0   # demands of array calls allocated one by one (float backend)

    # -- the pipeline, on either backend ----------------------------------------------------
    def _setpoints(self, forces, xp):
        """(D.45)-(D.49) for every thruster's (Fx, Fy): (omega, delta, limited) lists of components."""
        out = [device_setpoint(d, fm, Fx, Fy, xp) for d, fm, (Fx, Fy) in zip(self.devs, self._F_max, forces)]
        return [o[0] for o in out], [o[1] for o in out], [o[2] for o in out]

    def _feasible(self, X, Y, N, xp):
        """(within limits, margin or NaN) of the demand, step 2 of :mod:`.limits`."""
        found, forces = self.force.forces(X, Y, N, xp)
        m = margin(self.devs, self._F_max, forces, xp)
        return found & (m <= 0), xp.where(found, m, _NAN)

    def run(self, X, Y, N, xp, produce: bool = True) -> dict:
        """Set-points of the demand components (X, Y, N) (floats, or (B,) arrays) by the limits
        strategy of :mod:`.limits`: a dict of components (``omega``, ``delta``, ``limited``:
        lists per thruster, ``s_xy``, ``s_n``, ``device``, ``tau`` = B F(omega, delta) if
        ``produce``).  The limit search runs only for the demands outside the limits (with
        arrays, on those runs only: ``xp.take``/``xp.put``)."""
        cfg, forces, _, device = self.force.solve(X, Y, N, xp, layout="forces")
        omega, delta, limited = self._setpoints(forces, xp)
        need = xp.not_((cfg >= 0) & within_limits(self.devs, omega, xp))
        s_xy = s_n = 1.0
        if xp.any(need):
            if xp.name == "arrays" and int(np.count_nonzero(need)) <= LIMIT_PER_DEMAND_MAX:
                rows = [self.run(float(a), float(b), float(c), FLOATS, False)
                        for a, b, c in zip(X[need], Y[need], N[need])]
                self.n_per_demand += len(rows)
                sub = {k: [r[k] for r in rows] for k in ("s_xy", "s_n", "device")}
                sub["omega"], sub["delta"], sub["limited"] = ([[r[k][i] for r in rows] for i in range(self.model.p)]
                                                              for k in ("omega", "delta", "limited"))
            else:
                sub = self._limit(*(xp.take(need, a) for a in (X, Y, N, cfg)),
                                  [(xp.take(need, a), xp.take(need, b)) for a, b in forces], xp)
            put = xp.put
            s_xy, s_n, device = (put(need, s_xy, sub["s_xy"]), put(need, s_n, sub["s_n"]),
                                 put(need, device, sub["device"]))
            omega = [put(need, a, b) for a, b in zip(omega, sub["omega"])]
            delta = [put(need, a, b) for a, b in zip(delta, sub["delta"])]
            limited = [put(need, a, b) for a, b in zip(limited, sub["limited"])]
        # the limit check allows a relative slack of 1e-12; clip so that no set-point is ever
        # outside the spec's limits (the produced force is computed from the clipped values)
        omega = [xp.minimum(xp.maximum(w, -d.wmax), d.wmax) for w, d in zip(omega, self.devs)]
        out = {"omega": omega, "delta": delta, "limited": limited, "s_xy": s_xy, "s_n": s_n, "device": device}
        if produce:
            out["tau"] = produced_tau(self.model, self.devs, omega, delta, xp)
        return out

    def _limit(self, X, Y, N, cfg, forces, xp) -> dict:
        """Steps 2-3 of :mod:`.limits` for demands outside the limits: the scale search
        (:func:`~dpdesign.allocation.limits.scale_search`), yaw kept first, and the set-points
        of the scaled demand."""
        where = xp.where
        m1 = where(cfg >= 0, margin(self.devs, self._F_max, forces, xp), _NAN)
        yaw_ok, m0 = self._feasible(0 * X, 0 * Y, N, xp)
        s = scale_search(lambda a, b, c: self._feasible(a, b, c, xp),
                         lambda s: (where(yaw_ok, s * X, 0.0), where(yaw_ok, s * Y, 0.0), where(yaw_ok, N, s * N)),
                         where(yaw_ok, m0, -SLACK), where(yaw_ok, m1, m0), xp)
        s_xy, s_n = where(yaw_ok, s, 0.0), where(yaw_ok, 1.0, s)
        cfg, forces, _, device = self.force.solve(X * s_xy, Y * s_xy, N * s_n, xp, layout="forces")
        omega, delta, limited = self._setpoints(forces, xp)
        if xp.any(xp.not_((cfg >= 0) & within_limits(self.devs, omega, xp))):  # pragma: no cover - search invariant
            raise ArithmeticError("limit handling left the demand outside the limits")
        return {"omega": omega, "delta": delta, "limited": limited, "s_xy": s_xy, "s_n": s_n, "device": device}

    # -- the callers ------------------------------------------------------------------------
    def allocate_one(self, tau_c) -> SinglePoint:
        """One demand [surge N, sway N, yaw N m] (any sequence of 3 finite numbers): :meth:`run`
        on floats; the same set-points as one row of :meth:`allocate`."""
        X, Y, N = demand3(tau_c)
        r = self.run(X, Y, N, FLOATS)
        s_xy, s_n = r["s_xy"], r["s_n"]
        lim = True in r["limited"]
        return _make(SinglePoint, omega_hz=tuple(r["omega"]), delta_rad=tuple(r["delta"]), tau_produced=r["tau"],
                     tau_allocated=(X * s_xy, Y * s_xy, N * s_n), saturated=s_xy < 1 or s_n < 1 or lim,
                     rudder=r["device"], rudder_limited=lim, scale_xy=s_xy, scale_yaw=s_n)

    def allocate_force_one(self, tau_c) -> SingleForce:
        """Force allocation only (7.3.6, 7.4.2) of one demand, on floats; the same as one row
        of ``self.force.allocate``."""
        X, Y, N = demand3(tau_c)
        cfg, u, mode, device = self.force.solve(X, Y, N, FLOATS)
        cost = 0.0
        for x in u:
            cost += x * x
        tau = tuple(sum(a * x for a, x in zip(row, u)) for row in self.force.A_rows)
        return _make(SingleForce, u=tuple(u), F_N=tuple(x * f for x, f in zip(u, self.force.F_u)), tau=tau,
                     cost=cost, config=cfg, device=device, mode=mode)

    def setpoints(self, tau_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shaft speeds and rudder angles (p, B) for the demands ``tau_c`` (3, B) (the limits
        strategy; no produced force): a simulator's control step of B runs."""
        X, Y, N = np.asarray(tau_c, dtype=float)
        B = X.shape[0]
        if B <= PER_DEMAND_MAX:
            rows = [self.run(a, b, c, FLOATS, False) for a, b, c in zip(X.tolist(), Y.tolist(), N.tolist())]
            self.n_per_demand += B
            return (np.array([r["omega"] for r in rows]).T, np.array([r["delta"] for r in rows]).T)
        with np.errstate(all="ignore"):
            r = self.run(X, Y, N, ARRAYS, False)
        return (np.array(np.broadcast_arrays(*r["omega"], X))[:-1], np.array(np.broadcast_arrays(*r["delta"], X))[:-1])

    def map_demands(self, tau: np.ndarray) -> tuple[ForceAllocation, SetPoints, np.ndarray]:
        """Force allocation, inverse map and limit check of the demands ``tau`` (no scaling)."""
        fa = self.force.allocate(tau)
        sp = inverse_map(self.model, fa.F_N)
        return fa, sp, check_limits(self.model, sp, fa.ok).ok

    def allocate(self, tau_c: np.ndarray) -> AllocationResult:
        """Allocate a time series of demands (m x 3) [surge N, sway N, yaw N m]: :meth:`run` on
        arrays."""
        tau_c = demand_array(tau_c)
        m = tau_c.shape[0]
        X, Y, N = np.ascontiguousarray(tau_c.T)
        with np.errstate(all="ignore"):
            r = self.run(X, Y, N, ARRAYS)
        col = lambda a, dt=float: np.array(np.broadcast_to(a, (m,)), dtype=dt)
        stack = lambda a, dt=float: (np.column_stack([col(x, dt) for x in a]) if a else np.zeros((m, 0), dt))
        s_xy, s_n = col(r["s_xy"]), col(r["s_n"])
        tau_a = tau_c * np.column_stack([s_xy, s_xy, s_n])
        limited = np.any(stack(r["limited"], bool), axis=1)
        return AllocationResult(
            tau_c=tau_c, tau_allocated=tau_a, tau_produced=stack(r["tau"]),
            omega_hz=stack(r["omega"]), delta_rad=stack(r["delta"]),
            saturated=(s_xy < 1) | (s_n < 1) | limited, scale_xy=s_xy, scale_yaw=s_n,
            rudder_limited=limited, rudder=col(r["device"], int), names=self.model.names,
            force=self.force.allocate(tau_a))


def allocate(vessel: Vessel, tau_c: np.ndarray, settings: AllocationSettings | None = None) -> AllocationResult:
    """Vectorised thrust allocation of a whole time series for ``vessel`` (thesis chapter 7: the
    extended-thrust solution (7.12)-(7.13) in the rudder sectors, the inverse map (D.45)-(D.49), the
    shaft-speed and rudder limits with yaw kept first).

    Parameters
    ----------
    vessel : Vessel
        A vessel with propeller-rudder pairs and tunnels.
    tau_c : ndarray, shape (m, 3)
        Commanded generalised forces [X, Y, N] (N, N, N m), one row per sample.
    settings : AllocationSettings, optional
        Sector half-width and layout, weights, limits (defaults: the thesis's).

    Returns
    -------
    AllocationResult
        Per sample the shaft speeds ``omega_hz`` and rudder angles ``delta_rad``, the device
        forces, ``tau_produced`` and which samples ``saturated``.

    Raises
    ------
    ValueError
        ``tau_c`` is not (m, 3) or not finite, or a setting is out of its range or names a
        rudder the vessel does not have (the message names it).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import numpy as np
    >>> r = allocate(vessel, np.array([[1.0, 0.0, 0.0], [0.5, 0.3, 0.05]]))
    >>> r.omega_hz.shape, bool(np.allclose(r.tau_produced, r.tau_c, atol=1e-6))
    ((2, 3), True)
    >>> allocate(vessel, np.array([[1.0, 0.0]]))
    Traceback (most recent call last):
        ...
    ValueError: tau_c must have shape (m, 3) [surge N, sway N, yaw N m]; got (1, 2)
    """
    return ThrustAllocator(vessel, settings).allocate(tau_c)
