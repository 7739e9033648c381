"""Force allocation with one sector-constrained device, thesis 7.3, eq. (7.14)-(7.51),
the algorithm of 7.3.6, and the two-rudder selection of 7.4.2.

For every propeller-rudder pair k a *configuration* is built in which device k is the
sector-constrained rotatable device and every other propeller-rudder pair has its
rudder fixed at zero (a fixed device thrusting along x, whose domain, the whole
x-axis, is unconstrained).  Each configuration is solved analytically (7.3.6):

1. ``u* = A^+ tau_c`` (7.19);
2. if ``u*_k`` lies in D_k, done;
3. B-frame ``p = u*_k - r_o`` (7.34); in the infeasible half-plane region containing p
   the two boundaries are the sector edge a_1 and the negative x-axis a_2 (Fig. 7.4);
   the cheaper one (the side of the equicost line e_l, (7.41)-(7.44)) gives the
   minimum-norm step ``delta u_k = -W_k^-1 a_perp (a_perp^T W_k^-1 a_perp)^-1 a_perp^T p``
   (7.35) with ``W_k^-1 = Pi_k N N^T Pi_k^T`` (7.27);
4. continuity (7.45)-(7.51): ``gamma = c_2/|b|`` and ``Delta u_k = f(gamma/gamma_r)(p + delta u_k) - p``;
5. if the null space moves device k in one direction only (rank Pi_k N = 1, which
   includes dim N(A) = 1) the step is along that direction to the nearest feasible
   boundary crossing and step 4 is skipped;
6. ``u = u* + N (Pi_k N)^+ Delta u_k`` (7.36)-(7.37).

With several propeller-rudder pairs the solution with the smallest 2-norm is kept
(7.4.2).  Thrust magnitude limits are not considered here (Assumption 2 of 7.3); see
:mod:`dpdesign.allocation.limits`.

Notes on the derivation (the extracted thesis text is garbled in places):

* The negative x-axis boundary a_2 is handled as the whole x-axis line: its W-projection
  may land on the positive x-axis, which lies in the sector (theta_lo <= 0 <= theta_hi),
  so it is feasible.  When the sector edge wins (J_1 < J_2) the projection lands on
  the edge ray itself (if it landed on the opposite ray, the straight path would cross
  the x-axis first, giving J_2 <= J_1).  Hence, for rank Pi_k N = 2 and f = 1, step 3
  is the global optimum over D_k; the baseline module checks this independently.
* (7.48): ``b = p + delta u_k - c_1 e_l = (c_2 + |delta u_k|) e_delta`` is the segment
  from the equicost line through p to the boundary, so ``gamma = c_2/|b|`` is in [0, 1].
* A region whose two boundaries are collinear (sector edge on the x-axis: alpha_max = 0,
  or the outer side of an ``inward`` sector) has no equicost line; the projection onto
  the x-axis is continuous there and f = 1 is used.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import null_space

from dpdesign.allocation.actuators import ROTATABLE, SECTOR_LAYOUTS, ActuatorModel, SectorDomain, sector_domain

#: Weighting functions f: R>=0 -> [0, 1] of Fig. 7.9 (7.50)-(7.51), f(s, xp) for the backend xp
#: (:mod:`dpdesign.core.backend`).
WEIGHTINGS = {
    "sat": lambda s, xp: xp.minimum(xp.maximum(s, 0.0), 1.0),
    "tanh": lambda s, xp: xp.tanh(2.0 * xp.maximum(s, 0.0)),
    "erf": lambda s, xp: xp.erf(2.0 * xp.maximum(s, 0.0)),
}
_INF = float("inf")
_NAN = float("nan")
_NO_STEP = (_NAN, 1.0, 0.0, 0.0)         # diagnostics (gamma, f, J_opt, J_apex) of u* in D_k

#: Per-sample mode codes of :class:`ForceAllocation`.
MODE_FEASIBLE = 0        # u* already in D (step 2)
MODE_EDGE = 1            # moved to the sector edge a_1
MODE_AXIS = 2            # moved to the x-axis (negative x-axis boundary a_2)
MODE_NO_SOLUTION = 3     # no feasible point reachable in this configuration


def demand_array(tau_c) -> np.ndarray:
    """Demands as an (m, 3) float array [surge N, sway N, yaw N m]; ValueError unless finite."""
    tau = np.asarray(tau_c, dtype=float)
    if tau.ndim != 2 or tau.shape[1] != 3:
        raise ValueError(f"tau_c must have shape (m, 3) [surge N, sway N, yaw N m]; got {tau.shape}")
    if not np.all(np.isfinite(tau)):
        raise ValueError("tau_c must be finite (no NaN or inf)")
    return tau


@dataclass(frozen=True)
class AllocationSettings:
    """Settings of the force allocation (7.3.6), all in SI units except where named.

    Parameters
    ----------
    alpha_max_deg : float or None
        The feasible sector half-width (Fig. 7.4, (7.55)), deg in [0, 90); ``None`` means the
        sector inscribed in the attainable region of each rudder at its ``max_rudder_angle_deg``
        (:func:`~dpdesign.allocation.mapping.inscribed_sector_deg`).
    layout : {"inward", "symmetric"}
        ``"inward"`` (the 7.4.2 experiment) or ``"symmetric"`` (Fig. 7.4).
    r_o_N : tuple of float
        The anti-chattering offset r_o (7.56), N, (r_x >= 0, 0); default (1.5 mN, 0).
    gamma_r : float
        The width of the continuity sector, 0 < gamma_r < 1 (7.50).
    weighting : str
        One of :data:`WEIGHTINGS` (Fig. 7.9).
    rudders : tuple of str or None
        The names of the propeller-rudder pairs whose rudders may be used (one configuration
        each, 7.4.2); the others keep their rudder at zero.  ``None``: all.

    Raises
    ------
    ValueError
        A setting out of its range (the message names it).

    Examples
    --------
    >>> AllocationSettings(alpha_max_deg=30.0, layout="symmetric").gamma_r
    0.25
    >>> AllocationSettings(gamma_r=1.5)
    Traceback (most recent call last):
        ...
    ValueError: gamma_r must be in (0, 1); got 1.5
    """

    alpha_max_deg: float | None = None
    layout: str = "inward"
    r_o_N: tuple[float, float] = (1.5e-3, 0.0)
    gamma_r: float = 0.25
    weighting: str = "sat"
    rudders: tuple[str, ...] | None = None

    def __post_init__(self):
        if self.alpha_max_deg is not None and not (np.isfinite(self.alpha_max_deg) and 0 <= self.alpha_max_deg < 90):
            raise ValueError(f"alpha_max_deg must be in [0, 90); got {self.alpha_max_deg}")
        if self.layout not in SECTOR_LAYOUTS:
            raise ValueError(f"layout must be one of {SECTOR_LAYOUTS}; got {self.layout!r}")
        r = np.asarray(self.r_o_N, dtype=float)
        if r.shape != (2,) or not np.all(np.isfinite(r)) or r[0] < 0 or r[1] != 0:
            raise ValueError(f"r_o_N must be (r_x >= 0, 0) in N (7.56); got {self.r_o_N}")
        if not 0 < self.gamma_r < 1:
            raise ValueError(f"gamma_r must be in (0, 1); got {self.gamma_r}")
        if self.weighting not in WEIGHTINGS:
            raise ValueError(f"weighting must be one of {sorted(WEIGHTINGS)}; got {self.weighting!r}")


def _rot90(a: np.ndarray) -> np.ndarray:
    """a_perp: a rotated by +90 deg, so a^T a_perp = 0 (7.24)."""
    return np.array([-a[1], a[0]])


def _e(theta: float) -> np.ndarray:
    return np.array([np.cos(theta), np.sin(theta)])


@dataclass(frozen=True)
class Region:
    """One infeasible region of D_k (between the sector edge a_1 and the negative
    x-axis a_2), with its constant data: the step operators of (7.35) and the
    equicost line e_l of (7.42)-(7.44) (``None`` if a_1 and a_2 are collinear)."""

    a1: np.ndarray
    a2: np.ndarray
    s1: float            # a1_perp^T W^-1 a1_perp
    s2: float
    d1: np.ndarray       # W^-1 a1_perp / s1, so delta u = -d1 (a1_perp^T p)
    d2: np.ndarray
    e_l: np.ndarray | None


def equicost_line(a1: np.ndarray, a2: np.ndarray, W_inv: np.ndarray) -> np.ndarray:
    """Unit vector e_l of the equicost line between boundaries a_1 and a_2, (7.41)-(7.44).

    L = a1p a1p^T / (a1p^T W^-1 a1p) - a2p a2p^T / (a2p^T W^-1 a2p); the roots of
    e^T L e = 0, theta = arctan(-L12/L22 +- sqrt((L12/L22)^2 - L11/L22)) + j pi (7.44);
    the one strictly inside the cone spanned by a_1 and a_2 is returned.
    """
    a1p, a2p = _rot90(a1), _rot90(a2)
    L = np.outer(a1p, a1p) / (a1p @ W_inv @ a1p) - np.outer(a2p, a2p) / (a2p @ W_inv @ a2p)
    L11, L12, L22 = L[0, 0], L[0, 1], L[1, 1]
    cands = []
    if abs(L22) > 1e-14 * np.abs(L).max():
        disc = (L12 / L22) ** 2 - L11 / L22
        for sgn in (1.0, -1.0):
            th = np.arctan(-L12 / L22 + sgn * np.sqrt(max(disc, 0.0)))
            cands += [th, th + np.pi, th - np.pi]
    else:  # L22 = 0: x (L11 x + 2 L12 y) = 0, the lines x = 0 and L11 x + 2 L12 y = 0
        cands += [np.pi / 2, -np.pi / 2, np.arctan2(-L11, 2 * L12), np.arctan2(L11, -2 * L12)]
    cross = a1[0] * a2[1] - a1[1] * a2[0]
    for th in cands:
        e = _e(th)
        # strictly inside the cone {c1 a1 + c2 a2, c1, c2 > 0}
        c1 = (e[0] * a2[1] - e[1] * a2[0]) / cross
        c2 = (a1[0] * e[1] - a1[1] * e[0]) / cross
        if c1 > 1e-12 and c2 > 1e-12:
            return e
    raise ArithmeticError("no equicost line inside the infeasible sector (7.44)")


@dataclass(frozen=True)
class Configuration:
    """One allocation problem of 7.3 with a single sector-constrained device k
    (or none), and its constant matrices.

    cols: the full extended-thrust columns used (other rudders' y-columns removed).
    A, A_pinv: A of (7.13) restricted to ``cols`` and its pseudo-inverse (7.18).
    N: orthonormal basis of N(A) (n_c x dim N).
    k_cols: positions of device k's (x, y) within ``cols`` (Pi_k of (7.8)).
    W_inv: W_k^-1 = Pi_k N N^T Pi_k^T (7.27); rank: rank of Pi_k N.
    P: N (Pi_k N)^+ (7.32), (n_c x 2).
    v: unit direction of range(Pi_k N) when rank = 1.
    regions: (upper, lower) infeasible regions of D_k.
    """

    device: int | None
    cols: np.ndarray
    A: np.ndarray
    A_pinv: np.ndarray
    N: np.ndarray
    k_cols: tuple[int, int] | None = None
    domain: SectorDomain | None = None
    W_inv: np.ndarray | None = None
    rank: int = 0
    P: np.ndarray | None = None
    v: np.ndarray | None = None
    regions: tuple[Region, Region] | None = None

    @property
    def null_dim(self) -> int:
        return self.N.shape[1]


def _region(edge: np.ndarray, W_inv: np.ndarray, rank: int) -> Region:
    a2 = np.array([-1.0, 0.0])
    a1p, a2p = _rot90(edge), _rot90(a2)
    s1, s2 = float(a1p @ W_inv @ a1p), float(a2p @ W_inv @ a2p)
    collinear = abs(edge[1]) < 1e-15
    e_l = None
    if rank == 2 and not collinear:
        e_l = equicost_line(edge, a2, W_inv)
    d1 = W_inv @ a1p / s1 if s1 > 0 else np.zeros(2)
    d2 = W_inv @ a2p / s2 if s2 > 0 else np.zeros(2)
    return Region(a1=edge, a2=a2, s1=s1, s2=s2, d1=d1, d2=d2, e_l=e_l)


def build_configuration(model: ActuatorModel, device: int | None, domain: SectorDomain | None) -> Configuration:
    """Constant matrices of one configuration: device k sector-constrained, every other
    propeller-rudder's rudder fixed at zero (7.4.2)."""
    cols = []
    k_cols = None
    for i, c in enumerate(model.columns):
        if model.kinds[i] == ROTATABLE and i != device:
            cols.append(c[0])  # rudder at zero: x only
        else:
            if i == device:
                k_cols = (len(cols), len(cols) + 1)
            cols.extend(c)
    cols = np.array(cols)
    A = model.A[:, cols]
    A_pinv = np.linalg.pinv(A)
    N = null_space(A)
    if device is None:
        return Configuration(device=None, cols=cols, A=A, A_pinv=A_pinv, N=N)
    V = N[list(k_cols), :]                  # Pi_k N
    W_inv = V @ V.T                           # (7.27)
    sv = np.linalg.svd(V, compute_uv=False) if V.size else np.zeros(0)
    rank = int(np.sum(sv > 1e-10 * max(1.0, sv.max() if sv.size else 1.0)))
    P = N @ np.linalg.pinv(V) if V.size else np.zeros((len(cols), 2))
    v = None
    if rank == 1:
        uu, _, _ = np.linalg.svd(V)
        v = uu[:, 0]
    regions = (_region(domain.e_hi, W_inv, rank), _region(domain.e_lo, W_inv, rank))
    return Configuration(device=device, cols=cols, A=A, A_pinv=A_pinv, N=N, k_cols=k_cols, domain=domain,
                         W_inv=W_inv, rank=rank, P=P, v=v, regions=regions)


@dataclass(frozen=True)
class ForceAllocation:
    """Result of the force allocation for m demands (n extended-thrust entries, n_config
    configurations).

    Parameters
    ----------
    u : ndarray, shape (m, n)
        Normalised extended thrust (7.7).
    F_N : ndarray, shape (m, n)
        Device forces F_u u, N.
    tau : ndarray, shape (m, 3)
        A u, the generalised force allocated.
    cost : ndarray, shape (m,)
        |u|^2 (7.21).
    config : ndarray of int, shape (m,)
        The index of the configuration kept (7.4.2), -1 if none.
    device : ndarray of int, shape (m,)
        The thruster index of its sector device (-1: none).
    mode : ndarray of int, shape (m,)
        A ``MODE_*`` code.
    gamma : ndarray, shape (m,)
        gamma of (7.49) (NaN where not computed).
    f : ndarray, shape (m,)
        f(gamma / gamma_r).
    J_opt, J_apex : ndarray, shape (m,)
        The extra cost |sigma|^2 of the optimal step (7.35) and of moving device k to the B-frame
        origin; the continuity bound is cost - |u*|^2 <= f J_opt + (1 - f) J_apex.
    cost_star : ndarray, shape (m,)
        |u*|^2, the cost of the unconstrained optimum.
    cost_per_config : ndarray, shape (m, n_config)
        |u|^2 of every configuration (inf: no solution).
    f_per_config : ndarray, shape (m, n_config)
        f(gamma / gamma_r) of every configuration (1: the optimal step).

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import numpy as np
    >>> from dpdesign.allocation import allocate
    >>> fa = allocate(vessel, np.array([[1.0, 0.0, 0.0]])).force
    >>> fa.u.shape, bool(np.allclose(fa.tau, [[1.0, 0.0, 0.0]]))
    ((1, 5), True)
    """

    u: np.ndarray
    F_N: np.ndarray
    tau: np.ndarray
    cost: np.ndarray
    config: np.ndarray
    device: np.ndarray
    mode: np.ndarray
    gamma: np.ndarray
    f: np.ndarray
    J_opt: np.ndarray
    J_apex: np.ndarray
    cost_star: np.ndarray
    cost_per_config: np.ndarray = field(repr=False)
    f_per_config: np.ndarray = field(repr=False)

    @property
    def ok(self) -> np.ndarray:
        return self.mode != MODE_NO_SOLUTION


#: Relative tolerance of the two-rudder selection (7.4.2).  Costs equal to rounding are a
#: tie, resolved in favour of the first configuration (spec order).  Ties are common: on
#: Cybership II both rudders' lateral columns are [0, 1, l_x] (7.11), so the two
#: configurations have the same u* and, when both are feasible, the same cost; without a
#: tolerance the choice would follow rounding noise, which differs between batch sizes
#: (BLAS kernels).  The allocation is now written elementwise (no BLAS), the same on floats and
#: arrays; the tolerance keeps the choice robust to any such reordering.
SELECT_RTOL = 1e-12


def select_configuration(costs: np.ndarray) -> np.ndarray:
    """Index of the kept configuration per row of ``costs`` (m x n_config, |u|^2, inf = no
    solution), 7.4.2: the smallest cost, the first one among costs within
    :data:`SELECT_RTOL` of it (0 where no configuration has a solution)."""
    cmin = np.min(costs, axis=1, keepdims=True)
    return np.argmax(costs <= cmin * (1.0 + SELECT_RTOL), axis=1)


def active_rudders(model: ActuatorModel, settings: AllocationSettings) -> tuple[int, ...]:
    """Thruster indices of the propeller-rudder pairs that get a configuration (7.4.2)."""
    if settings.rudders is None:
        return model.sector_devices
    names = {model.thrusters[k].name: k for k in model.sector_devices}
    unknown = [r for r in settings.rudders if r not in names]
    if unknown:
        raise ValueError(f"rudders must name propeller-rudder pairs {sorted(names)}; got {unknown}")
    return tuple(k for k in model.sector_devices if model.thrusters[k].name in settings.rudders)


def _sumsq(xs):
    """sum of x^2 over the components, left to right."""
    cost = 0.0
    for x in xs:
        cost = cost + x * x
    return cost


def _flat(res: tuple, diag: bool) -> tuple:
    """(u, mode, cost, dg) of :meth:`SectorAllocator._outside` as one flat tuple (for ``xp.branch``)."""
    return (*res[0], res[1], res[2]) + (res[3] if diag else ())


def _t(a) -> tuple:
    """Nested tuples of Python floats from an array."""
    return tuple(_t(x) for x in a) if np.ndim(a) > 1 else tuple(float(x) for x in np.ravel(a))


class ConfigConstants:
    """The constants of one :class:`Configuration` as Python floats, for the formulas of
    :meth:`SectorAllocator._steps` on either backend (a float times a (B,) array is one numpy
    call; a float times a float no numpy call at all): A^+ of (7.18) by rows, N (Pi_k N)^+ of
    (7.32), the sector edges, the step operators of (7.35), the equicost line e_l of
    (7.42)-(7.44), the rank-1 crossings of (7.31); ``pos[j]``: the position of extended-thrust
    column j in this configuration's u (-1: not used, its rudder is at zero)."""

    __slots__ = ("Ap", "P", "W", "cands", "device", "fmap", "k", "pos", "rank", "regions", "v")

    def __init__(self, cfg: Configuration, model: ActuatorModel):
        self.device = -1 if cfg.device is None else int(cfg.device)
        self.Ap = _t(cfg.A_pinv)                                 # (7.18), rows (a0, a1, a2)
        where = {int(c): j for j, c in enumerate(cfg.cols)}
        self.pos = tuple(where.get(j, -1) for j in range(model.n))
        fu = model.F_u_diag               # per thruster (x position, F_kmax, y position or -1, F_kmax), (7.13)
        self.fmap = tuple((where[c[0]], float(fu[c[0]]), where.get(c[1], -1) if len(c) > 1 else -1,
                           float(fu[c[1]]) if len(c) > 1 and c[1] in where else 0.0) for c in model.columns)
        self.rank = 0
        self.P = ()
        if cfg.device is None:
            return
        dom = cfg.domain
        self.rank = cfg.rank
        self.P = _t(cfg.P)                                       # N (Pi_k N)^+ (7.32), rows (p0, p1)
        elo, ehi, ss = _t(dom.e_lo), _t(dom.e_hi), _t(dom.e_lo + dom.e_hi)
        r0x, r0y = _t(dom.r_o)
        self.k = (cfg.k_cols[0], cfg.k_cols[1], r0x, r0y, elo[0], elo[1], ehi[0], ehi[1], ss[0], ss[1])
        self.regions = []
        for reg in cfg.regions:                                  # (upper, lower)
            a1p = (-float(reg.a1[1]), float(reg.a1[0]))          # a_perp (7.24)
            a2p = (-float(reg.a2[1]), float(reg.a2[0]))
            md1, md2 = _t(-reg.d1), _t(-reg.d2)
            el = None if reg.e_l is None else _t(reg.e_l)
            self.regions.append((a1p[0], a1p[1], a2p[0], a2p[1], float(reg.s1), float(reg.s2),
                                 md1[0], md1[1], md2[0], md2[1], el))
        self.regions = tuple(self.regions)
        self.W = None
        if cfg.rank == 2:
            Wk = np.linalg.inv(cfg.W_inv)
            self.W = (float(Wk[0, 0]), float(Wk[0, 1]), float(Wk[1, 1]))
        self.v = None if cfg.v is None else _t(cfg.v)
        # rank 1 (step 5): crossings of the x-axis line and of the two edge rays (7.31)
        cands = []
        if self.v is not None:
            for a, need_ray, code in (((1.0, 0.0), False, MODE_AXIS), (ehi, True, MODE_EDGE), (elo, True, MODE_EDGE)):
                ap = (-a[1], a[0])
                den = float(np.array(ap) @ np.array(self.v))
                if abs(den) < 1e-14:
                    continue
                cands.append((ap[0], ap[1], den, a[0], a[1], need_ray, code))
        self.cands = tuple(cands)

    def forces(self, u: list) -> list:
        """Per thruster (Fx, Fy) N of this configuration's u, F = F_u u (7.13) (0 for a rudder held at zero)."""
        return [(u[ix] * fx, u[iy] * fy if iy >= 0 else 0.0) for ix, fx, iy, fy in self.fmap]


class SectorAllocator:
    """The analytic force allocation of 7.3.6 for a vessel's actuator model (the force step of
    :class:`~dpdesign.allocation.allocator.ThrustAllocator`).

    Parameters
    ----------
    model : ActuatorModel
        From :func:`~dpdesign.allocation.actuators.actuator_model`.
    settings : AllocationSettings
        Layout, offset, continuity sector and weighting.
    alpha_max_rad : dict of int to float
        Per thruster index, the sector half-width actually used, rad.

    Examples
    --------
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> vessel = load_vessel("specs/vessels/cybership2.yaml")   # two propeller-rudder pairs, a bow tunnel
    >>> import math, numpy as np
    >>> from dpdesign.allocation.actuators import actuator_model
    >>> sa = SectorAllocator(actuator_model(vessel), AllocationSettings(), {0: math.radians(30), 1: math.radians(30)})
    >>> sa.allocate(np.array([[1.0, 0.0, 0.0]])).tau
    array([[1., 0., 0.]])
    """

    def __init__(self, model: ActuatorModel, settings: AllocationSettings, alpha_max_rad: dict[int, float]):
        self.model = model
        self.settings = settings
        self.alpha_max_rad = dict(alpha_max_rad)
        devs = active_rudders(model, settings)
        if devs:
            self.configs = tuple(
                build_configuration(model, k, sector_domain(model, k, self.alpha_max_rad[k], settings.layout,
                                                            settings.r_o_N))
                for k in devs)
        else:
            self.configs = (build_configuration(model, None, None),)
        self.consts = tuple(ConfigConstants(c, model) for c in self.configs)
        self._devices = [c.device for c in self.consts]
        self._weighting = WEIGHTINGS[settings.weighting]
        self._gamma_r = float(settings.gamma_r)
        self.A_rows = _t(model.A)
        self.F_u = _t(model.F_u_diag)

    # -- one configuration -------------------------------------------------------------
    def _steps(self, c: ConfigConstants, us: list, xp, diag: bool = False):
        """Steps 2-6 of 7.3.6 for one configuration, run by run: ``us`` are the components of
        u* over ``c.cols`` (floats, or (B,) arrays, backend ``xp``).  Returns (u components,
        mode, |u|^2 (inf: no solution), diagnostics) with diagnostics (gamma, f, J_opt, J_apex,
        |u*|^2) of :class:`ForceAllocation` if ``diag`` (else None).

        The sector test of step 2 decides whether steps 3-5 run (``xp.any``); where it holds for
        every run (always, with floats) they run directly, else as a lazy selection
        (``xp.branch``); the region of step 3 (upper or lower half-plane) likewise; the rest are
        elementwise formulas and ``where`` selections, the same operations for both backends.
        """
        if c.device < 0:
            cost = _sumsq(us)
            return us, MODE_FEASIBLE, cost, (_NO_STEP + (cost,) if diag else None)
        kx, ky, r0x, r0y, elo0, elo1, ehi0, ehi1, ss0, ss1 = c.k
        px = us[kx] - r0x                                                 # B-frame (7.34)
        py = us[ky] - r0y
        bad = xp.not_(((elo0 * py - elo1 * px >= 0) & (px * ehi1 - py * ehi0 >= 0) & (px * ss0 + py * ss1 >= 0))
                      | ((py == 0) & (px <= 0)))                         # step 2: outside D_k
        if not xp.any(bad):
            cost = _sumsq(us)
            return us, MODE_FEASIBLE, cost, (_NO_STEP + (cost,) if diag else None)
        if xp.all(bad):
            u, mode, cost, dg = self._outside(c, us, px, py, xp, diag)
            return u, mode, cost, (dg + (_sumsq(us),) if diag else None)
        n = len(us)
        cost = _sumsq(us)
        out = xp.branch(bad, lambda: _flat(self._outside(c, us, px, py, xp, diag), diag),
                        lambda: (*us, MODE_FEASIBLE, cost) + (_NO_STEP if diag else ()))
        return list(out[:n]), out[n], out[n + 1], (out[n + 2:] + (cost,) if diag else None)

    def _outside(self, c: ConfigConstants, us: list, px, py, xp, diag: bool):
        """Steps 3-6 of 7.3.6 for u* outside D_k: (u, mode, |u|^2, (gamma, f, J_opt, J_apex) or None)."""
        where = xp.where
        rank = c.rank
        found = True
        gamma, fval = _NAN, 1.0
        if rank == 1:                                                     # step 5
            v0, v1 = c.v
            abs_ = xp.abs
            best, s_axis = _INF, None
            for ap0, ap1, den, a0, a1, need_ray, _code in c.cands:
                sv = -(px * ap0 + py * ap1) / den                         # crossing of line(a), (7.31)
                asv = abs_(sv)
                better = asv < abs_(best)
                if need_ray:
                    better = better & ((px + sv * v0) * a0 + (py + sv * v1) * a1 >= -1e-12 * (1 + asv))
                else:
                    s_axis = sv
                best = where(better, sv, best)
            found = best != _INF
            # the x-axis line's crossing, if any, comes first; a later crossing replaces it only
            # when strictly nearer, hence with another value: best == s_axis iff the axis was kept
            mode = MODE_EDGE if s_axis is None else where(best == s_axis, MODE_AXIS, MODE_EDGE)
            du0, du1 = best * v0, best * v1
        elif rank == 2:
            up, lo = c.regions
            upper = py > 0
            if xp.all(upper):
                du0, du1, mode, gamma, fval, J_opt = self._region_step(up, px, py, xp)
            elif not xp.any(upper):
                du0, du1, mode, gamma, fval, J_opt = self._region_step(lo, px, py, xp)
            else:
                du0, du1, mode, gamma, fval, J_opt = xp.branch(
                    upper, lambda: self._region_step(up, px, py, xp), lambda: self._region_step(lo, px, py, xp))
        else:
            mode, du0, du1, found = MODE_NO_SOLUTION, 0.0, 0.0, False
        dg = None
        if diag:
            if rank == 2:
                w00, w01, w11 = c.W                                       # W_k = (W_k^-1)^-1 (7.26)
                dg = (gamma, fval, J_opt, w00 * px * px + 2.0 * w01 * px * py + w11 * py * py)
            else:                                                         # |N (Pi_k N)^+ du|^2
                J = where(found, _sumsq([du0 * p0 + du1 * p1 for p0, p1 in c.P]), _INF)
                dg = (gamma, fval, J, J)
        if found is True or xp.all(found):
            u = [uj + (du0 * p0 + du1 * p1) for uj, (p0, p1) in zip(us, c.P)]   # (7.36)-(7.37)
            return u, mode, _sumsq(u), dg
        if not xp.any(found):
            return us, MODE_NO_SOLUTION, _INF, dg
        n = len(us)
        out = xp.branch(found, lambda: self._moved(us, c.P, du0, du1, mode), lambda: (*us, MODE_NO_SOLUTION, _INF))
        return list(out[:n]), out[n], out[n + 1], dg

    @staticmethod
    def _moved(us, P, du0, du1, mode):
        u = [uj + (du0 * p0 + du1 * p1) for uj, (p0, p1) in zip(us, P)]   # (7.36)-(7.37)
        return (*u, mode, _sumsq(u))

    def _region_step(self, reg: tuple, px, py, xp):
        """Steps 3-4 of 7.3.6 in one infeasible region: the cheaper boundary (7.41), its step
        (7.35) and the continuity restoration (7.45)-(7.51): (du0, du1, mode, gamma, f, J_opt)."""
        where, hypot = xp.where, xp.hypot
        a10, a11, a20, a21, s1, s2, m10, m11, m20, m21, el = reg
        g1 = px * a10 + py * a11                                          # a1_perp^T p
        g2 = px * a20 + py * a21
        J1, J2 = g1 * g1 / s1, g2 * g2 / s2                               # (7.41)
        pick1 = J1 < J2
        mode = where(pick1, MODE_EDGE, MODE_AXIS)
        du0 = where(pick1, m10 * g1, m20 * g2)                            # (7.35)
        du1 = where(pick1, m11 * g1, m21 * g2)
        if el is None:
            return du0, du1, mode, _NAN, 1.0, xp.minimum(J1, J2)
        el0, el1 = el                                                     # (7.45)-(7.49)
        ndu = hypot(du0, du1)
        small = ndu <= 1e-14 * (1.0 + hypot(px, py))
        n_ = where(small, 1.0, ndu)
        ed0, ed1 = du0 / n_, du1 / n_
        det = el0 * ed1 - el1 * ed0
        sing = small | (xp.abs(det) < 1e-12)
        dets = where(sing, 1.0, det)
        c1 = (px * ed1 - py * ed0) / dets
        c2 = (el0 * py - el1 * px) / dets
        nb = hypot(px + du0 - c1 * el0, py + du1 - c1 * el1)
        g = where(sing | (nb <= 0), 1.0, xp.maximum(c2, 0.0) / where(nb > 0, nb, 1.0))   # gamma (7.49)
        fv = self._weighting(g / self._gamma_r, xp)                                         # (7.50)-(7.51)
        return fv * (px + du0) - px, fv * (py + du1) - py, mode, g, fv, xp.minimum(J1, J2)

    # -- all configurations (7.4.2) ---------------------------------------------------
    def _select(self, X, Y, N, xp, diag: bool = False):
        """Every configuration's :meth:`_steps` for the demand (X, Y, N) and the kept one (7.4.2):
        (results, sel, none): the cheapest, the first one among costs within :data:`SELECT_RTOL`
        of it (:func:`select_configuration`); ``none`` where no configuration has a solution."""
        steps = self._steps
        sols = [steps(c, [a0 * X + a1 * Y + a2 * N for a0, a1, a2 in c.Ap], xp, diag) for c in self.consts]   # (7.19)
        if len(sols) == 1:
            return sols, 0, sols[0][2] == _INF
        where = xp.where
        lim = sols[0][2]
        for s in sols[1:]:
            lim = xp.minimum(lim, s[2])
        lim = lim * (1.0 + SELECT_RTOL)
        sel = len(sols) - 1
        for j in range(len(sols) - 2, -1, -1):
            sel = where(sols[j][2] <= lim, j, sel)
        return sols, sel, lim == _INF

    def solve(self, X, Y, N, xp, diag: bool = False, layout: str = "u"):
        """Force allocation (7.3.6, 7.4.2) of the demand components (X, Y, N) (floats, or (B,)
        arrays, backend ``xp``): (config, u, mode, device[, per-configuration results]) with u
        the n components of the extended thrust (7.7) (``layout="forces"``: instead the device
        forces F = F_u u (7.13), per thruster (Fx, Fy) N); config -1 (mode MODE_NO_SOLUTION)
        where no configuration has a solution (:meth:`_select`).  u (or F) is assembled for the
        kept configuration only (``xp.pick``)."""
        sols, sel, none = self._select(X, Y, N, xp, diag)
        consts = self.consts
        if layout == "u":
            u = xp.pick(sel, len(sols), lambda j: [sols[j][0][p] if p >= 0 else 0.0 for p in consts[j].pos])
        else:
            u = xp.pick(sel, len(sols), lambda j: consts[j].forces(sols[j][0]))
        where = xp.where
        if not xp.any(none):
            out = (sel, u, xp.choose(sel, [s[1] for s in sols]), xp.choose(sel, self._devices))
        else:
            out = (where(none, -1, sel), u, where(none, MODE_NO_SOLUTION, xp.choose(sel, [s[1] for s in sols])),
                   where(none, -1, xp.choose(sel, self._devices)))
        return out + ((sel, sols),) if diag else out

    def forces(self, X, Y, N, xp):
        """(found, device forces): :meth:`solve`'s ``config >= 0`` and forces (``layout="forces"``)."""
        sols, sel, none = self._select(X, Y, N, xp)
        consts = self.consts
        return xp.not_(none), xp.pick(sel, len(sols), lambda j: consts[j].forces(sols[j][0]))

    def allocate(self, tau_c: np.ndarray) -> ForceAllocation:
        """Allocate demands ``tau_c`` (m x 3: surge N, sway N, yaw N m) to extended thrust."""
        from dpdesign.core.backend import ARRAYS as xp
        tau = demand_array(tau_c)
        m, n = tau.shape[0], self.model.n
        with np.errstate(all="ignore"):
            config, u, mode, device, (sel, sols) = self.solve(*np.ascontiguousarray(tau.T), xp, diag=True)
        full = lambda a, dt=float: np.array(np.broadcast_to(a, (m,)), dtype=dt)
        u = np.column_stack([full(x) for x in u]) if n else np.zeros((m, 0))
        costs = np.column_stack([full(s[2]) for s in sols])
        dg = {k: full(xp.choose(sel, [s[3][i] for s in sols]))
              for i, k in enumerate(("gamma", "f", "J_opt", "J_apex", "cost_star"))}
        F = u * self.model.F_u_diag[None, :]
        return ForceAllocation(u=u, F_N=F, tau=u @ self.model.A.T, cost=np.einsum("ij,ij->i", u, u),
                               config=full(config, int), device=full(device, int), mode=full(mode, np.int8),
                               cost_per_config=costs,
                               f_per_config=np.column_stack([full(s[3][1]) for s in sols]), **dg)

    # -- continuity bound -----------------------------------------------------------
    def lipschitz_bound(self, n_dir: int = 7200) -> float:
        """An upper bound on |delta u| / |delta tau_c| of the 7.3.6 mapping within one
        configuration (normalised u per N or N m of tau_c).

        For one configuration ``u = u* + P (g(p) - p)`` with ``u* = A^+ tau``,
        ``p = Pi_k u* - r_o`` and g the map p -> u_k^b of steps 2-5.  g is continuous and
        positively homogeneous of degree one, so its Jacobian depends on the direction of
        p only; its largest norm G is evaluated on ``n_dir`` directions by central
        differences, and the bound is ``||(I - P Pi_k) A^+|| + ||P|| G ||Pi_k A^+||``.
        The largest bound over the configurations is returned; switching between
        configurations (7.4.2) is not covered by it.
        """
        bound = 0.0
        for cfg in self.configs:
            if cfg.device is None:
                bound = max(bound, float(np.linalg.norm(cfg.A_pinv, 2)))
                continue
            Pi = np.zeros((2, len(cfg.cols)))
            Pi[0, cfg.k_cols[0]] = Pi[1, cfg.k_cols[1]] = 1.0
            th = np.linspace(-np.pi, np.pi, n_dir, endpoint=False)
            dirs = np.stack([np.cos(th), np.sin(th)], axis=1)
            h = 1e-7
            cols = [(self._g(cfg, dirs + h * e) - self._g(cfg, dirs - h * e)) / (2 * h) for e in np.eye(2)]
            G = float(np.max(np.linalg.norm(np.stack(cols, axis=2), ord=2, axis=(1, 2))))
            term0 = np.linalg.norm((np.eye(len(cfg.cols)) - cfg.P @ Pi) @ cfg.A_pinv, 2)
            bound = max(bound, float(term0 + np.linalg.norm(cfg.P, 2) * G * np.linalg.norm(Pi @ cfg.A_pinv, 2)))
        return bound

    def _g(self, cfg: Configuration, p: np.ndarray) -> np.ndarray:
        """u_k^b = Pi_k u - r_o as a function of the B-frame p = Pi_k u* - r_o (steps 2-5)."""
        from dpdesign.core.backend import ARRAYS
        c = next(k for k, g in zip(self.consts, self.configs) if g is cfg)
        kx, ky = cfg.k_cols
        us = [np.zeros(p.shape[0]) for _ in cfg.cols]
        us[kx] = p[:, 0] + cfg.domain.r_o[0]
        us[ky] = p[:, 1] + cfg.domain.r_o[1]
        with np.errstate(all="ignore"):
            u = self._steps(c, us, ARRAYS)[0]
        return np.column_stack([np.broadcast_to(u[kx], p.shape[:1]), np.broadcast_to(u[ky], p.shape[:1])]) \
            - cfg.domain.r_o[None, :]
