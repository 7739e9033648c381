"""Reference trajectory about a centre of rotation (COR), thesis 5.2, eq. (5.8)-(5.10).

Given a smooth Earth-fixed trajectory of the COR, eta_dr with derivatives, and the COR's
body position r_br = [x_br, y_br, 0], the desired trajectory of the body origin is

    eta_d  = eta_dr - R(psi_d) r_br                                         (5.8)
    nu_d   = R^T(psi_d) eta_dr' - r_d S r_br                                (5.9)
    nu_d'  = R^T(psi_d) eta_dr'' - r_d R^T(psi_d) S eta_dr' - r_d' S r_br   (5.10)

with psi_d = eta_dr[2], r_d = eta_dr'[2].  The COR trajectory is a sequence of set-points:
at ``time_s`` it moves from the previous set-point to ``eta`` in ``ramp_s`` seconds along a
quintic (minimum-jerk) blend, or jumps (``ramp_s = 0``, the step of 7.4.2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.kinematics import S


@dataclass(frozen=True)
class SetPoint:
    time_s: float
    eta: tuple[float, float, float]   # [x m, y m, psi rad] of the COR
    ramp_s: float = 0.0


@dataclass(frozen=True)
class ReferenceTrajectory:
    """eta_d, nu_d, nu_d' (n x 3 each) on the time grid t."""

    t: np.ndarray
    eta_d: np.ndarray
    nu_d: np.ndarray
    nud_d: np.ndarray


def cor_trajectory(setpoints: tuple[SetPoint, ...], t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """eta_dr and its first two derivatives (n x 3) on ``t`` (vectorised)."""
    t = np.asarray(t, dtype=float)
    pos = np.zeros((t.size, 3))
    vel = np.zeros((t.size, 3))
    acc = np.zeros((t.size, 3))
    prev = np.zeros(3)
    for sp in sorted(setpoints, key=lambda s: s.time_s):
        target = np.asarray(sp.eta, dtype=float)
        d = target - prev
        if sp.ramp_s > 0:
            s = np.clip((t - sp.time_s) / sp.ramp_s, 0.0, 1.0)
            inside = (t > sp.time_s) & (t < sp.time_s + sp.ramp_s)
            p = 10 * s**3 - 15 * s**4 + 6 * s**5
            dp = np.where(inside, (30 * s**2 - 60 * s**3 + 30 * s**4) / sp.ramp_s, 0.0)
            ddp = np.where(inside, (60 * s - 180 * s**2 + 120 * s**3) / sp.ramp_s**2, 0.0)
        else:
            p = (t >= sp.time_s).astype(float)
            dp = ddp = np.zeros_like(t)
        pos += p[:, None] * d[None, :]
        vel += dp[:, None] * d[None, :]
        acc += ddp[:, None] * d[None, :]
        prev = target
    pos += 0.0
    return pos, vel, acc


def reference_trajectory(setpoints: tuple[SetPoint, ...], r_br: tuple[float, float], t: np.ndarray,
                         eta0: np.ndarray | None = None) -> ReferenceTrajectory:
    """(5.8)-(5.10) for the COR set-points, starting from ``eta0`` of the COR (default 0)."""
    pr, vr, ar = cor_trajectory(setpoints, t)
    if eta0 is not None:
        pr = pr + np.asarray(eta0)[None, :]
    rb = np.array([r_br[0], r_br[1], 0.0])
    psi, r, rdot = pr[:, 2], vr[:, 2], ar[:, 2]
    c, s = np.cos(psi), np.sin(psi)
    Rr = np.column_stack([c * rb[0] - s * rb[1], s * rb[0] + c * rb[1], np.zeros_like(c)])
    eta_d = pr - Rr
    def RT(v):
        return np.column_stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]])
    Srb = S @ rb
    nu_d = RT(vr) - r[:, None] * Srb[None, :]
    nud_d = RT(ar) - r[:, None] * RT(vr @ S.T) - rdot[:, None] * Srb[None, :]
    return ReferenceTrajectory(np.asarray(t, dtype=float), eta_d, nu_d, nud_d)
