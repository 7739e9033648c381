"""Propeller-rudder forward model (E.5)-(E.8) and its inverse (D.45)-(D.49).

Forward model (Appendix E.2.2), shaft speed ``omega`` in rev/s, rudder angle
``delta`` in rad:

* nominal thrust (E.5): ``T = k_Tp omega^2`` (omega >= 0), ``k_Tn |omega| omega`` (omega < 0);
* lift and drag (E.6)-(E.7), only for omega >= 0 (zero when reversing):
  ``L = T (1 + k_Lw omega)(k_Ld1 + k_Ld2 |delta|) delta``,
  ``D = T (1 + k_Dw omega)(k_Dd1 |delta| + k_Dd2 delta^2)``;
* body force (E.8) ``[T - D, L]``; a tunnel thruster gives the sway force ``T``.

Inverse mapping (D.4.3): given the force ``[F_x, F_y]`` a device must produce, the
equivalent angle (D.48) ``tan beta = F_y / F_x`` eliminates T and leaves a quadratic
in delta (D.45)-(D.47); the root of the sign of F_y nearest zero (the rising branch of
the lift curve) is taken, and T follows from (D.49).  In (E.6)-(E.7) the velocity
corrections ``(1 + k w)`` depend on the shaft speed itself, so (D.47)-(D.49) are
iterated on omega to a fixed point (the corrections vary by a few per cent over the
speed range, and the iteration contracts quickly); the result is exact for the
forward model to rounding, which :func:`forward_forces` confirms.

Each formula is written once, componentwise against a backend ``xp``
(:mod:`dpdesign.core.backend`): Python floats for one demand (a simulator's control step),
(B,) numpy arrays for a batch; :func:`device_forces`, :func:`rudder_setpoint` and
:func:`produced_tau` are those implementations, the array functions (:func:`inverse_map`,
:func:`forward_tau`, ...) call them on columns.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ROTATABLE, ActuatorModel
from dpdesign.core.backend import ARRAYS
from dpdesign.modelling.vessel import Thruster

#: iterations of the fixed point of the rudder inverse map (D.45)-(D.49)
MAX_ITER = 60
_INF = float("inf")


@dataclass(frozen=True)
class SetPoints:
    """Actuator set-points for a time series (m samples, p devices): what :func:`inverse_map` returns.

    Parameters
    ----------
    omega_hz : ndarray, shape (m, p)
        Shaft speeds, rev/s.
    delta_rad : ndarray, shape (m, p)
        Rudder angles, rad (zero for devices without a rudder).
    rudder_limited : ndarray of bool, shape (m, p)
        True where the force angle needed more than ``max_rudder_angle_deg`` (the rudder was held
        at its limit; the force then differs from the demand) or a lateral force was asked for in
        reverse.
    iterations : int
        The fixed-point iterations used by (D.47)-(D.49).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import numpy as np
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> model = actuator_model(vessel)
    >>> sp = inverse_map(model, forward_forces(model, np.array([[10.0, 10.0, 20.0]]), np.array([[0.2, -0.1, 0.0]])))
    >>> sp.omega_hz.shape, bool(sp.rudder_limited.any())
    ((1, 3), False)
    """

    omega_hz: np.ndarray
    delta_rad: np.ndarray
    rudder_limited: np.ndarray
    iterations: int


def _rudder(t: Thruster) -> dict[str, float]:
    return t.rudder or {}


class DeviceConstants:
    """One thruster's constants of (E.5)-(E.8) as Python floats, for the formulas below on
    either backend (:mod:`dpdesign.core.backend`): ``rudder`` (a propeller-rudder pair),
    k_Tp, k_Tn, the rudder's (k_Lw, k_Ld1, k_Ld2, k_Dw, k_Dd1, k_Dd2), max_shaft_speed_hz
    ``wmax`` and max_rudder_angle_deg in rad ``dmax``."""

    __slots__ = ("dmax", "kTn", "kTp", "r", "rudder", "wmax")

    def __init__(self, t: Thruster):
        self.rudder = t.type == "propeller-rudder"
        self.kTp, self.kTn = float(t.k_Tp), float(t.k_Tn)
        self.wmax = float(t.max_shaft_speed_hz)
        r = _rudder(t)
        self.r = tuple(float(r.get(k, 0.0)) for k in ("k_Lw", "k_Ld1", "k_Ld2", "k_Dw", "k_Dd1", "k_Dd2"))
        self.dmax = float(np.deg2rad(r.get("max_rudder_angle_deg", 0.0)))


def device_forces(d: DeviceConstants, w, de, xp):
    """Body force (F_x, F_y) N of one thruster at shaft speed ``w`` rev/s and rudder angle ``de``
    rad, (E.5)-(E.8), componentwise (backend ``xp``): T = k_Tp w^2 (w >= 0), k_Tn |w| w (w < 0);
    for a propeller-rudder pair [T - D, L] with lift and drag only for w >= 0; a tunnel gives
    (0 T, T)."""
    pos = w >= 0
    T = xp.where(pos, d.kTp * w * w, -d.kTn * w * w)                     # (E.5)
    if not d.rudder:
        return 0.0 * T, T
    kLw, kLd1, kLd2, kDw, kDd1, kDd2 = d.r
    ad = xp.abs(de)
    fy = xp.where(pos, T * (1 + kLw * w) * (kLd1 + kLd2 * ad) * de, 0.0)             # L (E.6)
    fx = xp.where(pos, T - T * (1 + kDw * w) * (kDd1 * ad + kDd2 * de * de), T)      # T - D (E.7)-(E.8)
    return fx, fy


def device_force(t: Thruster, omega: np.ndarray, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body force [F_x, F_y] (N) of one thruster, (E.5)-(E.8) (:func:`device_forces` on arrays);
    a tunnel gives [0, T]."""
    omega = np.asarray(omega, dtype=float)
    fx, fy = device_forces(DeviceConstants(t), omega, np.asarray(delta, dtype=float) + 0.0 * omega, ARRAYS)
    return np.zeros_like(omega) + fx, np.zeros_like(omega) + fy


