"""Pluggable state estimators for the closed loop (certainty equivalence, thesis 5.4.3,
(5.71)-(5.72): the controller uses the estimates as if they were the states).

An estimator has ``update(k, y_eta, y_acc, y_r, tau, truth) -> (eta^, nu^, nu'^)`` called
once per base step: ``y_eta`` the newest position/heading sample or None, ``y_acc`` the
compensated surge and sway accelerations, ``y_r`` the measured yaw rate, ``tau`` the
commanded force of the last control step (body, N, N, N m), ``truth`` the low-frequency
plant state and acceleration (only :class:`PerfectEstimator` may look at it).

* :class:`PerfectEstimator`: the true low-frequency eta, nu, nu' (ideal wave filtering).
* :class:`LinearObserverEstimator`: the linear observer of an observer gain file
  (``dpdesign.observer-gains/1``, :mod:`dpdesign.observer.gainfile`) or an
  :class:`~dpdesign.observer.model.ObserverSystem`, i.e. z' = A z + B u at psi = 0 with
  u = [y1, y2, y3, tau].  The Earth-fixed 3-blocks (those with S^T blocks in S_z, (4.91))
  are rotated into the measured-heading frame, propagated by the exact zero-order-hold
  discretisation of (A, B), and rotated back:  z_{k+1} = T(psi_k) (Phi T(psi_k)^T z_k +
  Gamma u_k^b).  This is the Earth-frame observer z' = T A T^T z + T B u^b, whose
  error dynamics in the rotated frame are (A_z + r S_z) of (4.90)-(4.91).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from scipy.linalg import expm

from ..errors import GainFileError


class Estimator(Protocol):
    name: str

    def update(self, k: int, y_eta, y_acc: tuple, y_r: float, tau: np.ndarray,
               truth: tuple) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...


class PerfectEstimator:
    """Returns the plant's low-frequency state: ``truth`` = (state tuple, nu' tuple)."""

    name = "perfect"

    def update(self, k, y_eta, y_acc, y_r, tau, truth):
        s, nud = truth
        return np.array(s[:3]), np.array(s[3:]), np.array(nud)


def zoh(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation: Phi = e^{A h}, Gamma = int_0^h e^{A s} ds B."""
    n, m = A.shape[0], B.shape[1]
    blk = np.zeros((n + m, n + m))
    blk[:n, :n] = A * h
    blk[:n, n:] = B * h
    E = expm(blk)
    return E[:n, :n], E[:n, n:]


_POS_IN = {"y_x": 0, "y_y": 1, "y_psi": 2}
_EST_OUT = ("x_hat", "y_hat", "psi_hat", "u_hat", "v_hat", "r_hat", "udot_hat", "vdot_hat", "rdot_hat")


@dataclass(frozen=True)
class ObserverMatrices:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    S_z: np.ndarray
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    name: str = "observer"


def observer_matrices_from_file(path) -> ObserverMatrices:
    """Read the ``state_space`` of an observer gain file (its r_max certificate is re-verified
    by :func:`dpdesign.observer.gainfile.load_observer_gain_file`)."""
    from ..observer.gainfile import load_observer_gain_file
    from ..validate import Node

    doc = load_observer_gain_file(path)
    ss = Node(doc["state_space"], str(path), "state_space", GainFileError)
    A = ss["A"].matrix()
    n = A.shape[0]
    ins = [x.string() for x in ss["inputs"].list()]
    outs = [x.string() for x in ss["outputs"].list()]
    B = ss["B"].matrix(n, len(ins))
    C = ss["C"].matrix(len(outs), n)
    D = ss["D"].matrix(len(outs), len(ins))
    return ObserverMatrices(A, B, C, D, ss["S_z"].matrix(n, n), tuple(ins), tuple(outs), str(doc.get("name", path)))


