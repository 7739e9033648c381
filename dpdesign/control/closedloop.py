"""Closed-loop error dynamics of the commutating PID with (optional) dynamic
acceleration feedback, thesis eq. (5.20)-(5.23) and (5.44)-(5.51).

States x_e = [xi, eta_e, nu_e, a_f] (9 + n_a); the yaw-rate dependence is
separated as z' = (A_c + r S_T) z, eq. (5.25).  With B_M = B_f Pi M^-1:

    A_c = [[ 0,        I,        0,              0          ],
           [ 0,        0,        I,              0          ],
           [-M^-1 Ki, -M^-1 Kp, -M^-1 (D + Kd), -M^-1 Ka    ],
           [-B_M Ki,  -B_M Kp,  -B_M (D + Kd),   A_f - B_M Ka]]

The disturbance w (body frame, N, N, N m) enters nu_e through M^-1 and a_f
through B_M (the thesis prints I for the first block of E in (5.51); M^-1 is what
(5.45) gives, since the disturbance is a force in M nu' = ... + w).  A mooring stiffness G
adds -M^-1 G to the eta_e column (eq. (2.68)).  The control is tau = -K x_e with
K = [Ki, Kp, Kd, Ka] (5.24).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.modelling.kinematics import S_T

DOF = ("surge", "sway", "yaw")
ETA = ("x", "y", "psi")
NU = ("u", "v", "r")
XI = ("xi_x", "xi_y", "xi_psi")

#: The disturbance inputs w of the closed loop, in the order of the columns of E.
INPUTS = ("w_surge", "w_sway", "w_yaw")
#: The control outputs tau = -K x_e, in the order of the rows of K.
TAU = ("tau_surge", "tau_sway", "tau_yaw")

#: Input names accepted for disturbance channels (w per degree of freedom).
INPUT_ALIASES = {
    "w_surge": 0, "w1": 0, "w_sway": 1, "w2": 1, "w_yaw": 2, "w3": 2,
}

#: Output names accepted for performance channels.
OUTPUT_ALIASES = {
    **{n: ("state", i) for i, n in enumerate(XI)},
    **{n: ("state", 3 + i) for i, n in enumerate(ETA)},
    **{n: ("state", 6 + i) for i, n in enumerate(NU)},
    "tau_surge": ("tau", 0), "tau1": ("tau", 0),
    "tau_sway": ("tau", 1), "tau2": ("tau", 1),
    "tau_yaw": ("tau", 2), "tau3": ("tau", 2),
}


def sorted_poles(A: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``A`` sorted by real, then imaginary part (the order of every pole list)."""
    ev = np.linalg.eigvals(A)
    return ev[np.lexsort((ev.imag, ev.real))]


@dataclass(frozen=True)
class AccelerationFilter:
    """Acceleration filter a_f' = A_f a_f + B_f y_a, y_a = Pi nu_dot (eq. (5.44), (5.52)-(5.53))."""

    A_f: np.ndarray  # n_a x n_a
    B_f: np.ndarray  # n_a x n_ya
    Pi: np.ndarray   # n_ya x 3 projection of measured accelerations
    kind: str = "lowpass"
    T_f_s: float | None = None

    @property
    def n_a(self) -> int:
        return self.A_f.shape[0]

    @property
    def dc_gain(self) -> np.ndarray:
        """H_f(0) = -A_f^-1 B_f: the low-frequency gain from y_a to a_f."""
        return -np.linalg.solve(self.A_f, self.B_f)

    @staticmethod
    def lowpass(T_f_s: float, measured: list[int]) -> AccelerationFilter:
        """First-order low-pass of eq. (5.52): A_f = -B_f = -I / T_f."""
        n = len(measured)
        Pi = np.zeros((n, 3))
        for k, i in enumerate(measured):
            Pi[k, i] = 1.0
        return AccelerationFilter(-np.eye(n) / T_f_s, np.eye(n) / T_f_s, Pi, "lowpass", T_f_s)

    @staticmethod
    def none() -> AccelerationFilter:
        return AccelerationFilter(np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 3)), "none", None)


#: (5.54) asks T_f << min(m11/d11, m22/d22); a filter time constant up to this fraction of the
#: vessel's shortest surge/sway time constant counts as small (the shipped designs use about 1/10)
FILTER_TF_FRACTION = 0.2


@dataclass(frozen=True)
class FilterCondition:
    """Condition (5.54) on the acceleration filter: its slowest time constant ``T_f_s`` (T_f of the
    low-pass (5.52); 1 / the slowest decay rate of a state-space A_f) against the vessel's
    ``vessel_s`` = min(m11/d11, m22/d22); ``ok`` when T_f <= :data:`FILTER_TF_FRACTION` * vessel_s."""

    T_f_s: float
    vessel_s: float
    limit_s: float

    @property
    def ok(self) -> bool:
        return self.T_f_s <= self.limit_s


def filter_condition(M: np.ndarray, D: np.ndarray, filt: AccelerationFilter) -> FilterCondition | None:
    """(5.54) for ``filt`` on the vessel (M, D); None without a filter or without surge/sway
    damping (no time constant to compare with)."""
    if filt.n_a == 0:
        return None
    d = np.diag(D)[:2]
    if np.any(d <= 0):
        return None
    tau = float(min(M[0, 0] / d[0], M[1, 1] / d[1]))
    T_f = filt.T_f_s if filt.T_f_s is not None else float(1.0 / np.min(-np.linalg.eigvals(filt.A_f).real))
    return FilterCondition(float(T_f), tau, FILTER_TF_FRACTION * tau)