def forward_forces(model: ActuatorModel, omega_hz: np.ndarray, delta_rad: np.ndarray) -> np.ndarray:
    """Device forces in extended-thrust layout from set-points, (E.5)-(E.8).

    Parameters
    ----------
    model : ActuatorModel
        From :func:`actuator_model`.
    omega_hz : ndarray, shape (m, p)
        Shaft speeds, rev/s (signed).
    delta_rad : ndarray, shape (m, p)
        Rudder angles, rad (0 for devices without a rudder).

    Returns
    -------
    ndarray, shape (m, n)
        The extended thrust u (7.3), N, in the model's ``columns``.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> import numpy as np
    >>> model = actuator_model(vessel)
    >>> F = forward_forces(model, np.array([[10.0, 10.0, 20.0]]), np.array([[0.2, -0.1, 0.0]]))
    >>> F.shape
    (1, 5)"""
    omega_hz = np.atleast_2d(np.asarray(omega_hz, dtype=float))
    delta_rad = np.atleast_2d(np.asarray(delta_rad, dtype=float))
    F = np.zeros((omega_hz.shape[0], model.n))
    for i, t in enumerate(model.thrusters):
        fx, fy = device_force(t, omega_hz[:, i], delta_rad[:, i])
        c = model.columns[i]
        if model.kinds[i] == ROTATABLE:
            F[:, c[0]], F[:, c[1]] = fx, fy
        else:
            F[:, c[0]] = fy
    return F


def forward_tau(model: ActuatorModel, omega_hz: np.ndarray, delta_rad: np.ndarray) -> np.ndarray:
    """Generalised force tau = B F produced by the set-points, (7.9) with (E.5)-(E.8).

    Parameters
    ----------
    model : ActuatorModel
        From :func:`actuator_model`.
    omega_hz, delta_rad : ndarray, shape (m, p)
        Shaft speeds (rev/s) and rudder angles (rad), as :func:`forward_forces`.

    Returns
    -------
    ndarray, shape (m, 3)
        [X, Y, N] in N, N, N m.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> import numpy as np
    >>> tau = forward_tau(actuator_model(vessel), np.array([[10.0, 10.0, 0.0]]), np.zeros((1, 3)))
    >>> np.round(tau, 3).tolist()                       # both main propellers ahead, rudders amidships
    [[0.748, 0.0, 0.0]]"""
    omega_hz = np.atleast_2d(np.asarray(omega_hz, dtype=float))
    delta_rad = np.atleast_2d(np.asarray(delta_rad, dtype=float))
    devs = [DeviceConstants(t) for t in model.thrusters]
    tau = produced_tau(model, devs, omega_hz.T, delta_rad.T, ARRAYS)
    return np.column_stack([np.broadcast_to(x, omega_hz.shape[:1]) for x in tau])


