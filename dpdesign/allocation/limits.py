"""Thrust magnitude and rudder limits (not treated by the thesis, Assumption 2 of 7.3).

Strategy (documented, deterministic, never NaN, never outside the limits):

1. allocate ``tau_c`` (7.3.6) and map it to set-points (D.45)-(D.49);
2. a sample is *within limits* when every |omega_i| <= max_shaft_speed_hz (relative
   slack 1e-12) and the force allocation found a feasible point;
3. otherwise the yaw moment is kept first: the largest ``s`` in [0, 1] with
   ``[s X, s Y, N]`` within limits is searched (:func:`scale_search`); if even ``[0, 0, N]`` is
   not, the largest ``s'`` with ``[0, 0, s' N]`` (``tau = 0`` is always within limits);
4. the rudder angle never exceeds max_rudder_angle_deg: where a force angle needs
   more (a sector wider than the inscribed one, :func:`~dpdesign.allocation.mapping.inscribed_sector_deg`)
   the inverse mapping holds the rudder at its limit and flags ``rudder_limited``.

The search keeps a feasible lower end, so the returned set-points are always within the
limits; it returns the point ``K 2^-50`` of a bisection of 50 halvings on [0, 1] (``K`` an
integer): the first :data:`COARSE_STEPS` halvings are done literally; inside the remaining
bracket (width 2^-6), where the feasible set is an interval, ``K`` is the unique integer with
``K 2^-50`` feasible and ``(K + 1) 2^-50`` not, found with a safeguarded regula falsi
(Illinois) on the shaft-speed margin (:func:`margin`) instead of the remaining 44 halvings
(about 6 + 8 evaluations instead of 50).  If the feasible set is not an interval inside that
bracket, the search can stop at another boundary than the bisection; the one case seen is a
rudder-selection switch of 7.4.2 bounding the scale, within a band of ~1e-9 around it.  The
produced force (forward model (E.5)-(E.8)) and the scale factors are reported.

Written once against the backend ``xp`` (:mod:`dpdesign.core.backend`): one demand on floats
or a batch on (B,) arrays, each run with its own bracket and iteration state (the batch loop
runs until every run's bracket is closed; a closed run keeps its values), so a run's result
does not depend on the batch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.allocation.actuators import ActuatorModel
from dpdesign.allocation.mapping import DeviceConstants, SetPoints, fixed_point_map, rudder_setpoint, speed_of_thrust

BISECTION_STEPS = 50
#: Halvings of the limit search done literally before the bracketed regula falsi.
COARSE_STEPS = 6
GRID = 2.0 ** -BISECTION_STEPS        # the bisection's final bracket on [0, 1]
SLACK = 1.0 + 1e-12                   # relative slack of the shaft-speed limit
_INF = float("inf")
_NAN = float("nan")


@dataclass(frozen=True)
class LimitCheck:
    """Per-sample limit diagnostics: ``ok`` (m,), and per device ``omega_ratio`` (m x p),
    |omega| / max_shaft_speed_hz (> 1 means over the limit)."""

    ok: np.ndarray
    omega_ratio: np.ndarray


def within_limits(devs: tuple[DeviceConstants, ...], omega, xp):
    """Every |omega_i| / max_shaft_speed_hz <= 1 + 1e-12, componentwise."""
    ok = True
    for d, w in zip(devs, omega):
        ok = ok & (xp.abs(w) / d.wmax <= SLACK)
    return ok


def check_limits(model: ActuatorModel, sp: SetPoints, force_ok: np.ndarray) -> LimitCheck:
    """Shaft-speed limits of the vessel spec against set-points ``sp`` (:func:`within_limits`)."""
    from dpdesign.core.backend import ARRAYS
    devs = tuple(DeviceConstants(t) for t in model.thrusters)
    wmax = np.array([d.wmax for d in devs])
    ok = within_limits(devs, sp.omega_hz.T, ARRAYS)
    return LimitCheck(ok=np.broadcast_to(ok, force_ok.shape) & force_ok,
                      omega_ratio=np.abs(sp.omega_hz) / wmax[None, :])


def margin(devs: tuple[DeviceConstants, ...], F_max: tuple[float, ...], forces, xp):
    """max over devices of |omega| / omega_max - (1 + 1e-12) for device forces ``forces`` (per
    device (Fx, Fy), componentwise), sign-exact: <= 0 iff :func:`within_limits` holds for the
    set-points of (D.45)-(D.49).  For a rudder with a lateral force only the sign is exact: for
    the contracting fixed-point map h of (D.47)-(D.49) the fixed point is below c iff
    h(c) <= c, so one evaluation of h replaces the iteration (the full iteration is used
    where h(c) is within 1e-9 of c)."""
    m = -_INF
    maximum = xp.maximum
    for d, fmax, (Fx, Fy) in zip(devs, F_max, forces):
        if d.rudder:
            lat = (Fy != 0.0) & (Fx > 0)
            if xp.any(lat):                                               # a lateral force
                atol = 1e-12 * fmax + 1e-10 * xp.hypot(Fx, Fy)
                lat = lat & (xp.abs(Fy) > atol)
                if xp.all(lat):
                    m = maximum(m, _rudder_margin(d, Fx, Fy, atol, xp))
                    continue
                if xp.any(lat):
                    m = maximum(m, xp.branch(lat, lambda: (_rudder_margin(d, Fx, Fy, atol, xp),),  # noqa: B023 - run at once
                                             lambda: (speed_of_thrust(d, Fx, xp) / d.wmax - SLACK,))[0])  # noqa: B023 - run at once
                    continue
        m = maximum(m, speed_of_thrust(d, Fx, xp) / d.wmax - SLACK)
    return m


def _rudder_margin(d: DeviceConstants, Fx, Fy, atol, xp):
    where = xp.where
    c = d.wmax * SLACK
    tb = xp.abs(Fy) / Fx
    fin = tb != _INF
    if xp.all(fin):
        hc = fixed_point_map(d, Fx, tb, c, xp)[0]
    else:
        hc = where(fin, fixed_point_map(d, Fx, where(fin, tb, 0.0), c, xp)[0], c)
    far = xp.abs(hc - c) > 1e-9 * c
    if xp.all(far):
        return (hc - c) / d.wmax
    return xp.branch(far, lambda: ((hc - c) / d.wmax,),
                     lambda: (xp.abs(rudder_setpoint(d, Fx, Fy, atol, xp)[0]) / d.wmax - SLACK,))[0]


def scale_search(feasible, tau_of, m0, m1, xp):
    """The largest s = K 2^-50 in [0, 1] with ``feasible(*tau_of(s))`` (module docstring), run by
    run: ``feasible`` returns (within limits, margin or NaN) componentwise; the demand is
    feasible at s = 0 (margin ``m0``, or NaN) and not at s = 1 (margin ``m1``, or NaN)."""
    where = xp.where
    lo, hi, mlo, mhi = 0.0, 1.0, m0, m1
    for _ in range(COARSE_STEPS):                                         # literal halvings
        mid = 0.5 * (lo + hi)
        ok, m = feasible(*tau_of(mid))
        lo, mlo = where(ok, mid, lo), where(ok, m, mlo)
        hi, mhi = where(ok, hi, mid), where(ok, mhi, m)
    ka, kb = xp.floor(lo / GRID), xp.floor(hi / GRID)
    side = tries = 0
    width = kb - ka
    active = kb - ka > 1
    while xp.any(active):
        tries = where(active, tries + 1, tries)
        k = (ka + kb) // 2
        quarter = active & (tries % 4 == 0)                               # safeguard: halve the bracket
        tries = where(quarter & (kb - ka > width // 2), tries + 1, tries)  # if 3 steps did not
        width = where(quarter, kb - ka, width)
        rf = (tries % 4 != 0) & (tries <= 64) & (mhi > 0) & (0 >= mlo)    # NaN margins: no regula falsi
        k = xp.branch(rf, lambda: (xp.minimum(xp.maximum(xp.floor(ka + (kb - ka) * (-mlo / (mhi - mlo))), ka + 1),  # noqa: B023 - run at once
                                              kb - 1),), lambda: (k,))[0]  # noqa: B023 - run at once
        ok, m = feasible(*tau_of(k * GRID))
        up = active & ok
        down = active & xp.not_(ok)
        ka, mlo = where(up, k, ka), where(up, m, mlo)
        mhi = where(up & (side == 1), mhi * 0.5, mhi)                     # Illinois
        kb, mhi = where(down, k, kb), where(down, m, mhi)
        mlo = where(down & (side == -1), mlo * 0.5, mlo)
        side = where(up, 1, where(down, -1, side))
        active = kb - ka > 1
    return ka * GRID
