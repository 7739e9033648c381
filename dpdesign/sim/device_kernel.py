"""Compiled loops of the plant-side devices (:class:`~dpdesign.sim.devices.DeviceBank`): one
step of their motion towards the set-points and the delivered forces of the present state, for
(p, B) arrays, in the arithmetic of the module docstring of :mod:`dpdesign.sim.devices` written
element by element (numpy's ``maximum`` / ``minimum`` with their NaN propagation, ``%`` with
Python's sign rule as ``np.remainder``, numba's ``np.interp`` for the efficiency tables), so that
a step costs two calls instead of some forty array operations.  Compiled by numba
(``cache=True``: once per installation)."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def _max(a: float, b: float) -> float:
    return a if (a >= b or a != a) else b         # np.maximum: the first when equal, NaN propagates


@njit(cache=True, nogil=True, inline="always")
def _min(a: float, b: float) -> float:
    return a if (a <= b or a != a) else b         # np.minimum


@njit(cache=True, nogil=True)
def _scale(f: np.ndarray, xv: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> None:
    """f[b] *= the table (xs, ys) at xv[b] (np.interp), in place: one device's efficiency factor."""
    for b in range(f.shape[0]):
        f[b] = f[b] * np.interp(xv[b], xs, ys)


@njit(cache=True, nogil=True)
def track(T: np.ndarray, T_sp: np.ndarray, alpha: np.ndarray, alpha_sp: np.ndarray, lag: np.ndarray,
          lo_T: np.ndarray, hi_T: np.ndarray, rot_full: np.ndarray, da_f: np.ndarray, rot_sec: np.ndarray,
          sec_lo: np.ndarray, sec_hi: np.ndarray, da_s: np.ndarray, any_failed: bool, failed: np.ndarray,
          stuck: np.ndarray):
    """The devices' thrust T (p, B) and pod angle alpha (p, B) after one step (:meth:`DeviceBank.track`):
    thrust through its lag ``lag`` (p,) and step limits ``lo_T``, ``hi_T`` (p,); the fully
    rotatable pods ``rot_full`` the shorter way round by at most ``da_f``; the pods inside a range
    ``rot_sec`` (from ``sec_lo``, to ``sec_hi``) in their own coordinate by at most ``da_s``;
    failed devices at zero thrust, stuck ones held.  Returns new arrays."""
    p, B = T.shape
    Tn = np.empty((p, B))
    an = alpha.copy()
    for i in range(p):
        for b in range(B):
            Tn[i, b] = T[i, b] + _min(_max((T_sp[i, b] - T[i, b]) * lag[i], lo_T[i]), hi_T[i])
    for q in range(rot_full.shape[0]):
        i = rot_full[q]
        for b in range(B):
            a = alpha[i, b]
            e = (alpha_sp[i, b] - a + 180.0) % 360.0 - 180.0
            an[i, b] = (a + _min(_max(e, -da_f[q]), da_f[q]) + 180.0) % 360.0 - 180.0
    for q in range(rot_sec.shape[0]):
        i = rot_sec[q]
        lo, hi = sec_lo[q], sec_hi[q]
        for b in range(B):
            s = lo + (alpha[i, b] - lo) % 360.0
            g = _min(_max(lo + (alpha_sp[i, b] - lo) % 360.0, lo), hi)
            s = s + _min(_max(g - s, -da_s[q]), da_s[q])
            an[i, b] = (s + 180.0) % 360.0 - 180.0
    if any_failed:
        for i in range(p):
            for b in range(B):
                if stuck[i, b]:
                    Tn[i, b] = T[i, b]
                    an[i, b] = alpha[i, b]
                elif failed[i, b]:
                    Tn[i, b] = 0.0
    return Tn, an


@njit(cache=True, nogil=True)
def forces(T: np.ndarray, alpha: np.ndarray, fixed: np.ndarray, eff: np.ndarray, lx: np.ndarray, ly: np.ndarray,
           ang_dev: np.ndarray, ang_x: np.ndarray, ang_f: np.ndarray, ang_n: np.ndarray, spd_dev: np.ndarray,
           spd_x: np.ndarray, spd_f: np.ndarray, spd_n: np.ndarray, speed: np.ndarray, has_speed: bool):
    """The delivered thrust (p, B) N and the forces F_x, F_y (p, B) and tau (3, B) of the present
    state (:meth:`DeviceBank.forces`): force direction (a pod astern: alpha + 180), efficiency times
    the angle table of the devices ``ang_dev`` (tables padded, (k, L), ``ang_n`` points each) and,
    with ``has_speed``, the speed table of ``spd_dev`` over ``speed`` (B,); a rotatable device's
    delivered thrust >= 0 along its force direction, a fixed device's signed along its direction."""
    p, B = T.shape
    deg = np.pi / 180.0
    F = np.empty((p, B))
    fx = np.empty((p, B))
    fy = np.empty((p, B))
    tau = np.zeros((3, B))
    dd = np.empty((p, B))
    for i in range(p):
        for b in range(B):
            d = alpha[i, b] + 180.0 if (not fixed[i] and T[i, b] < 0.0) else alpha[i, b]
            dd[i, b] = (d + 180.0) % 360.0 - 180.0
            F[i, b] = eff[i]
    for q in range(ang_dev.shape[0]):
        i = ang_dev[q]
        _scale(F[i], dd[i] % 360.0, ang_x[q, :ang_n[q]], ang_f[q, :ang_n[q]])
    if has_speed:
        spd_abs = np.abs(speed)
        for q in range(spd_dev.shape[0]):
            _scale(F[spd_dev[q]], spd_abs, spd_x[q, :spd_n[q]], spd_f[q, :spd_n[q]])
    for i in range(p):
        for b in range(B):
            mag = F[i, b] * T[i, b]
            F[i, b] = mag if fixed[i] else abs(mag)
            r = (alpha[i, b] if fixed[i] else dd[i, b]) * deg
            fx[i, b] = F[i, b] * np.cos(r)
            fy[i, b] = F[i, b] * np.sin(r)
    for b in range(B if p else 0):  # sums over the devices in order (numpy's sum over axis 0)
        tau[0, b] = fx[0, b]
        tau[1, b] = fy[0, b]
        tau[2, b] = lx[0] * fy[0, b] - ly[0] * fx[0, b]
    for i in range(1, p):
        for b in range(B):
            tau[0, b] += fx[i, b]
            tau[1, b] += fy[i, b]
            tau[2, b] += lx[i] * fy[i, b] - ly[i] * fx[i, b]
    return F, fx, fy, tau