def produced_tau(model: ActuatorModel, devs, omega, delta, xp) -> tuple:
    """tau = B F(omega, delta) componentwise, (7.9) with (E.5)-(E.8): ``omega``, ``delta`` per
    thruster (floats, or (B,) arrays); the sums over the thrusters in spec order."""
    t0 = t1 = t2 = 0.0
    for (rot, b0, b1, b2, e0, e1, e2), d, w, de in zip(_b_columns(model), devs, omega, delta):
        fx, fy = device_forces(d, w, de, xp)
        if rot:
            t0 = t0 + (fx * b0 + fy * e0)
            t1 = t1 + (fx * b1 + fy * e1)
            t2 = t2 + (fx * b2 + fy * e2)
        else:
            t0 = t0 + fy * b0
            t1 = t1 + fy * b1
            t2 = t2 + fy * b2
    return t0, t1, t2


def _b_columns(model: ActuatorModel) -> tuple:
    """Per thruster (rotatable, its B columns (7.10)-(7.12) as floats: x, then y or zeros),
    kept on the model."""
    cols = model.__dict__.get("_b_columns")
    if cols is None:
        cols = []
        for i, c in enumerate(model.columns):
            b = [float(x) for x in model.B[:, c[0]]]
            e = [float(x) for x in model.B[:, c[1]]] if len(c) > 1 else [0.0] * 3
            cols.append((model.kinds[i] == ROTATABLE, *b, *e))
        cols = tuple(cols)
        object.__setattr__(model, "_b_columns", cols)
    return cols


def speed_of_thrust(d: DeviceConstants, T, xp):
    """|omega| of :func:`omega_of_thrust`: sqrt(T / k_Tp) (T >= 0), sqrt(-T / k_Tn) (T < 0)."""
    return xp.sqrt(xp.where(T >= 0, T / d.kTp, -T / d.kTn))


def omega_of_thrust(d: DeviceConstants, T, xp):
    """Inverse of (E.5): the shaft speed giving nominal thrust T."""
    pos = T >= 0
    w = xp.sqrt(xp.where(pos, T / d.kTp, -T / d.kTn))
    return xp.where(pos, w, -w)


def fixed_point_map(d: DeviceConstants, fx, tb, w, xp):
    """One step of the fixed point (D.47)-(D.49) at shaft speed w for tan beta = tb >= 0
    (finite): (w_new, delta >= 0, limited).

    (D.47)/(D.48): ``kL (c_L1 d + c_L2 d^2) = tb (1 - kD (c_D1 d + c_D2 d^2))``, i.e.
    ``a d^2 + b d - tb = 0`` with a = kL c_L2 + tb kD c_D2, b = kL c_L1 + tb kD c_D1, kL = 1 +
    k_Lw w, kD = 1 + k_Dw w; the smallest positive root (stable form of (-b + sqrt) / (2a)),
    the rudder held at its limit where none exists or it exceeds it; then (D.49):
    T = Fx / (1 - C_D kD)."""
    kLw, kLd1, kLd2, kDw, kDd1, kDd2 = d.r
    kL = 1 + kLw * w
    kD = 1 + kDw * w
    a = kL * kLd2 + tb * kD * kDd2
    b = kL * kLd1 + tb * kD * kDd1
    disc = b * b + 4.0 * a * tb
    ok = (disc >= 0) & (b > 0)
    where, maximum = xp.where, xp.maximum
    if xp.all(ok):                                                        # (the sqrt needs disc >= 0 on floats)
        de = 2.0 * tb / (b + xp.sqrt(disc))
        lim = de > d.dmax
    else:
        de = 2.0 * tb / where(ok, b + xp.sqrt(maximum(disc, 0.0)), 1.0)
        lim = xp.not_(ok) | (de > d.dmax)
    de = where(lim, d.dmax, de)
    cd = 1.0 - kD * (kDd1 * de + kDd2 * de * de)
    return xp.sqrt(maximum(fx, 0.0) / (d.kTp * maximum(cd, 1e-9))), de, lim


