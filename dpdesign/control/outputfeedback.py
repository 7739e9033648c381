"""Linear output feedback: plant + wave-filtering observer + controller by certainty
equivalence (thesis 5.4.3, (5.71)-(5.72)), at psi = 0 and without wave motion.

The foundation's closed loop (:mod:`dpdesign.control.closedloop`, (5.21)/(5.50)) feeds the controller
the true states.  In the loop the controller sees the observer's estimates instead,

    tau = -Ki xi - Kp eta^ - Kd nu^ - Ka a_f,   xi' = eta^,   a_f' = A_f a_f + B_f Pi nu'^,

with the observer z' = A_o z + B_o u, [eta^; nu^; nu'^] = C_o z + D_o u, u = [y; tau]
(:class:`~dpdesign.observer.linear.ObserverMatrices`; y are the measured positions, velocities
and accelerations named by the observer's inputs) and the design-model plant
eta' = nu, M nu' = -D nu - G eta + tau + w.  The states are x = [eta, nu, z, xi, a_f].

Every signal is linear in [x; w; tau].  The measured eta and nu are states; the measured
acceleration nu' = M^-1 (-D nu - G eta + tau + w) carries tau and w.  So wherever the
observer's D_o has non-zero entries in the rows of eta^ or nu^, in the tau columns or in the
columns of measured accelerations, the law reads tau = L_x x + L_w w + L_tau tau: an
algebraic loop, solved once as tau = (I - L_tau)^-1 [L_x, L_w] [x; w], which is well posed
only when I - L_tau is invertible (refused otherwise).  (Feed-through of the measured
positions and velocities makes tau depend on the states directly, no loop.)  For the
observers of thesis 4.4 (specs/observers), whose eta^ and nu^ rows of D_o are zero,
L_tau = 0 and L_w = 0.  nu'^ does have a direct feed-through of tau (M^-1 tau in the
observer's model), but nu'^ is not in the law: it enters only the filter's state equation
a_f', so its tau term closes no loop and is removed, like the tau terms of z', nu' and
xi' = eta^, by substituting the solution for tau.  That leaves x' = A x + B w and
tau = K_tau x + D_tau w (D_tau = (I - L_tau)^-1 L_w).  The nu'^ outputs are needed only
when the controller has an acceleration filter (n_a > 0).

Separation (Theorem 5.4 for the linear case, an observer of the design model without
feed-through into eta^, nu^): the estimation error obeys the observer's own dynamics, so
the loop's poles are those of the state-feedback closed loop together with the eigenvalues
of A_o; the tests check this.  What separation does not say is how the error,
driven by a disturbance the observer does not model, reaches the position: that is the
w -> x channel computed here (e.g. a slow bias loop turns the wave drift into a velocity
error that the derivative gain feeds back, the failure of the open-loop cs2-imu tuning in
the head-seas scenario).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.control.closedloop import Channel, sorted_poles
from dpdesign.control.law import ControlLaw
from dpdesign.observer.linear import ESTIMATE_OUTPUTS, ObserverMatrices

#: observer input name -> (signal, DOF index)
_INPUTS = {"y_x": ("eta", 0), "y_y": ("eta", 1), "y_psi": ("eta", 2),
           "y_u": ("nu", 0), "y_v": ("nu", 1), "y_r": ("nu", 2),
           "y_udot": ("nud", 0), "y_vdot": ("nud", 1), "y_rdot": ("nud", 2),
           "tau_surge": ("tau", 0), "tau_sway": ("tau", 1), "tau_yaw": ("tau", 2)}
#: estimate -> the observer outputs that hold it (nud only needed with acceleration feedback)
_ESTIMATES = {"eta": ESTIMATE_OUTPUTS[0:3], "nu": ESTIMATE_OUTPUTS[3:6], "nud": ESTIMATE_OUTPUTS[6:9]}
#: largest condition number of I - L_tau accepted for the algebraic loop (module docstring)
_MAX_LOOP_CONDITION = 1e12


@dataclass(frozen=True)
class OutputFeedbackLoop:
    """x' = A x + B w, tau = K_tau x (+ D_tau w), states [eta, nu, z, xi, a_f] (module docstring)."""

    A: np.ndarray
    B: np.ndarray
    K_tau: np.ndarray
    D_tau: np.ndarray
    n_observer: int
    n_a: int
    design: str
    observer: str
    #: the estimates [eta^; nu^] = E_x x + E_w w (after the algebraic loop), for the estimation error
    E_x: np.ndarray | None = None
    E_w: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def poles(self) -> np.ndarray:
        return sorted_poles(self.A)

    @property
    def max_real_pole(self) -> float:
        return float(np.max(self.poles.real))

    def channel(self, inp: int, out: str) -> Channel:
        """w_inp -> out, out one of x, y, psi, tau1, tau2, tau3 (inp 0, 1, 2: surge, sway, yaw)."""
        names = {"x": 0, "y": 1, "psi": 2}
        if out in names:
            C = np.zeros((1, self.n))
            C[0, names[out]] = 1.0
            D = np.zeros((1, 1))
        elif out in ("tau1", "tau2", "tau3"):
            i = int(out[-1]) - 1
            C, D = self.K_tau[i:i + 1, :], self.D_tau[i:i + 1, inp:inp + 1]
        else:
            raise KeyError(f"unknown output '{out}' (known: x, y, psi, tau1, tau2, tau3)")
        return Channel((f"w{inp + 1}",), (out,), self.A, self.B[:, inp:inp + 1], C, D)

    def error_channel(self) -> Channel:
        """w (surge, sway, yaw) -> the estimation error e = [eta - eta^; nu - nu^] (6 outputs):
        C = [I_6, 0] - E_x, D = -E_w."""
        if self.E_x is None or self.E_w is None:
            raise ValueError(f"loop '{self.design}' with '{self.observer}' was built without its estimate outputs")
        C = -self.E_x.copy()
        C[:, :6] += np.eye(6)
        return Channel(("w1", "w2", "w3"), ("e_x", "e_y", "e_psi", "e_u", "e_v", "e_r"), self.A, self.B, C,
                       -self.E_w)


