"""The simplified observer of thesis 4.4: model (4.61)-(4.74), observer
(4.76)-(4.80) and its error dynamics A_z (4.83)-(4.91).

State (4.64)-(4.65), then the acceleration filter (4.76)::

    x = [p_w (3 m_p), eta (3), b (3), v_w (n_y2 m_v), a_w (n_y3 m_a), nu (3)],   z = [x, a_f (n_y3)]

Model at psi = 0 (the rotations are separated by T(psi) of (4.66), A2b):

    p_w' = A_pw p_w, eta' = nu, b' = -T_b^-1 b, v_w' = A_vw v_w, a_w' = A_aw a_w,
    nu' = M^-1 (-G eta + b - D nu + tau)                                      (4.68)-(4.69)
    y1 = eta + C_pw p_w, y2 = Upsilon2 nu + C_vw v_w,
    y3 = Upsilon3 nu' + C_aw a_w                                               (4.70)-(4.74)

Observer: x^' = A x^ + B tau + K y~ + K_f a_f, a_f' = T_f^-1 (-a_f + y~3) with the
gain structure (4.79)-(4.80).  The observer *is* a linear system from [y, tau]
to the estimates; at psi = 0 its state matrix equals the error-dynamics matrix
A_z of (4.90), and dT_z/dt = r S_z T_z with S_z = blkdiag(S^T, ..., S^T, 0) on
the Earth-fixed blocks (p_w, eta, b) (4.91).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dpdesign.certify.norms import freqresp
from dpdesign.modelling.kinematics import S as S_SKEW
from dpdesign.observer.wave import WaveModel

DOF = ("surge", "sway", "yaw")
POS = ("x", "y", "psi")
VEL = ("u", "v", "r")
#: the position channels of the observer, (measurement input, low-frequency estimate output): x, y, psi
POSITION_CHANNELS = tuple((f"y_{c}", f"{c}_hat") for c in POS)


def projection(measured: tuple[int, ...]) -> np.ndarray:
    """Upsilon (n_y x 3): rows of I_3 for the measured DOFs (4.24)."""
    U = np.zeros((len(measured), 3))
    for k, i in enumerate(measured):
        U[k, i] = 1.0
    return U


@dataclass(frozen=True)
class SensorConfig:
    """Which body-fixed velocities / accelerations are measured (DOF indices 0..2)."""

    velocity: tuple[int, ...] = ()
    acceleration: tuple[int, ...] = ()

    def __post_init__(self):
        for name, sel in (("velocity", self.velocity), ("acceleration", self.acceleration)):
            if len(set(sel)) != len(sel) or any(i not in (0, 1, 2) for i in sel):
                raise ValueError(f"{name} measurements must be distinct DOF indices in 0..2; got {sel}")
            if list(sel) != sorted(sel):
                raise ValueError(f"{name} measurements must be listed in DOF order (surge, sway, yaw); got {sel}")

    @property
    def Upsilon2(self) -> np.ndarray:
        return projection(self.velocity)

    @property
    def Upsilon3(self) -> np.ndarray:
        return projection(self.acceleration)

    @property
    def n_y2(self) -> int:
        return len(self.velocity)

    @property
    def n_y3(self) -> int:
        return len(self.acceleration)


@dataclass(frozen=True)
class SimplifiedGains:
    """Gains of (4.79)-(4.80) and the filter (4.76); shapes follow the state layout."""

    K11: np.ndarray  # 3 m_p x 3, wave position states from y~1
    K21: np.ndarray  # 3 x 3, eta from y~1
    K31: np.ndarray  # 3 x 3, bias from y~1
    K42: np.ndarray  # n_y2 m_v x n_y2, wave velocity states from y~2
    K53: np.ndarray  # n_y3 m_a x n_y3, wave acceleration states from y~3
    K61: np.ndarray  # 3 x 3, nu from R^T y~1
    K62: np.ndarray  # 3 x n_y2, nu from y~2
    Ka: np.ndarray   # 3 x n_y3, nu from a_f (K_f of (4.80))
    Tf_inv: np.ndarray  # n_y3 x n_y3, T_f^-1 (4.109)

    def as_dict(self) -> dict:
        return {k: np.asarray(getattr(self, k)).tolist() for k in
                ("K11", "K21", "K31", "K42", "K53", "K61", "K62", "Ka", "Tf_inv")}


@dataclass(frozen=True)
class SimplifiedModel:
    """Model matrices of (4.67)-(4.74) at psi = 0; Tb_inv holds 1/T_b per DOF (0: integrator)."""

    M: np.ndarray
    D: np.ndarray
    G: np.ndarray
    Tb_inv: np.ndarray
    sensors: SensorConfig
    wave_p: WaveModel
    wave_v: WaveModel | None
    wave_a: WaveModel | None

    def __post_init__(self):
        if self.wave_p.n != 3:
            raise ValueError(f"the position wave model needs 3 channels (x, y, psi); got {self.wave_p.n}")
        for nm, wm, ny in (("velocity", self.wave_v, self.sensors.n_y2),
                           ("acceleration", self.wave_a, self.sensors.n_y3)):
            if ny and (wm is None or wm.n != ny):
                raise ValueError(f"the {nm} wave model needs {ny} channel(s), one per measurement; "
                                 f"got {None if wm is None else wm.n}")

    # -- layout ----------------------------------------------------------
    @property
    def sizes(self) -> dict[str, int]:
        return {"p_w": self.wave_p.n_states, "eta": 3, "b": 3,
                "v_w": self.wave_v.n_states if self.sensors.n_y2 else 0,
                "a_w": self.wave_a.n_states if self.sensors.n_y3 else 0, "nu": 3}

    @property
    def slices(self) -> dict[str, slice]:
        out, k = {}, 0
        for name, n in self.sizes.items():
            out[name] = slice(k, k + n)
            k += n
        return out

    @property
    def n_x(self) -> int:
        return sum(self.sizes.values())

    @property
    def n_z(self) -> int:
        return self.n_x + self.sensors.n_y3

    @property
    def n_y(self) -> int:
        return 3 + self.sensors.n_y2 + self.sensors.n_y3

    def state_names(self) -> list[str]:
        names = [f"p_w{k // 3 + 1}_{POS[k % 3]}" for k in range(self.sizes["p_w"])]
        names += [f"{c}" for c in POS] + [f"b_{c}" for c in POS]
        n2, n3 = self.sensors.n_y2, self.sensors.n_y3
        names += [f"v_w{k // n2 + 1}_{VEL[self.sensors.velocity[k % n2]]}" for k in range(self.sizes["v_w"])]
        names += [f"a_w{k // n3 + 1}_{VEL[self.sensors.acceleration[k % n3]]}dot" for k in range(self.sizes["a_w"])]
        names += list(VEL)
        names += [f"a_f_{VEL[i]}dot" for i in self.sensors.acceleration]
        return names

    def input_names(self) -> list[str]:
        return ([f"y_{c}" for c in POS] + [f"y_{VEL[i]}" for i in self.sensors.velocity]
                + [f"y_{VEL[i]}dot" for i in self.sensors.acceleration] + [f"tau_{d}" for d in DOF])

    @staticmethod
    def output_names() -> list[str]:
        return ([f"{c}_hat" for c in POS] + [f"{c}_hat" for c in VEL] + [f"{c}dot_hat" for c in VEL]
                + [f"b_{c}_hat" for c in POS])

    # -- model matrices (4.68)-(4.74) ------------------------------------
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """A (n_x x n_x), B (n_x x 3), C_y (n_y x n_x), D_y (n_y x 3) at psi = 0."""
        sl, n = self.slices, self.n_x
        Minv = np.linalg.inv(self.M)
        A = np.zeros((n, n))
        Apw, Cpw = self.wave_p.matrices()
        A[sl["p_w"], sl["p_w"]] = Apw
        A[sl["eta"], sl["nu"]] = np.eye(3)
        A[sl["b"], sl["b"]] = -np.diag(self.Tb_inv)
        A[sl["nu"], sl["eta"]] = -Minv @ self.G
        A[sl["nu"], sl["b"]] = Minv
        A[sl["nu"], sl["nu"]] = -Minv @ self.D
        B = np.zeros((n, 3))
        B[sl["nu"]] = Minv
        U2, U3 = self.sensors.Upsilon2, self.sensors.Upsilon3
        n2, n3 = self.sensors.n_y2, self.sensors.n_y3
        C = np.zeros((self.n_y, n))
        Dy = np.zeros((self.n_y, 3))
        C[0:3, sl["p_w"]] = Cpw
        C[0:3, sl["eta"]] = np.eye(3)
        if n2:
            Avw, Cvw = self.wave_v.matrices()
            A[sl["v_w"], sl["v_w"]] = Avw
            C[3:3 + n2, sl["v_w"]] = Cvw
            C[3:3 + n2, sl["nu"]] = U2
        if n3:
            Aaw, Caw = self.wave_a.matrices()
            A[sl["a_w"], sl["a_w"]] = Aaw
            r3 = slice(3 + n2, 3 + n2 + n3)
            C[r3, sl["a_w"]] = Caw
            C[r3, sl["eta"]] = -U3 @ Minv @ self.G
            C[r3, sl["b"]] = U3 @ Minv
            C[r3, sl["nu"]] = -U3 @ Minv @ self.D
            Dy[r3] = U3 @ Minv
        return A, B, C, Dy

    def S_z(self) -> np.ndarray:
        """S_z = blkdiag(S^T, ..., S^T, 0) of (4.91): S^T on every Earth-fixed 3-block (p_w, eta, b)."""
        S = np.zeros((self.n_z, self.n_z))
        n_earth = self.sizes["p_w"] + 6
        for k in range(0, n_earth, 3):
            S[k:k + 3, k:k + 3] = S_SKEW.T
        return S

    def mirror(self) -> np.ndarray:
        """Port-starboard signature J (+1: x, u, surge; -1: y, psi, v, r) of the states z.

        J A_z J = A_z holds when the vessel and the gains have no surge-sway/yaw coupling,
        and always J S_z J = -S_z; :class:`~dpdesign.certify.rmax.RmaxSolver` checks both exactly
        before it uses the symmetry."""
        sign = np.array([1.0, -1.0, -1.0])
        n2, n3 = self.sensors.n_y2, self.sensors.n_y3
        sig = [np.tile(sign, self.sizes["p_w"] // 3 + 2)]
        if n2:
            sig.append(np.tile(sign[list(self.sensors.velocity)], self.wave_v.order))
        if n3:
            sig.append(np.tile(sign[list(self.sensors.acceleration)], self.wave_a.order))
        sig += [sign, sign[list(self.sensors.acceleration)]]
        return np.concatenate(sig)


def mirror_from_state_names(names) -> np.ndarray | None:
    """The port-starboard signature of :meth:`ObserverModel.mirror` from the names of the states
    (those :meth:`ObserverModel.state_names` gives: the DOF is the last part, ``x``/``u``/``udot``
    +1, ``y``/``psi``/``v``/``r`` and their derivatives -1); None for a name it does not know.
    :class:`~dpdesign.certify.rmax.RmaxSolver` uses it only after checking J A J = A exactly."""
    plus, minus = {"x", "u", "udot"}, {"y", "psi", "v", "r", "vdot", "rdot"}
    out = []
    for n in names:
        dof = str(n).rsplit("_", 1)[-1]
        if dof in plus:
            out.append(1.0)
        elif dof in minus:
            out.append(-1.0)
        else:
            return None
    return np.array(out) if out else None


@dataclass
class ObserverSystem:
    """The linear observer at psi = 0, r = 0: z' = A z + B u, estimates = C z + D u.

    u = [y1, y2, y3, tau] (``inputs``), estimates [eta^, nu^, nu^', b^] (``outputs``),
    ``A`` equals A_z of (4.90), ``S_z`` of (4.91).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    S_z: np.ndarray
    mirror: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    extra: dict = field(default_factory=dict)

    def index(self, inp: str, out: str) -> tuple[int, int]:
        try:
            return self.outputs.index(out), self.inputs.index(inp)
        except ValueError:
            raise KeyError(f"no channel {inp} -> {out}; inputs {self.inputs}, outputs {self.outputs}") from None

    def response(self, inp: str, out: str, w: np.ndarray) -> np.ndarray:
        """Complex frequency response of one channel at the frequencies ``w`` (rad/s)."""
        i, j = self.index(inp, out)
        b, c = self.B[:, [j]], self.C[[i], :]
        d = self.D[i, j]
        return np.array([complex(freqresp(self.A, b, c, np.array([[d]]), float(wk))[0, 0]) for wk in np.atleast_1d(w)])


def observer_system(model: SimplifiedModel, gains: SimplifiedGains) -> ObserverSystem:
    """Assemble the observer (4.76)-(4.80) as a state-space system (no mutation of inputs)."""
    A, B, C, Dy = model.matrices()
    sl, nx, n3, n2 = model.slices, model.n_x, model.sensors.n_y3, model.sensors.n_y2
    ny = model.n_y
    K = np.zeros((nx, ny))
    K[sl["p_w"], 0:3] = gains.K11
    K[sl["eta"], 0:3] = gains.K21
    K[sl["b"], 0:3] = gains.K31
    K[sl["nu"], 0:3] = gains.K61
    if n2:
        K[sl["v_w"], 3:3 + n2] = gains.K42
        K[sl["nu"], 3:3 + n2] = gains.K62
    r3 = slice(3 + n2, 3 + n2 + n3)
    if n3:
        K[sl["a_w"], r3] = gains.K53
    nz = model.n_z
    Az = np.zeros((nz, nz))
    Az[:nx, :nx] = A - K @ C
    Bz = np.zeros((nz, ny + 3))
    Bz[:nx, :ny] = K
    Bz[:nx, ny:] = B - K @ Dy
    if n3:
        Kf = np.zeros((nx, n3))
        Kf[sl["nu"]] = gains.Ka
        Az[:nx, nx:] = Kf
        Az[nx:, :nx] = -gains.Tf_inv @ C[r3]
        Az[nx:, nx:] = -gains.Tf_inv
        Bz[nx:, 3 + n2:ny] = gains.Tf_inv
        Bz[nx:, ny:] = -gains.Tf_inv @ Dy[r3]
    Cz = np.zeros((12, nz))
    Dz = np.zeros((12, ny + 3))
    Cz[0:3, sl["eta"]] = np.eye(3)
    Cz[3:6, sl["nu"]] = np.eye(3)
    Cz[6:9] = Az[sl["nu"]]
    Dz[6:9] = Bz[sl["nu"]]
    Cz[9:12, sl["b"]] = np.eye(3)
    return ObserverSystem(Az, Bz, Cz, Dz, model.S_z(), model.mirror(), model.state_names(), model.input_names(),
                          model.output_names())