def rudder_setpoint(d: DeviceConstants, Fx, Fy, atol, xp):
    """Set-points (omega [rev/s], delta [rad], limited, iterations) of one propeller-rudder
    pair producing [Fx, Fy] N, (D.48)-(D.49) with the sign cases of (E.5)-(E.7), componentwise
    (backend ``xp``; ``atol`` N may be a component too):

    * ``Fx < 0``: reverse thrust, rudder inactive (E.6)-(E.7): delta = 0, and a lateral
      force larger than ``atol`` cannot be produced (flagged ``limited``);
    * ``|Fy| <= atol``: delta = 0, omega from (E.5);
    * ``Fx = 0`` with a lateral force: omega = 0, the rudder held at its limit, flagged;
    * otherwise delta from (D.48) with the sign of Fy, omega from (D.49), iterated.

    If the force angle needs more rudder than ``max_rudder_angle_deg`` the rudder is held
    at its limit, omega matches Fx, and the sample is flagged ``limited``.

    The fixed point omega = h(omega) of (D.47)-(D.49) starts at sqrt(|F| / k_Tp) and takes
    secant steps on h(w) - w (a step is kept when it is positive and closer to h(w) than
    |h(w) - w|, else the plain step h(w)); each run stops at its own first step with
    |h(w) - w| / (1 + h(w)) <= 1e-15, returning h(w) and the rudder angle computed at w, so
    that its set-point does not depend on the other runs of a batch.
    """
    where = xp.where
    lateral = xp.abs(Fy) > atol
    use = lateral & (Fx >= 0)
    if not xp.any(use):
        w0 = omega_of_thrust(d, Fx, xp)
        return w0, 0.0 * w0, lateral, 0
    ay = xp.abs(Fy)
    pos = Fx > 0
    tb = ay / where(pos, Fx, 1.0)                                         # tan beta (D.48)
    w = xp.sqrt(xp.hypot(Fx, ay) / d.kTp)
    active = use & pos & (tb != _INF)
    wo, deo, limo = 0.0, d.dmax, True                                     # Fx = 0: omega 0, rudder at its limit
    its = 0
    if xp.any(active):
        if not xp.all(active):
            tb = where(active, tb, 0.0)
        wp = gp = 0.0
        has = False
        for its in range(1, MAX_ITER + 1):  # noqa: B007 - its last value is the count returned below
            hw, de, lim = fixed_point_map(d, Fx, tb, w, xp)
            g = hw - w
            if xp.all(active):                                            # (always, with floats)
                wo, deo, limo = hw, de, lim
            else:
                wo, deo, limo = where(active, hw, wo), where(active, de, deo), where(active, lim, limo)
            ag = xp.abs(g)
            active = active & xp.not_(ag / (1.0 + hw) <= 1e-15)
            if not xp.any(active):
                break
            if has:
                sec = g != gp
                ws = w - g * (w - wp) / where(sec, g - gp, 1.0)           # secant on h(w) - w
                wn = where(sec & (ws > 0) & (xp.abs(ws - hw) < ag), ws, hw)
            else:
                wn = hw
            wp, gp, w, has = w, g, wn, True
    delta = where(Fy < 0, -deo, deo)
    if xp.all(use):
        return wo, delta, limo, its
    return where(use, wo, omega_of_thrust(d, Fx, xp)), where(use, delta, 0.0), where(use, limo, lateral), its