def output_feedback_loop(gains: ControlLaw, obs: ObserverMatrices,
                         plant: tuple[np.ndarray, np.ndarray] | None = None) -> OutputFeedbackLoop:
    """Assemble the loop of the module docstring from a gain file and a linear observer.

    The plant is the gain file's design model (M, D, and the mooring G as -G eta), or, with
    ``plant = (M_p, D_p)``, a vessel at another loading (:mod:`dpdesign.modelling.loading`) while the
    observer and the controller keep their nominal model: the plant's eta', nu' and the measured
    acceleration nu' = M_p^-1 (-D_p nu - G eta + tau + w) use (M_p, D_p), nothing else does.  The
    observer must have been designed for the design model for the separation result to hold (at
    the design model only: with another plant the error is driven by the vessel's motion too).
    Raises ValueError, naming the observer, for inputs that are not plant signals, missing
    estimate outputs (the acceleration outputs only when the controller has n_a > 0) and a
    singular algebraic loop.
    """
    unknown = [n for n in obs.inputs if n not in _INPUTS]
    if unknown:
        raise ValueError(f"observer '{obs.name}': inputs {unknown} are not plant signals "
                         f"(known: {sorted(_INPUTS)})")
    M, Dm = (gains.M, gains.D) if plant is None else (np.asarray(plant[0], dtype=float),
                                                     np.asarray(plant[1], dtype=float))
    G = gains.G
    Minv = np.linalg.inv(M)
    nz, f = obs.A.shape[0], gains.filter
    na = f.n_a
    nx = 6 + nz + 3 + na
    ncol = nx + 6                       # every signal is linear in [x (nx), w (3), tau (3)]
    iz, ixi, iaf, iw, itau = 6, 6 + nz, 9 + nz, nx, nx + 3

    def sel(start: int, k: int) -> np.ndarray:
        s = np.zeros((k, ncol))
        s[:, start:start + k] = np.eye(k)
        return s

    sig = {"eta": sel(0, 3), "nu": sel(3, 3), "tau": sel(itau, 3)}
    w, z, xi, af = sel(iw, 3), sel(iz, nz), sel(ixi, 3), sel(iaf, na)
    sig["nud"] = Minv @ (-Dm @ sig["nu"] - G @ sig["eta"] + sig["tau"] + w)
    u_obs = np.vstack([sig[_INPUTS[n][0]][_INPUTS[n][1]] for n in obs.inputs])
    o = obs.C @ z + obs.D @ u_obs
    out_index = {n: i for i, n in enumerate(obs.outputs)}
    est = {}
    for key in ("eta", "nu", "nud") if na else ("eta", "nu"):
        missing = [n for n in _ESTIMATES[key] if n not in out_index]
        if missing:
            why = f" (needed by the acceleration feedback of '{gains.name}', n_a = {na})" if key == "nud" else ""
            raise ValueError(f"observer '{obs.name}' has no outputs {missing}{why}; "
                             f"found outputs {list(obs.outputs)}")
        est[key] = o[[out_index[n] for n in _ESTIMATES[key]]]
    law = -gains.Ki @ xi - gains.Kp @ est["eta"] - gains.Kd @ est["nu"]
    if na:
        law = law - gains.Ka @ af
    # tau = L_x x + L_w w + L_tau tau (module docstring): solve the algebraic loop once
    Q = np.eye(3) - law[:, itau:]
    cond = np.linalg.cond(Q)
    if not cond <= _MAX_LOOP_CONDITION:
        raise ValueError(f"observer '{obs.name}' with '{gains.name}': the algebraic loop through the "
                         f"observer's feed-through into eta^, nu^ is singular; expected I - L_tau "
                         f"invertible, found condition number {cond:.3g}")
    T = np.linalg.solve(Q, law[:, :itau])   # tau = T [x; w]

    def eliminate(s: np.ndarray) -> np.ndarray:
        return s[:, :itau] + s[:, itau:] @ T

    rows = [eliminate(sig["nu"]), eliminate(sig["nud"]), eliminate(obs.A @ z + obs.B @ u_obs),
            eliminate(est["eta"])]
    if na:
        rows.append(eliminate(f.A_f @ af + f.B_f @ f.Pi @ est["nud"]))
    big = np.vstack(rows)
    E = np.vstack([eliminate(est["eta"]), eliminate(est["nu"])])
    return OutputFeedbackLoop(big[:, :nx], big[:, nx:], T[:, :nx], T[:, nx:], nz, na, gains.name, obs.name,
                              E[:, :nx], E[:, nx:])