@dataclass(frozen=True)
class Channel:
    """A single-input single-output (or MIMO) closed-loop channel w -> z as (A, B, C, D)."""

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    @property
    def label(self) -> str:
        return f"{','.join(self.inputs)}->{','.join(self.outputs)}"


@dataclass(frozen=True)
class ClosedLoop:
    """x_e' = A_c x_e + E w with tau = -K x_e (eq. (5.49)-(5.51))."""

    A: np.ndarray
    E: np.ndarray
    K: np.ndarray
    n_a: int
    a_f_dof: tuple[int, ...] | None = None  # DOF filtered by each a_f state (low-pass filters)

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def state_names(self) -> list[str]:
        return list(XI + ETA + NU) + [f"a_f{i + 1}" for i in range(self.n_a)]

    @property
    def S_T(self) -> np.ndarray:
        """blkdiag(S^T, S^T, 0_{3+n_a}) of eq. (5.25)."""
        return S_T(self.n, 2)

    @property
    def mirror(self) -> np.ndarray | None:
        """Port-starboard signature J of the states (+1: x, u, surge; -1: y, psi, v, r, sway, yaw).

        J A_c J = A_c holds when the vessel and gains have no surge-sway/yaw coupling; the
        r_max solver checks it exactly before using the symmetry (see rmax.RmaxSolver)."""
        sig = [1, -1, -1] * 3
        if self.n_a:
            if self.a_f_dof is None:
                return None
            sig += [1 if d == 0 else -1 for d in self.a_f_dof]
        return np.array(sig, dtype=float)

    @property
    def poles(self) -> np.ndarray:
        return sorted_poles(self.A)

    def full_channel(self) -> Channel:
        """Every disturbance to every state and to the control: z = [x_e; tau] = [I; -K] x_e, w = INPUTS.

        Each channel of :meth:`channel` is a sub-block of it (the same rows and columns), so the
        norms of a gain file are those of its sub-systems."""
        outs = tuple(self.state_names) + TAU
        C = np.vstack([np.eye(self.n), -self.K])
        return Channel(INPUTS, outs, self.A, self.E, C, np.zeros((len(outs), len(INPUTS))))

    def channel(self, inputs: list[str] | str, outputs: list[str] | str) -> Channel:
        """State-space realisation of the channel from named disturbances to named outputs."""
        ins = [inputs] if isinstance(inputs, str) else list(inputs)
        outs = [outputs] if isinstance(outputs, str) else list(outputs)
        cols = []
        for name in ins:
            if name not in INPUT_ALIASES:
                raise KeyError(f"unknown input '{name}' (known: {sorted(INPUT_ALIASES)})")
            cols.append(INPUT_ALIASES[name])
        rows = []
        for name in outs:
            if name not in OUTPUT_ALIASES:
                raise KeyError(f"unknown output '{name}' (known: {sorted(OUTPUT_ALIASES)})")
            kind, i = OUTPUT_ALIASES[name]
            if kind == "state":
                row = np.zeros(self.n)
                row[i] = 1.0
            else:
                row = -self.K[i, :]
            rows.append(row)
        B = self.E[:, cols]
        C = np.vstack(rows)
        return Channel(tuple(ins), tuple(outs), self.A, B, C, np.zeros((len(outs), len(ins))))


def closed_loop(M: np.ndarray, D: np.ndarray, Ki: np.ndarray, Kp: np.ndarray, Kd: np.ndarray,
                Ka: np.ndarray | None = None, filt: AccelerationFilter | None = None,
                G: np.ndarray | None = None) -> ClosedLoop:
    """Assemble A_c and E of eq. (5.21) (no acceleration feedback) or (5.50)-(5.51).

    ``M``, ``D``, ``G`` are the vessel's inertia, damping and mooring matrices;
    ``Ki``, ``Kp``, ``Kd`` (3 x 3) and ``Ka`` (3 x n_a) the gains.  Inputs are not
    modified.
    """
    filt = filt if filt is not None else AccelerationFilter.none()
    n_a = filt.n_a
    Ka = np.zeros((3, n_a)) if Ka is None else np.asarray(Ka, dtype=float)
    if Ka.shape != (3, n_a):
        raise ValueError(f"Ka has shape {Ka.shape}; expected (3, {n_a}) for this acceleration filter")
    G = np.zeros((3, 3)) if G is None else G
    Minv = np.linalg.inv(M)
    I = np.eye(3)
    n = 9 + n_a
    A = np.zeros((n, n))
    A[0:3, 3:6] = I
    A[3:6, 6:9] = I
    A[6:9, 0:3] = -Minv @ Ki
    A[6:9, 3:6] = -Minv @ (Kp + G)
    A[6:9, 6:9] = -Minv @ (D + Kd)
    E = np.zeros((n, 3))
    E[6:9, :] = Minv
    if n_a:
        BM = filt.B_f @ filt.Pi @ Minv
        A[6:9, 9:] = -Minv @ Ka
        A[9:, 0:3] = -BM @ Ki
        A[9:, 3:6] = -BM @ (Kp + G)
        A[9:, 6:9] = -BM @ (D + Kd)
        A[9:, 9:] = filt.A_f - BM @ Ka
        E[9:, :] = BM
    K = np.hstack([Ki, Kp, Kd, Ka])
    a_f_dof = None
    if n_a and filt.kind == "lowpass" and n_a == filt.Pi.shape[0]:
        a_f_dof = tuple(int(np.argmax(row)) for row in filt.Pi)
    return ClosedLoop(A, E, K, n_a, a_f_dof)