def inverse_device(t: Thruster, Fx: np.ndarray, Fy: np.ndarray, atol_N: float = 1e-12
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """:func:`rudder_setpoint` of one propeller-rudder pair on arrays Fx, Fy (N):
    (omega [rev/s], delta [rad], limited, iterations)."""
    Fx = np.asarray(Fx, dtype=float)
    Fy = np.asarray(Fy, dtype=float)
    with np.errstate(all="ignore"):
        w, de, lim, its = rudder_setpoint(DeviceConstants(t), Fx, Fy, atol_N, ARRAYS)
    z = np.zeros(np.broadcast(Fx, Fy).shape)
    return z + w, z + de, np.asarray(lim, dtype=bool) | (z != 0), its


def device_setpoint(d: DeviceConstants, F_max: float, Fx, Fy, xp):
    """Set-point (omega, delta, limited, iterations) of one thruster for its device force
    ((Fx, Fy) of a propeller-rudder pair, Fx = T of a tunnel, Fy ignored), (D.45)-(D.49); the
    lateral tolerance is 1e-12 F_max + 1e-10 |F|."""
    if not d.rudder:
        w = omega_of_thrust(d, Fx, xp)
        return w, 0.0 * w, w != w, 0
    return rudder_setpoint(d, Fx, Fy, 1e-12 * F_max + 1e-10 * xp.hypot(Fx, Fy), xp)


def inverse_map(model: ActuatorModel, F: np.ndarray) -> SetPoints:
    """Set-points for device forces ``F``, (D.45)-(D.49): the inverse of :func:`forward_forces`.

    Does not apply shaft-speed limits (see :mod:`dpdesign.allocation.limits`); it never
    returns NaN for finite input.

    Parameters
    ----------
    model : ActuatorModel
        From :func:`actuator_model`.
    F : ndarray, shape (m, n)
        Device forces in the extended-thrust layout, N.

    Returns
    -------
    SetPoints
        Shaft speeds ``omega_hz`` and rudder angles ``delta_rad`` (m, p), where a rudder angle hit
        its limit (``rudder_limited``) and the fixed-point iterations taken.

    Raises
    ------
    ValueError
        ``F`` is not (m, n) for the model's n extended-thrust entries.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> import numpy as np
    >>> model = actuator_model(vessel)
    >>> omega, delta = np.array([[10.0, 10.0, 20.0]]), np.array([[0.2, -0.1, 0.0]])
    >>> sp = inverse_map(model, forward_forces(model, omega, delta))
    >>> bool(np.allclose(sp.omega_hz, omega) and np.allclose(sp.delta_rad, delta))
    True
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.ndim != 2 or F.shape[1] != model.n:
        raise ValueError(f"device forces must be (m, {model.n}); got shape {F.shape}")
    m = F.shape[0]
    omega = np.zeros((m, model.p))
    delta = np.zeros((m, model.p))
    limited = np.zeros((m, model.p), dtype=bool)
    its = 0
    with np.errstate(all="ignore"):
        for i, t in enumerate(model.thrusters):
            c = model.columns[i]
            Fx = np.ascontiguousarray(F[:, c[0]])
            Fy = np.ascontiguousarray(F[:, c[1]]) if len(c) > 1 else 0.0 * Fx
            omega[:, i], delta[:, i], limited[:, i], k = device_setpoint(DeviceConstants(t), float(model.F_max_N[i]),
                                                                         Fx, Fy, ARRAYS)
            its = max(its, k)
    return SetPoints(omega_hz=omega, delta_rad=delta, rudder_limited=limited, iterations=its)


def max_force_angle_rad(t: Thruster, omega_hz: float | np.ndarray, n_delta: int = 4001) -> np.ndarray:
    """Largest force angle beta = atan2(L, T - D) reachable with |delta| <= max rudder angle
    at shaft speed omega >= 0, (E.6)-(E.8) (the rising branch of Fig. E.6's twisted sector)."""
    r = _rudder(t)
    w = np.atleast_1d(np.asarray(omega_hz, dtype=float))[:, None]
    d = np.linspace(0.0, np.deg2rad(r["max_rudder_angle_deg"]), n_delta)[None, :]
    CL = (1 + r["k_Lw"] * w) * (r["k_Ld1"] + r["k_Ld2"] * d) * d
    CD = (1 + r["k_Dw"] * w) * (r["k_Dd1"] * d + r["k_Dd2"] * d * d)
    beta = np.arctan2(CL, 1.0 - CD)
    # only the connected rising branch from delta = 0 counts (the inverse picks that root)
    rising = np.cumprod(np.diff(beta, axis=1, prepend=-1.0) > 0, axis=1).astype(bool)
    return np.max(np.where(rising, beta, 0.0), axis=1)


def inscribed_sector_deg(t: Thruster, n_omega: int = 201) -> float:
    """Half-width of the largest circular sector inscribed in the attainable force region of a
    propeller-rudder pair for 0 <= omega <= max_shaft_speed_hz (Fig. 7.4): the smallest, over shaft
    speed, of the largest reachable force angle.

    Parameters
    ----------
    t : Thruster
        A propeller-rudder pair.
    n_omega : int
        Shaft speeds sampled between 0 and the maximum.

    Returns
    -------
    float
        The half-width, deg.

    Raises
    ------
    ValueError
        ``t`` has no rudder (it is not a propeller-rudder pair).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> round(inscribed_sector_deg(vessel.thrusters[0]), 2)
    26.39"""
    if t.type != "propeller-rudder":
        raise ValueError(f"{t.name} has no rudder")
    w = np.linspace(0.0, t.max_shaft_speed_hz, n_omega)
    return float(np.rad2deg(np.min(max_force_angle_rad(t, w))))
