"""Plants for LMI state-feedback synthesis, thesis eq. (5.29)-(5.30):

    x' = A x + B_w w + B_u u,   z_inf = C_z x + D_zw w + D_zu u,   z_2 = C_2 x + D_2u u,   u = -K x

* :class:`LtiPlant`: any continuous-time plant (``kind: lti-plant`` specs), with an
  optional rotation structure ``S_T`` for the prescribed-r_max constraint (5.41).
* :func:`dp_plant`: the DP error dynamics of the commutating PID (5.20)-(5.23),
  states x = [xi, eta_e, nu_e] with xi' = eta_e, eta_e' = nu_e (+ r S_T x, (5.25)) and
  M nu_e' = -D nu_e - G eta_e + tau + w, extended by the acceleration-filter states of
  (5.44), a_f' = A_f a_f + B_f Pi nu_e'.  The control input is tau, so the state
  feedback u = -K x is tau = -Ki xi - Kp eta_e - Kd nu_e - Ka a_f ((5.17), (5.44),
  written in the rotated coordinates of (5.20)) and K = [Ki, Kp, Kd, Ka] (5.24).
  Assembling it with :func:`dpdesign.control.closedloop.closed_loop` gives A - B_u K exactly.
* :func:`random_plant`: well-posed random stabilisable plants of any size, for the tests and
  the dimension benchmark (benchmarks/bench_lmi.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dpdesign.control.closedloop import DOF, ETA, INPUT_ALIASES, NU, OUTPUT_ALIASES, XI, AccelerationFilter
from dpdesign.modelling.kinematics import S_T as rotation_structure


@dataclass(frozen=True)
class LtiPlant:
    """Generic plant (5.29); ``C_2``/``D_2u`` default to ``C_z``/``D_zu`` when absent."""

    A: np.ndarray
    B_w: np.ndarray
    B_u: np.ndarray
    C_z: np.ndarray
    D_zu: np.ndarray
    D_zw: np.ndarray
    C_2: np.ndarray | None = None
    D_2u: np.ndarray | None = None
    S_T: np.ndarray | None = None
    state_names: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()
    disturbance_names: tuple[str, ...] = ()
    output_names: tuple[str, ...] = ()
    h2_output_names: tuple[str, ...] = ()

    def __post_init__(self):
        n, m, p = self.n, self.m, self.B_w.shape[1]
        shapes = {"A": (self.A, (n, n)), "B_w": (self.B_w, (n, p)), "B_u": (self.B_u, (n, m)),
                  "C_z": (self.C_z, (self.C_z.shape[0], n)),
                  "D_zu": (self.D_zu, (self.C_z.shape[0], m)), "D_zw": (self.D_zw, (self.C_z.shape[0], p))}
        if self.C_2 is not None:
            shapes["C_2"] = (self.C_2, (self.C_2.shape[0], n))
            shapes["D_2u"] = (self.D_2u, (self.C_2.shape[0], m))
        if self.S_T is not None:
            shapes["S_T"] = (self.S_T, (n, n))
        for name, (M, shape) in shapes.items():
            if M is None or M.shape != shape:
                raise ValueError(f"plant matrix {name} has shape {None if M is None else M.shape}; "
                                 f"expected {shape}")

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def m(self) -> int:
        return self.B_u.shape[1]

    @property
    def h2_C(self) -> np.ndarray:
        return self.C_z if self.C_2 is None else self.C_2

    @property
    def h2_D(self) -> np.ndarray:
        return self.D_zu if self.C_2 is None else self.D_2u

    def closed_loop(self, K: np.ndarray) -> dict[str, np.ndarray]:
        """A_cl = A - B_u K, C_cl = C_z - D_zu K, C2_cl = C_2 - D_2u K (u = -K x, (5.30))."""
        return {"A": self.A - self.B_u @ K, "B": self.B_w.copy(), "C": self.C_z - self.D_zu @ K,
                "D": self.D_zw.copy(), "C2": self.h2_C - self.h2_D @ K}


@dataclass(frozen=True)
class DpPlant:
    """The DP plant with the data needed to map K back to Ki, Kp, Kd, Ka."""

    plant: LtiPlant
    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    filter: AccelerationFilter
    weights: dict = field(default_factory=dict)

    def split_gain(self, K: np.ndarray) -> dict[str, np.ndarray]:
        """K = [Ki, Kp, Kd, Ka] of eq. (5.24)/(5.44)."""
        return {"Ki": K[:, 0:3].copy(), "Kp": K[:, 3:6].copy(), "Kd": K[:, 6:9].copy(), "Ka": K[:, 9:].copy()}


def _state_row(n: int, i: int) -> np.ndarray:
    r = np.zeros(n)
    r[i] = 1.0
    return r


def dp_plant(M: np.ndarray, D: np.ndarray, filt: AccelerationFilter | None = None,
             G: np.ndarray | None = None, disturbances: dict[str, float] | None = None,
             hinf_outputs: dict[str, float] | None = None,
             h2_outputs: dict[str, float] | None = None) -> DpPlant:
    """DP plant of (5.20)-(5.23) (+ (5.44) with acceleration feedback) for LMI synthesis.

    ``disturbances`` maps names of w (``w_surge``, ``w_sway``, ``w_yaw``) to the size of
    a unit disturbance, N or N m (column scaling of B_w); ``hinf_outputs`` and
    ``h2_outputs`` map output names (``xi_x``..``psi``, ``u``, ``v``, ``r``, ``a_f1``..,
    ``tau_surge``..) to weights in 1/(unit of the output).  Inputs are not modified.
    """
    filt = filt if filt is not None else AccelerationFilter.none()
    G = np.zeros((3, 3)) if G is None else np.asarray(G, dtype=float)
    M, D = np.asarray(M, dtype=float), np.asarray(D, dtype=float)
    n_a = filt.n_a
    n = 9 + n_a
    Minv = np.linalg.inv(M)
    A = np.zeros((n, n))
    A[0:3, 3:6] = np.eye(3)
    A[3:6, 6:9] = np.eye(3)
    A[6:9, 3:6] = -Minv @ G
    A[6:9, 6:9] = -Minv @ D
    B = np.zeros((n, 3))
    B[6:9, :] = Minv
    if n_a:
        BM = filt.B_f @ filt.Pi @ Minv
        A[9:, 3:6] = -BM @ G
        A[9:, 6:9] = -BM @ D
        A[9:, 9:] = filt.A_f
        B[9:, :] = BM
    disturbances = dict(disturbances or {"w_surge": 1.0, "w_sway": 1.0, "w_yaw": 1.0})
    hinf_outputs = dict(hinf_outputs or {})
    af_names = [f"a_f{i + 1}" for i in range(n_a)]
    cols, dnames = [], []
    for name, wgt in disturbances.items():
        if name not in INPUT_ALIASES:
            raise KeyError(f"unknown disturbance '{name}' (known: {sorted(INPUT_ALIASES)})")
        cols.append(B[:, INPUT_ALIASES[name]] * float(wgt))
        dnames.append(name)
    B_w = np.column_stack(cols) if cols else np.zeros((n, 0))

    def outputs(spec: dict[str, float]):
        Cr, Dr, names = [], [], []
        for name, wgt in spec.items():
            wgt = float(wgt)
            if name in af_names:
                Cr.append(wgt * _state_row(n, 9 + af_names.index(name)))
                Dr.append(np.zeros(3))
            elif name in OUTPUT_ALIASES:
                kind, i = OUTPUT_ALIASES[name]
                if kind == "state":
                    Cr.append(wgt * _state_row(n, i))
                    Dr.append(np.zeros(3))
                else:
                    Cr.append(np.zeros(n))
                    Dr.append(wgt * _state_row(3, i))
            else:
                raise KeyError(f"unknown output '{name}' (known: {sorted(OUTPUT_ALIASES) + af_names})")
            names.append(name)
        return (np.vstack(Cr) if Cr else np.zeros((0, n)), np.vstack(Dr) if Dr else np.zeros((0, 3)),
                tuple(names))

    C_z, D_zu, znames = outputs(hinf_outputs)
    C_2 = D_2u = None
    z2names: tuple[str, ...] = ()
    if h2_outputs:
        C_2, D_2u, z2names = outputs(h2_outputs)
    plant = LtiPlant(A=A, B_w=B_w, B_u=B, C_z=C_z, D_zu=D_zu, D_zw=np.zeros((C_z.shape[0], B_w.shape[1])),
                     C_2=C_2, D_2u=D_2u, S_T=rotation_structure(n, 2),
                     state_names=tuple(XI + ETA + NU) + tuple(af_names),
                     input_names=tuple(f"tau_{d}" for d in DOF), disturbance_names=tuple(dnames),
                     output_names=znames, h2_output_names=z2names)
    return DpPlant(plant, M.copy(), D.copy(), G.copy(), filt,
                   {"disturbances": disturbances, "hinf_outputs": hinf_outputs, "h2_outputs": dict(h2_outputs or {})})


def random_unstable_plant(n: int, seed: int = 0) -> LtiPlant:
    """Random unstable plant (reproducible from ``seed``): A = N(0, 1/n) + 0.3 I, n/3 inputs, n/4
    disturbances, z = [C_1 x + D_1 u; u] with D_1 = 0.3 N(0, 1) (cross term C_z^T D_zu != 0, D_zu of
    full column rank): the plants of the high-gain tests and benchmark (:mod:`.gainbound`)."""
    rng = np.random.default_rng(seed)
    m, p = max(1, n // 3), max(1, n // 4)
    A = rng.standard_normal((n, n)) / np.sqrt(n) + 0.3 * np.eye(n)
    B = rng.standard_normal((n, m))
    E = rng.standard_normal((n, p))
    C = np.vstack([rng.standard_normal((2, n)), np.zeros((m, n))])
    D = np.vstack([0.3 * rng.standard_normal((2, m)), np.eye(m)])
    return LtiPlant(A, E, B, C, D, np.zeros((C.shape[0], p)))


def random_plant(n: int, seed: int = 0) -> LtiPlant:
    """A well-posed random stabilisable plant of ``n`` states (reproducible from ``seed``):
    A = Q Lambda Q^T normal (Q random orthogonal) with real 2x2 blocks sigma +/- j omega,
    sigma in [-1, -0.1] except two unstable modes at sigma = 0.1, omega in [0, 1] (a 1x1 block
    when n is odd); B_u, B_w with unit columns; z = [C_1 x + D_1 u; u] with 3 unit rows C_1 and
    D_1 = 0.1 N(0, 1), so C_z^T D_zu != 0 and D_zu has full column rank (a regular problem)."""
    import scipy.linalg as sla

    rng = np.random.default_rng(seed + n)
    blocks, k = [], 0
    while k < n:
        s = 0.1 if k < 2 else -rng.uniform(0.1, 1.0)
        if k + 1 < n:
            w = rng.uniform(0.0, 1.0)
            blocks.append(np.array([[s, w], [-w, s]]))
            k += 2
        else:
            blocks.append(np.array([[s]]))
            k += 1
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    A = Q @ sla.block_diag(*blocks) @ Q.T
    B = rng.standard_normal((n, 3))
    B /= np.linalg.norm(B, axis=0)
    E = rng.standard_normal((n, 3))
    E /= np.linalg.norm(E, axis=0)
    C1 = rng.standard_normal((3, n))
    C1 /= np.linalg.norm(C1, axis=1)[:, None]
    C = np.vstack([C1, np.zeros((3, n))])
    D = np.vstack([0.1 * rng.standard_normal((3, 3)), np.eye(3)])
    return LtiPlant(A, E, B, C, D, np.zeros((6, 3)))