class LinearObserverEstimator:
    """Discretised linear wave-filtering observer with heading rotation (module docstring)."""

    def __init__(self, mats: ObserverMatrices, h: float):
        self.name = mats.name
        missing = [o for o in _EST_OUT if o not in mats.outputs]
        if missing:
            raise GainFileError(mats.name, "state_space.outputs", f"the estimates {list(_EST_OUT)}",
                                f"missing {missing}")
        self._out = [mats.outputs.index(o) for o in _EST_OUT]
        known = set(_POS_IN) | {"y_r", "y_udot", "y_vdot", "tau_surge", "tau_sway", "tau_yaw"}
        bad = [i for i in mats.inputs if i not in known]
        if bad:
            raise GainFileError(mats.name, "state_space.inputs", f"inputs the simulator measures {sorted(known)}",
                                f"{bad}")
        self.inputs = mats.inputs
        self.Phi, self.Gamma = zoh(mats.A, mats.B, h)
        self.C, self.D = mats.C[self._out], mats.D[self._out]
        # Earth-fixed 3-blocks: S_z[k:k+3, k:k+3] == S^T
        n = mats.A.shape[0]
        self._blocks = [k for k in range(0, n - 1) if mats.S_z[k, k + 1] == 1.0 and mats.S_z[k + 1, k] == -1.0]
        self._ix = np.array(self._blocks, dtype=int)
        self._iy = self._ix + 1
        self.z = np.zeros(n)
        self._u = np.zeros(len(mats.inputs))
        self._y_eta = None
        self._sel = {name: i for i, name in enumerate(mats.inputs)}

    def _rotate(self, z: np.ndarray, psi: float) -> np.ndarray:
        """T(psi) z: rotate every Earth-fixed (x, y) pair by R(psi)."""
        c, s = math.cos(psi), math.sin(psi)
        out = z.copy()
        zx, zy = z[self._ix], z[self._iy]
        out[self._ix] = c * zx - s * zy
        out[self._iy] = s * zx + c * zy
        return out

    def initialise(self, eta0: np.ndarray) -> None:
        """Start at rest at the measured position (eta^ = eta0, everything else zero)."""
        self.z = np.zeros_like(self.z)
        # eta block: the Earth-fixed block reproducing eta in the output map
        Ceta = self.C[:3]
        sol, *_ = np.linalg.lstsq(Ceta, np.asarray(eta0, dtype=float), rcond=None)
        self.z = sol
        self._y_eta = np.asarray(eta0, dtype=float)

    def update(self, k, y_eta, y_acc, y_r, tau, truth):
        if y_eta is not None:
            self._y_eta = np.asarray(y_eta, dtype=float)
        if self._y_eta is None:
            self.initialise(np.zeros(3))
        y = self._y_eta
        psi = float(y[2])
        c, s = math.cos(psi), math.sin(psi)
        u, sel = self._u, self._sel
        # rotated position measurement R^T(psi) y1 (the psi component is not rotated)
        vals = {"y_x": c * y[0] + s * y[1], "y_y": -s * y[0] + c * y[1], "y_psi": y[2], "y_r": y_r,
                "y_udot": y_acc[0], "y_vdot": y_acc[1], "tau_surge": tau[0], "tau_sway": tau[1], "tau_yaw": tau[2]}
        for name, i in sel.items():
            u[i] = vals[name]
        zb = self._rotate(self.z, -psi)
        est = self.C @ zb + self.D @ u
        zb = self.Phi @ zb + self.Gamma @ u
        self.z = self._rotate(zb, psi)
        eta = np.array([c * est[0] - s * est[1], s * est[0] + c * est[1], est[2]])
        return eta, est[3:6].copy(), est[6:9].copy()


def observer_matrices_from_system(system, name: str = "observer") -> ObserverMatrices:
    """Wrap an :class:`~dpdesign.observer.model.ObserverSystem` (e.g. ``design_observer(spec).system``)."""
    return ObserverMatrices(system.A, system.B, system.C, system.D, system.S_z, tuple(system.inputs),
                            tuple(system.outputs), name)


def observer_matrices_from_spec(path) -> ObserverMatrices:
    """Design the simplified observer of an observer spec (4.4) and wrap its state space."""
    from ..observer.spec import load_observer_spec
    from ..observer.synth import design_observer

    spec = load_observer_spec(path)
    return observer_matrices_from_system(design_observer(spec).system, spec.name)
