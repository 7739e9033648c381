"""Which gain files reproduce a design of the thesis, recognised by content.

A report compares a design with the thesis's Tables 6.1-6.3 only when the gain file *is* one
of the three designs of thesis 6.2: the Cybership II design model of Table E.1, the gains
(5.59)-(5.61) of Omega = diag(1.2, 0.7, 0.8), Lambda = I, Ki = 0.02 I (6.3), and the
acceleration gain Ka H_f(0) Pi = diag(gamma_1 m11, gamma_2 m22, 0) of Table 6.1 (PID, low AFB
gamma_1 = 0.78, high AFB gamma_1 = 2.0; gamma_2 = 0 as in the experiments, 6.4).  The filter
constant T_f is not published, so any low-pass filter is accepted.  The name of a file plays no
part: a design called ``cs2-pid`` on another vessel is not the thesis's PID, and a renamed copy
of the shipped design still is.
"""

from __future__ import annotations

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.control.tuning import pole_placement, virtual_mass
from dpdesign.report.thesis import (
    THESIS_GAIN_FRACTION,
    THESIS_KI,
    THESIS_LAMBDA,
    THESIS_MODEL_D,
    THESIS_MODEL_M,
    THESIS_OMEGA,
)

#: relative tolerance of the comparison (the published values have 2-4 digits; the shipped
#: specs hold them exactly, so anything looser than rounding would only admit other designs)
RTOL = 1e-9


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    scale = max(float(np.max(np.abs(b))), 1e-300)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= RTOL * scale))


def thesis_design(g: ControlLaw) -> str | None:
    """The key of :data:`~dpdesign.report.thesis.THESIS` (``pid``, ``low-afb``, ``high-afb``)
    whose design ``g`` is, or None (any other design, vessel or method)."""
    M, D = np.array(THESIS_MODEL_M), np.array(THESIS_MODEL_D)
    if g.backstepping is not None or not (_close(g.M, M) and _close(g.D, D)) or np.any(g.G != 0):
        return None
    if g.Ka.size and g.filter.kind != "lowpass":
        return None
    M_a = virtual_mass(g.M, g.Ka, g.filter.dc_gain if g.filter.n_a else np.zeros((0, 0)), g.filter.Pi)
    for key, gamma in THESIS_GAIN_FRACTION.items():
        target = M + np.diag([gamma[0] * M[0, 0], gamma[1] * M[1, 1], 0.0])
        if not _close(M_a, target):
            continue
        tun = pole_placement(D, np.diag(THESIS_OMEGA), np.diag(THESIS_LAMBDA), target, Ki=np.diag(THESIS_KI))
        if _close(g.Kp, tun.Kp) and _close(g.Kd, tun.Kd) and _close(g.Ki, tun.Ki):
            return key
    return None


__all__ = ["thesis_design", "RTOL"]
