"""Per-step constrained thrust allocation of thrust-level devices (azimuths, tunnels, plain
propellers): the optimisation (7.7) over extended thrust u in D = D_1 x ... x D_p (7.8)-(7.11),
with the force demand met through a weighted slack instead of the equality (7.12)-(7.13).

Problem of one control step (f: delivered forces, N; v = f / scale: normalised extended thrust)::

    min_v  sum_k w_k |v_k|^2 + s' Q s,   s = tau_c / S - B_n v   (force error, normalised),
    s.t.   v_k in the polygonal piece of D_k chosen for this step (domains module).

``S = (F0, F0, F0 L0)`` with F0 the sum of the device thrust scales and L0 the largest lever arm;
``B_n`` the normalised (7.11) matrix.  Weights: ``w_k = 1`` (``normalised``: 1 / cap_k^2 on the
force) or ``P_k(cap_k) / max_j P_j(cap_j)`` (``power``: the quadratic proxy of P ~ T^1.5 matched at
full thrust).  ``Q = diag(q_xy, q_xy, q_yaw)`` with the defaults ``q_xy = 1e5``, ``q_yaw = 1e8``: the
slack costs 1e5 times the full power of all devices at 100 % of F0, and a yaw error costs 1000 times
a surge/sway error of the same normalised size, so when the demand cannot be met, yaw is met first
and the surge/sway error absorbs the shortfall (the thesis's limit strategy keeps yaw first).  When
it can be met, the residual slack is of order w / q (about 1e-5 of the demand): status MET below
``met_tol`` (1e-4 of F0, resp. F0 L0).

Non-convex domains (forbidden sectors, astern mode, pod ranges over 180 deg, efficiency levels) are
unions of convex pieces; the pieces that intersect each device's rate window are enumerated over the
devices (the previous step's choice first), up to ``max_combinations`` (beyond: coordinate descent
from the previous choice, flagged ``truncated``), and the cheapest is kept.

Set-points: thrust T before losses = |f| / factor(direction) (signed: astern or towards port
negative), pod angle = direction of f (astern: minus 180 deg).  A device planned at zero thrust
turns within its rate window towards the descent direction of the cost (the direction in which it
would help) while the demand is not met, else towards the direction of its force in the
unconstrained optimum ``-H^-1 g``; while the demand is not met, a pod at low thrust
(<= ``turn_thrust_fraction`` of its cap) pushing more than ``turn_angle_deg`` away from that
direction stops and turns round too, the
allowed way round its pod range (the QP alone only makes local moves inside the rate window, so
such a pod could stay pointing the wrong way: ``ThrustLevelAllocator._turn_pods``).
"""

from __future__ import annotations

import bisect
import enum
import itertools
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from dpdesign.allocation.dense_qp import (
    QPSolution,
    daqp_available,
    daqp_raw_batch,
    guess_test_batch,
    kkt_point,
    kkt_verified,
    kkt_verified_batch,
    solve_qp,
    solve_qp_daqp,
    tolerances,
)
from dpdesign.allocation.domains import (
    DeviceDomain,
    DomainSettings,
    Piece,
    device_domain,
    fixed_interval,
    piece_code,
    rotatable_pieces,
)
from dpdesign.core.errors import InputError, NumericalError
from dpdesign.modelling.vessel import Thruster, Vessel


class AllocationStatus(enum.Enum):
    """MET: the force error is below ``met_tol``; SATURATED: the slack is used (demand beyond the
    domains); FALLBACK: the active-set method did not converge and the interior-point fallback
    (cvxpy/Clarabel) gave the verified solution (see ``saturated`` for its slack)."""

    MET = "met"
    SATURATED = "saturated"
    FALLBACK = "fallback"


class QPSolver(enum.Enum):
    """Per-member QP solver: AUTO = DAQP when installed, else the numpy active-set method;
    NUMPY = always the numpy method (:func:`~dpdesign.allocation.dense_qp.solve_qp`)."""

    AUTO = "auto"
    DAQP = "daqp"
    NUMPY = "numpy"


class Weighting(enum.Enum):
    NORMALISED = "normalised"
    POWER = "power"


@dataclass(frozen=True)
class ThrustLevelSettings:
    """Weights and tolerances of the per-step QP (module docstring)."""

    domain: DomainSettings = DomainSettings()
    weighting: Weighting = Weighting.NORMALISED
    q_xy: float = 1e5
    q_yaw: float = 1e8
    met_tol: float = 1e-4
    max_combinations: int = 64
    tol: float = 1e-9
    max_iter: int = 200
    zero_thrust_tol: float = 1e-7
    solver: QPSolver = QPSolver.AUTO
    batch_rounds: int = 0
    turn_thrust_fraction: float = 0.1
    turn_angle_deg: float = 90.0


@dataclass(frozen=True)
class WarmStart:
    """The previous step's active rows (B, k) (-1 padded) and piece codes (B, p) (-1: none)."""

    active: np.ndarray
    pieces: np.ndarray


@dataclass(frozen=True)
class Diagnostics:
    """Per member: iterations (KKT solves), combinations of pieces tried, nonconvex (more than one
    combination), truncated (coordinate descent instead of full enumeration), lower_relaxed (the
    thrust-rate lower bound was dropped for a device to keep its domain non-empty), batched (proved
    optimal by the vectorised guess test), cost (QP objective incl. slack, normalised), stopped (a
    pod at low thrust pointing the wrong way stopped to turn round: the forces are not the QP's)."""

    iterations: np.ndarray
    combinations: np.ndarray
    nonconvex: np.ndarray
    truncated: np.ndarray
    lower_relaxed: np.ndarray
    batched: np.ndarray
    cost: np.ndarray
    stopped: np.ndarray | None = None   # (B,) a pod stopped to turn round (forces differ from the QP's)


@dataclass(frozen=True)
class ThrustLevelResult:
    """Set-points of B members (B = 1 for :meth:`ThrustLevelAllocator.step`).

    T_N (B, p): thrust before losses, N (signed: azimuth astern / fixed device towards its negative
    side negative); alpha_deg (B, p): pod angle, deg in [-180, 180) (fixed devices: their direction);
    force_N (B, p, 2): delivered force (F_x, F_y) per device, N; tau_achieved (B, 3) = sum of the
    forces and moments (7.11), [N, N, N m]; slack (B, 3) = tau_c - tau_achieved; status (B,) of
    :class:`AllocationStatus`; saturated (B,) slack above met_tol; names: the devices."""

    T_N: np.ndarray
    alpha_deg: np.ndarray
    force_N: np.ndarray
    tau_achieved: np.ndarray
    slack: np.ndarray
    status: tuple[AllocationStatus, ...]
    saturated: np.ndarray
    names: tuple[str, ...]
    diagnostics: Diagnostics = field(repr=False)
    warm: WarmStart = field(repr=False)


@dataclass(frozen=True)
class QPData:
    """One step's QP ``min 1/2 v'Hv + g'v s.t. G v <= h`` (normalised) and a feasible point x0."""

    H: np.ndarray
    g: np.ndarray
    G: np.ndarray
    h: np.ndarray
    x0: np.ndarray


@dataclass(frozen=True)
class _Layout:
    var: tuple[int, ...]       # devices with variables
    offs: tuple[int, ...]      # column offset of each
    n: int
    Bn: np.ndarray             # (3, n)
    H: np.ndarray
    Hinv: np.ndarray
    Q: np.ndarray              # (3,)


@dataclass(frozen=True)
class _BatchPlan:
    """Constant parts of the batched rows of one layout and step (ThrustLevelAllocator._batch_plan)."""

    m: int                     # rows
    G0: np.ndarray             # (1, m n) the constant entries (fixed devices' +-1), flattened
    inv_sc: np.ndarray         # (m,) 1 / scale of the row's device
    rot: np.ndarray            # rotatable devices (thruster indices) and their positions in lay.var
    rot_pos: np.ndarray
    fix: np.ndarray            # fixed devices and their positions in lay.var
    fix_pos: np.ndarray
    cap: np.ndarray            # (nrot,) per rotatable device
    rdt: np.ndarray
    astern: np.ndarray
    any_astern: bool
    half_w: np.ndarray
    arc_key: np.ndarray        # (arcs,) the rotatable devices' forward arcs, start + 360 q (q: device), sorted
    arc_first: np.ndarray      # (nrot,) each device's first and last arc in them
    arc_last: np.ndarray
    arc_off: np.ndarray        # (nrot,) 360 q
    arc_start: np.ndarray      # (arcs,) start, width, full circle, factors, piece code of each
    arc_width: np.ndarray
    arc_full: np.ndarray
    arc_fmin: np.ndarray
    arc_fmax: np.ndarray
    arc_code: np.ndarray
    rot_rows: np.ndarray       # (R,) the G rows of the rotatable devices' templates
    row_dev: np.ndarray        # (R,) their device (index into rot)
    phix: np.ndarray           # (R,) template normals
    phiy: np.ndarray
    hfac: np.ndarray           # (R,) template factors of the radius
    lower: np.ndarray          # (nrot,) index into the R rows of each device's lower-bound row
    lower_rows: np.ndarray
    rate_limited: np.ndarray   # the rotatable devices (index into rot) with a finite thrust rate
    flat: np.ndarray           # (2R,) flat positions in G (m n) of the x then y entries
    f_cap: np.ndarray          # (nfix,) per fixed device
    f_rev: np.ndarray
    f_rdt: np.ndarray
    f_etaf: np.ndarray
    f_etar: np.ndarray
    f_hi: np.ndarray           # their upper / lower rows
    f_lo: np.ndarray


@dataclass(slots=True)
class _MemberSolution:
    v: np.ndarray
    codes: tuple[int, ...]     # piece code per var device
    modes: tuple[int, ...]
    active: np.ndarray
    iterations: int
    combinations: int
    truncated: bool
    relaxed: bool
    fallback: bool
    cost: float
    v_free: np.ndarray | None = None   # the unconstrained optimum -H^-1 g (normalised), for turning pods


_ZERO2 = np.zeros(2)
_ZERO2.flags.writeable = False
_FIXED_ROWS = np.array([[1.0], [-1.0]])
_FIXED_ROWS.flags.writeable = False


_F64 = np.dtype(np.float64)


def _float_list(x, n: int) -> list[float]:
    """x (n values) as a list of Python floats (an (n,) float64 array directly)."""
    if type(x) is np.ndarray and x.dtype is _F64 and x.shape == (n,):
        return x.tolist()
    return np.asarray(x, dtype=float).reshape(n).tolist()


_ANY = np.logical_or.reduce
_ALL = np.logical_and.reduce
_STATUS = (AllocationStatus.MET, AllocationStatus.SATURATED, AllocationStatus.FALLBACK)


def _wrap180(a):
    return (np.asarray(a, dtype=float) + 180.0) % 360.0 - 180.0


class ThrustLevelAllocator:
    """Constrained per-step allocation for the thrust-level devices of a vessel (module docstring).

    >>> alloc = ThrustLevelAllocator(vessel)                                      # doctest: +SKIP
    >>> r = alloc.step(tau_c, T_prev, alpha_prev_deg, dt)                         # one member
    >>> rb = alloc.step_batch(tau_c_B3, T_prev_Bp, alpha_prev_Bp, dt, warm=rb)    # B members
    """

    def __init__(self, vessel: Vessel | tuple[Thruster, ...], settings: ThrustLevelSettings = ThrustLevelSettings()):
        thrusters = tuple(vessel.thrusters if isinstance(vessel, Vessel) else vessel)
        bad = [t.name for t in thrusters if not t.thrust_level]
        if bad or not thrusters:
            raise InputError(None, "thrusters", "thrust-level devices only (azimuth, propeller, tunnel in thrust)",
                             ", ".join(bad) or "none")
        self.settings = settings
        self.thrusters = thrusters
        self.domains: tuple[DeviceDomain, ...] = tuple(device_domain(t, settings.domain) for t in thrusters)
        self.names = tuple(t.name for t in thrusters)
        self.p = len(thrusters)
        pos = self._pos = np.array([d.position_m for d in self.domains])
        self.F0 = float(sum(d.scale_N for d in self.domains))
        self.L0 = float(max(np.abs(pos).max(), 1.0))
        self.S = np.array([self.F0, self.F0, self.F0 * self.L0])
        self._S_list = self.S.tolist()
        if settings.weighting is Weighting.POWER:
            pw = np.array([float(t.power_kW(d.cap_N)) for t, d in zip(thrusters, self.domains)])
            pw = np.where(np.isfinite(pw) & (pw > 0), pw, np.nan)
            w = pw / np.nanmax(pw) if np.isfinite(pw).any() else np.ones(self.p)
            self.w = np.where(np.isfinite(w), w, 1.0)
        else:
            self.w = np.ones(self.p)
        self._layouts: dict[tuple[bool, ...], _Layout] = {}
        self._templates: dict = {}
        self._plans: dict = {}
        self._vcols: dict = {}
        self._lay_rot: dict = {}
        self._buffers: dict = {}
        self._last_arc = [0] * self.p
        self._last_fixed: list = [None] * self.p
        self._rot_idx = [i for i, d in enumerate(self.domains) if d.rotatable]
        self._tables = []
        for t in thrusters:
            if t.angle_efficiency is None:
                self._tables.append((None, None, float(t.efficiency)))
            else:
                a = np.asarray(t.angle_efficiency.angles_deg, dtype=float)
                v = np.asarray(t.angle_efficiency.values, dtype=float)
                self._tables.append((np.r_[a[-1] - 360.0, a, a[0] + 360.0], np.r_[v[-1], v, v[0]], float(t.efficiency)))
        self._tables_py = [(None, None, e) if x is None else (x.tolist(), f.tolist(), e) for x, f, e in self._tables]
        # the scalar path's per-device constants as Python floats (_finish_one, _tau_list):
        # rotatable, scale, zero-thrust force, cos / sin of a fixed device's direction, efficiency
        # forward / reverse (floored), low-thrust force of a turning pod, lever arms
        self._dev_py = []
        for d in self.domains:
            r = math.radians(d.direction_deg)
            self._dev_py.append((d.rotatable, d.scale_N, settings.zero_thrust_tol * d.scale_N, math.cos(r),
                                 math.sin(r), max(d.eta_forward, 1e-300), max(d.eta_reverse, 1e-300),
                                 settings.turn_thrust_fraction * d.cap_N))
        self._pos_py = [(float(d.position_m[0]), float(d.position_m[1])) for d in self.domains]
        self._nact = max(8, 2 * self.p)         # width of the warm start's active rows
        self._all_p, self._none_p = (True,) * self.p, (False,) * self.p
        self._var_py: dict[tuple[bool, ...], list[tuple]] = {}
        self._fixed_dirs = [(i, d.direction_deg) for i, d in enumerate(self.domains) if not d.rotatable]
        self._cos_turn = math.cos(math.radians(settings.turn_angle_deg))
        self._rot_bufs = [np.empty((2, 2)) for _ in range(self.p)]     # window_piece's rotation matrices
        self._dev = self._device_arrays()
        tm = np.zeros((2 * self.p, 3))
        tm[0::2, 0], tm[1::2, 1] = 1.0, 1.0
        tm[0::2, 2], tm[1::2, 2] = -pos[:, 1], pos[:, 0]
        self._tau_mat = tm
        self._slack_w = np.array([settings.q_xy, settings.q_xy, settings.q_yaw]) / self.S / self.S
        self._use_daqp = settings.solver is QPSolver.DAQP or (settings.solver is QPSolver.AUTO and daqp_available())
        if settings.solver is QPSolver.DAQP and not daqp_available():
            raise InputError(None, "solver", "the daqp package (pip install daqp)", "not installed")

    def _device_arrays(self) -> dict:
        """Per-device constants of the batched set-points (:meth:`_finish`), rotatable and fixed
        devices apart; the allowed sectors of the rotatable ones that do not turn fully round
        (``part_rot``), padded (lo 0, hi -1: never inside)."""
        rot = np.array(self._rot_idx, dtype=int)
        fix = np.array([i for i, d in enumerate(self.domains) if not d.rotatable], dtype=int)
        dr = [self.domains[i] for i in rot]
        df = [self.domains[i] for i in fix]
        full = np.array([any(hi - lo >= 360.0 - 1e-9 for lo, hi in d.thruster.allowed_sectors_deg) for d in dr],
                        dtype=bool)
        nsec = max((len(d.thruster.allowed_sectors_deg) for d, fu in zip(dr, full) if not fu), default=0)
        sec_lo = sec_hi = None
        part = np.flatnonzero(~full)
        if nsec:
            sec_lo, sec_hi = np.zeros((nsec, part.size)), np.full((nsec, part.size), -1.0)
            for c, q in enumerate(part):
                for j, (lo, hi) in enumerate(dr[q].thruster.allowed_sectors_deg):
                    sec_lo[j, c], sec_hi[j, c] = lo, hi
        rad = np.radians([d.direction_deg for d in df])
        return {
            "rot": rot, "fix": fix, "vx_rot": 2 * rot, "vy_rot": 2 * rot + 1,
            "sc_rot": np.array([d.scale_N for d in dr]), "cap_rot": np.array([d.cap_N for d in dr]),
            "trate_rot": np.array([d.thrust_rate_N_s for d in dr]), "rate_rot": np.array([d.azimuth_rate_deg_s for d in dr]),
            "lx_rot": np.array([d.position_m[0] for d in dr]), "ly_rot": np.array([d.position_m[1] for d in dr]),
            "eff_rot": np.array([self._tables[i][2] for i in rot]),
            "tab_rot": [(q, *self._tables[i]) for q, i in enumerate(rot) if self._tables[i][0] is not None],
            "full_rot": full, "part_rot": part, "sec_lo": sec_lo, "sec_hi": sec_hi,
            "sc_fix": np.array([d.scale_N for d in df]), "dir_fix": np.array([d.direction_deg for d in df]),
            "etaf_fix": np.array([max(d.eta_forward, 1e-300) for d in df]),
            "etar_fix": np.array([max(d.eta_reverse, 1e-300) for d in df]),
            "c_fix": np.array([math.cos(r) for r in rad]), "s_fix": np.array([math.sin(r) for r in rad]),
        }

    @property
    def solver_name(self) -> str:
        """The per-member QP solver in use: ``daqp`` or ``numpy``."""
        return "daqp" if self._use_daqp else "numpy"

    def qp_data(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None) -> QPData:
        """The QP of one step (normalised units) for the first combination of pieces (the only one on
        convex steps), for inspection and solver benchmarks."""
        var = tuple(bool(b) for b in (np.ones(self.p, dtype=bool) if available is None else available))
        lay = self._layout(var)
        combo = tuple(self._pieces(i, float(alpha_prev_deg[i]), float(T_prev[i]), dt)[0][0] for i in lay.var)
        G, h, x0 = self._assemble(lay, combo)
        return QPData(lay.H, self._g(lay, np.asarray(tau_c, dtype=float) / self.S), G.copy(), h, x0)

    # ------------------------------------------------------------------ problem data
    def _layout(self, var: tuple[bool, ...]) -> _Layout:
        lay = self._layouts.get(var)
        if lay is not None:
            return lay
        devs = tuple(i for i in range(self.p) if var[i])
        offs, cols, wdiag = [], [], []
        n = 0
        for i in devs:
            d = self.domains[i]
            lx, ly = d.position_m
            offs.append(n)
            if d.rotatable:
                cols += [np.array([1.0, 0.0, -ly]) * d.scale_N, np.array([0.0, 1.0, lx]) * d.scale_N]
                wdiag += [self.w[i]] * 2
                n += 2
            else:
                c, s = math.cos(math.radians(d.direction_deg)), math.sin(math.radians(d.direction_deg))
                cols.append(np.array([c, s, lx * s - ly * c]) * d.scale_N)
                wdiag.append(self.w[i])
                n += 1
        Bn = (np.array(cols).T / self.S[:, None]) if n else np.zeros((3, 0))
        Q = np.array([self.settings.q_xy, self.settings.q_xy, self.settings.q_yaw])
        H = 2.0 * (np.diag(wdiag) + Bn.T @ (Q[:, None] * Bn)) if n else np.zeros((0, 0))
        lay = _Layout(devs, tuple(offs), n, Bn, H, np.linalg.inv(H) if n else H, Q)
        self._layouts[var] = lay
        return lay

    def _g(self, lay: _Layout, tau_n: np.ndarray) -> np.ndarray:
        """Linear term -2 B_n' Q tau_n, (..., n)."""
        return -2.0 * (tau_n * lay.Q) @ lay.Bn

    def _window_template(self, i: int, dt: float):
        """The polygon of a rate window that lies inside one arc, in the frame of the previous
        direction (which is the window's middle): normal angles (rad) of the rows (start side, end
        side, lower bound, chords) as unit normals (k, 2) and the factors of the radius in h; None when the window is not
        such a sector (wider than a piece, or no rate window).  Cached per (device, dt)."""
        key = (i, dt)
        tpl = self._templates.get(key, False)
        if tpl is not False:
            return tpl
        d = self.domains[i]
        ds = self.settings.domain
        half_w = d.azimuth_rate_deg_s * dt
        tpl = None
        if 1e-9 < half_w and 2.0 * half_w < 360.0 and 2.0 * half_w <= ds.max_piece_deg:
            k = math.ceil(half_w / ds.delta_deg - 1e-9)
            ang = [-half_w + half_w * j / k for j in range(k)] + [half_w * j / k for j in range(k + 1)]
            mids = [0.5 * (a + b) for a, b in zip(ang[:-1], ang[1:])]
            halves = [0.5 * (b - a) for a, b in zip(ang[:-1], ang[1:])]
            ph = np.radians(np.array([-half_w - 90.0, half_w + 90.0, 180.0] + mids))
            phi = np.stack((np.cos(ph), np.sin(ph)), axis=1)
            hfac = np.array([0.0, 0.0, 0.0] + [math.cos(math.radians(x)) for x in halves])
            tpl = (half_w, phi, hfac)
        self._templates[key] = tpl
        return tpl

    def window_piece(self, i: int, a_prev: float, t_prev: float, dt: float) -> Piece | None:
        """The one piece of a rotatable device whose rate window lies inside one forward arc (the
        common case), from the cached template rotated to the previous direction and scaled by the
        radius; None when the general construction (:func:`~dpdesign.allocation.domains.rotatable_pieces`)
        is needed (several arcs or modes, a window across an arc boundary, an empty lower bound).
        Same rows, up to rounding, as the general construction."""
        tpl = self._window_template(i, dt)
        if tpl is None or t_prev < 0.0:
            return None
        d = self.domains[i]
        half_w, phi, hfac = tpl
        rdt = d.thrust_rate_N_s * dt
        if d.reverse_cap_N > 0 and d.astern_arcs and rdt - t_prev > 0.0:
            return None
        t_hi = min(d.cap_N, t_prev + rdt)
        if t_hi <= 0.0:
            return None
        lo = (a_prev - half_w) % 360.0
        w = 2.0 * half_w
        arcs = d.forward_arcs
        j = self._last_arc[i]      # the arc of the previous step first
        arc = arcs[j] if j < len(arcs) else None
        if arc is None or not (arc.width_deg >= 360.0 - 1e-9 or (lo - arc.start_deg) % 360.0 <= arc.width_deg - w):
            for j, arc in enumerate(arcs):
                if arc.width_deg >= 360.0 - 1e-9 or (lo - arc.start_deg) % 360.0 <= arc.width_deg - w:
                    self._last_arc[i] = j
                    break
            else:
                return None
        t_lo = t_prev - rdt
        radius = arc.factor_min * t_hi
        lower = arc.factor_max * t_lo if t_lo > 0.0 else 0.0
        if lower > 0.0 and radius < lower * (1.0 + 1e-12):
            return None
        pr = math.radians(a_prev)
        c, s = math.cos(pr), math.sin(pr)
        rot = self._rot_bufs[i]                       # the template's normals rotated by a_prev
        rot[0, 0] = rot[1, 1] = c
        rot[0, 1] = s
        rot[1, 0] = -s
        rows = phi.dot(rot)                           # (a new array: the buffer is not kept)
        h = radius * hfac
        if lower > 0.0:
            h[2] = -lower
            x0 = np.array([radius * c, radius * s])
        else:
            rows[2] = 0.0
            h[2] = 1.0
            x0 = _ZERO2
        return Piece(piece_code(j, 0, 0, False), 1, rows, h, x0)

    def _pieces(self, i: int, a_prev: float, t_prev: float, dt: float) -> tuple[list[Piece], bool]:
        d = self.domains[i]
        if d.rotatable:
            pc = self.window_piece(i, a_prev, t_prev, dt)
            if pc is not None:
                return [pc], False
            pcs = rotatable_pieces(d, a_prev, t_prev, dt, self.settings.domain)
            if pcs:
                return pcs, False
            pcs = rotatable_pieces(d, a_prev, t_prev, dt, self.settings.domain, use_lower=False)
            if pcs:
                return pcs, True
            z = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
            return [Piece(-2, 1, z, np.zeros(4), np.zeros(2))], True
        lo, hi = fixed_interval(d, t_prev, dt)
        last = self._last_fixed[i]
        if last is not None and last[0] == lo and last[1] == hi:
            return [last[2]], False         # the same interval as before (no thrust-rate limit, or at rest)
        x0 = min(max(0.0, lo), hi)
        pc = Piece(0, 0, _FIXED_ROWS, np.array([hi, -lo]), np.array([x0]))
        self._last_fixed[i] = (lo, hi, pc)
        return [pc], False

    # ------------------------------------------------------------------ one member
    def _assemble(self, lay: _Layout, combo: tuple[Piece, ...], with_x0: bool = True):
        """G, h (normalised) and, with ``with_x0``, the feasible point of one combination of pieces.
        G is written into a buffer cached per layout and row counts (only the device blocks change
        between steps; the caller must not keep it); h in one concatenation."""
        key = (lay.var, tuple([pc.h.size for pc in combo]))
        buf = self._buffers.get(key)
        if buf is None:
            m = sum(key[1])
            sc = np.concatenate([np.full(k, self.domains[i].scale_N) for i, k in zip(lay.var, key[1])])
            blocks, r = [], 0
            for i, off, k in zip(lay.var, lay.offs, key[1]):
                nv = 2 if self.domains[i].rotatable else 1
                blocks.append((slice(r, r + k), slice(off, off + nv)))
                r += k
            buf = self._buffers[key] = (np.zeros((m, lay.n)), 1.0 / sc, blocks, [None] * len(blocks))
        G, inv_sc, blocks, held = buf
        for j, ((rs, cs), pc) in enumerate(zip(blocks, combo)):
            if pc.rows is not held[j]:      # a block already holding these rows (a fixed device's) is kept
                G[rs, cs] = pc.rows
                held[j] = pc.rows
        h = np.concatenate([pc.h for pc in combo]) * inv_sc
        if not with_x0:
            return G, h, None
        x0 = np.concatenate([pc.x0 / self.domains[i].scale_N for i, pc in zip(lay.var, combo)])
        return G, h, x0

    def _solve_combo(self, lay, g, combo, guess):
        G, h, x0 = self._assemble(lay, combo, with_x0=not self._use_daqp)
        sol = None
        if self._use_daqp:
            sol = solve_qp_daqp(lay.H, g, G, h, guess, self.settings.tol)
        if sol is None or not sol.converged:
            if x0 is None:
                G, h, x0 = self._assemble(lay, combo)
            sol = solve_qp(lay.H, g, G, h, x0, guess, self.settings.tol, self.settings.max_iter)
        fallback = False
        if not sol.converged:
            sol = self._fallback(lay, g, G, h)
            fallback = True
        x = sol.x
        cost = float((0.5 * x).dot(lay.H).dot(x) + g.dot(x))     # ndarray.dot: the products of @, cheaper
        return sol, cost, fallback

    def _fallback(self, lay, g, G, h):
        """Interior-point solve (cvxpy/Clarabel) when the active-set method fails, verified by the
        KKT conditions recovered from its solution; raises NumericalError if not verified."""
        import cvxpy as cp

        x = cp.Variable(lay.n)
        prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(x, cp.psd_wrap(lay.H)) + g @ x), [G @ x <= h])
        try:
            with warnings.catch_warnings():          # an inaccurate status is handled below, not printed
                warnings.simplefilter("ignore", UserWarning)
                prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
        except cp.SolverError as exc:
            raise NumericalError(f"thrust allocation: active-set and Clarabel both failed ({exc})") from exc
        if prob.status != cp.OPTIMAL or x.value is None:
            raise NumericalError(f"thrust allocation: active-set failed and Clarabel returned {prob.status}")
        xv = np.asarray(x.value)
        tol_p, _ = tolerances(g, h, 1e-6)
        active = np.flatnonzero(G @ xv >= h - tol_p)
        # polish on the active set Clarabel identified and verify the KKT conditions
        try:
            xp, lam = kkt_point(lay.H, g, G[active], h[active])
        except np.linalg.LinAlgError as exc:       # no multipliers: optimality cannot be shown
            raise NumericalError("thrust allocation: the fallback solution's active set is singular") from exc
        lam_full = np.zeros(G.shape[0])
        lam_full[active] = lam
        # all KKT conditions (feasibility, complementarity, dual signs, stationarity), as for DAQP's answers
        if not kkt_verified(lay.H, g, G, h, xp, lam_full, 1e-7):
            raise NumericalError("thrust allocation: the fallback solution fails the KKT check")
        return QPSolution(xp, active, lam, 1, True)

    def _solve_member(self, lay: _Layout, tau_n, t_prev, a_prev, dt, warm_active, warm_codes) -> _MemberSolution:
        g = (-2.0 * (tau_n * lay.Q)).dot(lay.Bn)     # _g of one member (ndarray.dot: the product of @)
        opts, relaxed = [], False
        ncomb = 1
        warm_ok = warm_codes is not None      # the first choice of every device is its previous piece
        for i in lay.var:
            pcs, rel = self._pieces(i, float(a_prev[i]), float(t_prev[i]), dt)
            relaxed |= rel
            if len(pcs) > 1:
                ncomb *= len(pcs)
                if warm_codes is not None:
                    pcs.sort(key=lambda pc: pc.code != warm_codes[i])
            if warm_ok and pcs[0].code != warm_codes[i]:
                warm_ok = False
            opts.append(pcs)
        if ncomb == 1:      # convex step: one QP
            combo = tuple([o[0] for o in opts])
            sol, cost, fb = self._solve_combo(lay, g, combo, warm_active if warm_ok else None)
            return _MemberSolution(sol.x, tuple([pc.code for pc in combo]), tuple([pc.mode for pc in combo]),
                                   sol.active, sol.iterations, 1, False, relaxed, fb,
                                   cost + float((tau_n * lay.Q).dot(tau_n)), -(lay.Hinv.dot(g)))
        sizes = [len(o) for o in opts]
        best, its, tried, fb_any = None, 0, 0, False
        truncated = ncomb > self.settings.max_combinations

        def evaluate(choice):
            nonlocal its, tried, fb_any
            combo = tuple(o[c] for o, c in zip(opts, choice))
            guess = warm_active if (warm_ok and not any(choice)) else None
            sol, cost, fb = self._solve_combo(lay, g, combo, guess)
            its += sol.iterations
            tried += 1
            fb_any |= fb
            return sol, cost, fb, combo

        if not truncated:
            for choice in itertools.product(*[range(s) for s in sizes]):
                cand = evaluate(choice)
                if best is None or cand[1] < best[1] - 1e-12 * (1.0 + abs(best[1])):
                    best = cand
        else:  # coordinate descent from the previous choice
            choice = [0] * len(sizes)
            best = evaluate(tuple(choice))
            for _ in range(3):
                improved = False
                for j, s in enumerate(sizes):
                    for c in range(1, s) if s > 1 else ():
                        trial = list(choice)
                        trial[j] = (choice[j] + c) % s
                        cand = evaluate(tuple(trial))
                        if cand[1] < best[1] - 1e-12 * (1.0 + abs(best[1])):
                            best, choice, improved = cand, trial, True
                if not improved:
                    break
        sol, cost, fb, combo = best
        return _MemberSolution(sol.x, tuple(pc.code for pc in combo), tuple(pc.mode for pc in combo), sol.active,
                               its, tried, truncated, relaxed, fb_any and fb,
                               cost + float((tau_n * lay.Q).dot(tau_n)), -(lay.Hinv.dot(g)))

    # ------------------------------------------------------------------ public API
    def step(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None, stuck=None,
             warm: ThrustLevelResult | WarmStart | None = None) -> ThrustLevelResult:
        """One control step of one member (the per-member path, scalar arithmetic).

        tau_c (3,) [N, N, N m]; T_prev (p,) N and alpha_prev_deg (p,) deg: the previous set-points
        (a stuck device holds these); dt: step, s; available (p,) bool (False: failed, no force);
        stuck (p,) bool; warm: the previous result (warm start).  Returns a result with B = 1."""
        p = self.p
        if not (type(tau_c) is np.ndarray and tau_c.dtype is _F64 and tau_c.shape == (3,)):
            tau_c = np.asarray(tau_c, dtype=float).reshape(3)
        T_prev = _float_list(T_prev, p)
        a_prev = _float_list(alpha_prev_deg, p)
        if available is None and stuck is None:       # every device working (the common case)
            avail, stk = self._all_p, self._none_p
            var = avail
        else:
            avail = self._all_p if available is None else tuple(bool(x) for x in np.asarray(available).reshape(p))
            stk = (self._none_p if stuck is None
                   else tuple(bool(x) and y for x, y in zip(np.asarray(stuck).reshape(p), avail)))
            var = tuple(x and not y for x, y in zip(avail, stk))
        if isinstance(warm, ThrustLevelResult):
            warm = warm.warm
        if warm is not None and warm.pieces.shape != (1, p):
            warm = None
        if any(stk):
            held = [self._held_one(i, T_prev[i], a_prev[i]) if stk[i] else (0.0, 0.0) for i in range(p)]
            tau_n = (tau_c - self._tau_one(held)) / self.S
        else:
            held = [(0.0, 0.0)] * p
            tau_n = tau_c / self.S
        lay = self._layout(var)
        ms = None
        if lay.n:
            ms = self._solve_member(lay, tau_n, T_prev, a_prev, dt, None if warm is None else warm.active[0],
                                    None if warm is None else warm.pieces[0].tolist())
        return self._finish_one(tau_c, T_prev, a_prev, dt, avail, stk, held, lay, ms)

    def _eta(self, i: int, angle_deg: float) -> float:
        """Efficiency factor of device i in the force direction ``angle_deg`` (scalar; np.interp's
        linear interpolation of the periodic table, in plain Python)."""
        xp, fp, eff = self._tables_py[i]
        if xp is None:
            return eff
        a = angle_deg % 360.0
        j = bisect.bisect_right(xp, a) - 1
        j = min(max(j, 0), len(xp) - 2)
        x0, x1 = xp[j], xp[j + 1]
        return eff * (fp[j] + (fp[j + 1] - fp[j]) * (a - x0) / (x1 - x0) if x1 > x0 else fp[j + 1])

    def _held_one(self, i, t, a) -> tuple[float, float]:
        d = self.domains[i]
        direc = (a if d.rotatable else d.direction_deg) + (180.0 if t < 0 else 0.0)
        mag = self._eta(i, direc) * abs(t)
        r = math.radians(direc)
        return mag * math.cos(r), mag * math.sin(r)

    def _tau_one(self, f) -> np.ndarray:
        return np.array(self._tau_list(f))

    def _tau_list(self, f) -> list[float]:
        """(7.11) of one member's device forces f ((fx, fy) per device): [X, Y, N]."""
        X = Y = N = 0.0
        for (fx, fy), (lx, ly) in zip(f, self._pos_py):
            X += fx
            Y += fy
            N += lx * fy - ly * fx
        return [X, Y, N]

    def _finish_one(self, tau_c, T_prev, a_prev, dt, avail, stk, held, lay, ms) -> ThrustLevelResult:
        """Set-points of one member from its QP solution ``ms`` (None: no device with variables), in
        Python floats: thrust before losses |f| / eta(direction) and pod angle per device (module
        docstring), the forces' (7.11) sum and the slack, the turning pods of :meth:`_turn_pods` and
        the idle pods of :meth:`_idle_angles` (same arithmetic, scalar); the result's arrays are
        views of one float, one int and one bool array."""
        st = self.settings
        p = self.p
        T = [0.0] * p
        alpha = list(a_prev)
        f = list(held)              # (0, 0) but for the stuck devices (an unavailable one is never stuck)
        for i, direc_i in self._fixed_dirs:
            alpha[i] = direc_i
        if stk is not self._none_p:
            for i in range(p):
                if stk[i]:
                    T[i] = T_prev[i]
        devs = self._var_py.get(lay.var)
        if devs is None:            # the working devices' constants with their column offset, per layout
            devs = self._var_py[lay.var] = [(i, off) + self._dev_py[i] for i, off in zip(lay.var, lay.offs)]
        idle = []
        if ms is not None:
            v = ms.v.tolist()
            for (i, off, rot, sc, ztol, c, s, eta_f, eta_r, _), md in zip(devs, ms.modes):
                if rot:
                    fx, fy = sc * v[off], sc * v[off + 1]
                    mag = math.hypot(fx, fy)
                    if mag <= ztol:
                        idle.append(i)
                        alpha[i] = (a_prev[i] + 180.0) % 360.0 - 180.0
                    else:
                        direc = math.degrees(math.atan2(fy, fx))
                        eta = max(self._eta(i, direc), 1e-300)
                        if md < 0:
                            T[i], alpha[i] = -mag / eta, direc % 360.0 - 180.0
                        else:
                            T[i], alpha[i] = mag / eta, (direc + 180.0) % 360.0 - 180.0
                        f[i] = (fx, fy)
                else:
                    fa = sc * v[off]
                    if abs(fa) <= ztol:
                        fa = 0.0
                    T[i] = fa / eta_f if fa >= 0 else fa / eta_r
                    f[i] = (fa * c, fa * s)
        ta = self._tau_list(f)
        tc = tau_c.tolist()
        sl = [tc[0] - ta[0], tc[1] - ta[1], tc[2] - ta[2]]
        S = self._S_list
        saturated = max(abs(sl[0]) / S[0], abs(sl[1]) / S[1], abs(sl[2]) / S[2]) > st.met_tol
        stopped = False
        if ms is not None:          # turning pods (_turn_pods), in scalar arithmetic
            cos_lim = self._cos_turn
            vf = None
            for i, off, rot, sc, ztol, _, _, _, _, low in devs:
                if not rot:
                    continue
                fx, fy = f[i]
                mag = math.hypot(fx, fy)
                if mag > low:
                    continue
                if vf is None:
                    vf = ms.v_free.tolist()
                px, py = sc * vf[off], sc * vf[off + 1]
                pm = math.hypot(px, py)
                if pm <= ztol:
                    continue
                idle_i = mag <= ztol
                wrong = (not idle_i and saturated and fx * px + fy * py < cos_lim * mag * pm
                         and abs(T_prev[i]) <= self.domains[i].thrust_rate_N_s * dt)
                if not (idle_i or wrong):
                    continue
                if wrong:
                    T[i], f[i], stopped = 0.0, (0.0, 0.0), True
                alpha[i] = self._towards_one(i, a_prev[i], math.degrees(math.atan2(py, px)), dt)
            if stopped:
                ta = self._tau_list(f)
                sl = [tc[0] - ta[0], tc[1] - ta[1], tc[2] - ta[2]]
                saturated = max(abs(sl[0]) / S[0], abs(sl[1]) / S[1], abs(sl[2]) / S[2]) > st.met_tol
        if idle and saturated:        # idle pods turn towards where they would help (_idle_angles)
            q = (st.q_xy, st.q_xy, st.q_yaw)
            sq = [sl[j] / S[j] * q[j] / S[j] for j in range(3)]
            for i in idle:
                lx, ly = self._pos_py[i]
                gx = sq[0] - ly * sq[2]
                gy = sq[1] + lx * sq[2]
                if math.hypot(gx, gy) > 0:
                    alpha[i] = self._towards_one(i, a_prev[i], math.degrees(math.atan2(gy, gx)), dt)
        # every float output in one array (views of it), likewise the ints and the flags
        # (dtype given: numpy then skips the type discovery over the list)
        vals1 = np.array(T + alpha + list(itertools.chain.from_iterable(f)) + ta + sl + [ms.cost if ms else 0.0],
                         dtype=float)
        vals = vals1[None]
        o = 2 * p
        T_out, alpha_out, f_out = vals[:, :p], vals[:, p:o], vals[:, o:o + 2 * p].reshape(1, p, 2)
        o += 2 * p
        ta_out, slack, cost = vals[:, o:o + 3], vals[:, o + 3:o + 6], vals1[o + 6:o + 7]
        w = self._nact
        codes = [-1] * p
        if ms is not None:
            act = ms.active.tolist()[:w]
            for i, c in zip(lay.var, ms.codes):
                codes[i] = c
            ints1 = np.array(act + [-1] * (w - len(act)) + codes + [ms.iterations, ms.combinations], dtype=int)
        else:
            ints1 = np.array([-1] * w + codes + [0, 0], dtype=int)
        ints = ints1[None]
        o = w + p
        flg = np.array([bool(ms and ms.combinations > 1), bool(ms and ms.truncated), bool(ms and ms.relaxed),
                        False, stopped, saturated], dtype=bool)
        fb = ms is not None and ms.fallback
        status = (AllocationStatus.FALLBACK if fb else
                  (AllocationStatus.SATURATED if saturated else AllocationStatus.MET),)
        dg = Diagnostics(ints1[o:o + 1], ints1[o + 1:o + 2], flg[0:1], flg[1:2], flg[2:3], flg[3:4], cost,
                         flg[4:5])
        return ThrustLevelResult(T_out, alpha_out, f_out, ta_out, slack, status, flg[5:6], self.names, dg,
                                 WarmStart(ints[:, :w], ints[:, w:o]))

    def step_batch(self, tau_c, T_prev, alpha_prev_deg, dt: float, available=None, stuck=None,
                   warm: ThrustLevelResult | WarmStart | None = None, batched: bool = True) -> ThrustLevelResult:
        """One control step of B members: tau_c (B, 3), T_prev (B, p), alpha_prev_deg (B, p),
        available / stuck (B, p) bool or None, warm: the previous step's result of the same B.

        ``batched``: the members whose domains are one convex piece are first tested with their
        previous active set in one vectorised KKT solve (:func:`~dpdesign.allocation.dense_qp.guess_test_batch`);
        only those that fail the primal/dual check are solved by DAQP on the same rows, and the
        non-convex ones (and any DAQP does not prove) member by member.  ``batched=False`` solves
        every member alone (the reference path)."""
        tau_c = np.asarray(tau_c, dtype=float)
        T_prev = np.asarray(T_prev, dtype=float)
        a_prev = np.asarray(alpha_prev_deg, dtype=float)
        Bm, p = T_prev.shape
        if tau_c.shape != (Bm, 3) or a_prev.shape != (Bm, p) or p != self.p:
            raise InputError(None, "tau_c/T_prev/alpha_prev_deg", f"shapes ({Bm}, 3), ({Bm}, {self.p})",
                             f"{tau_c.shape}, {T_prev.shape}, {a_prev.shape}")
        avail = None if available is None else np.asarray(available, dtype=bool)
        if avail is not None and _ALL(avail, axis=None):
            avail = None
        stk = None if stuck is None else np.asarray(stuck, dtype=bool)
        if stk is not None:
            stk = stk if avail is None else stk & avail
            if not _ANY(stk, axis=None):
                stk = None
        if avail is None and stk is None:
            var = None                  # every device of every member works (the common case)
        else:
            var = np.ones((Bm, p), dtype=bool) if avail is None else avail.copy()
            if stk is not None:
                var &= ~stk
        if isinstance(warm, ThrustLevelResult):
            warm = warm.warm
        if warm is not None and warm.pieces.shape != (Bm, p):
            warm = None
        # fixed contributions: stuck devices hold T_prev, alpha_prev
        if stk is not None:
            f_stuck = self._held_forces(T_prev, a_prev) * stk[:, :, None]
            tau_n = (tau_c - self._tau_of(f_stuck)) / self.S
        else:
            f_stuck = None
            tau_n = tau_c / self.S
        v_all = np.zeros((Bm, 2 * p))  # per device (normalised) force components, packed later
        v_free = np.zeros((Bm, 2 * p))  # the same of the unconstrained optimum (turning pods)
        modes = np.zeros((Bm, p), dtype=int)
        codes = np.full((Bm, p), -1, dtype=int)
        nact = max(8, 2 * p)
        active = np.full((Bm, nact), -1, dtype=int)
        diag = {k: np.zeros(Bm, dtype=int) for k in ("iterations", "combinations")}
        flags = {k: np.zeros(Bm, dtype=bool) for k in ("nonconvex", "truncated", "lower_relaxed", "batched", "fallback")}
        cost = np.zeros(Bm)
        if var is None:
            groups = [((True,) * p, None)]
        else:
            keys, inverse = np.unique(var, axis=0, return_inverse=True)
            inverse = inverse.reshape(-1)
            groups = [(tuple(bool(b) for b in key), np.flatnonzero(inverse == gi)) for gi, key in enumerate(keys)]
        for key, members in groups:
            lay = self._layout(key)
            if lay.n == 0:
                continue
            vc = self._var_cols(lay)
            if members is None:
                g = self._g(lay, tau_n)
                v_free[:, vc] = -(g @ lay.Hinv)
                mem = np.arange(Bm)
            else:
                g = self._g(lay, tau_n[members])
                v_free[members[:, None], vc] = -(g @ lay.Hinv)
                mem = members
            done = (self._batch_group(lay, mem, members is None, g, tau_n, T_prev, a_prev, dt, warm, v_all, modes,
                                      codes, active, diag, flags, cost)
                    if batched else np.zeros(mem.size, dtype=bool))
            for j in np.flatnonzero(~done):
                b = mem[j]
                wa = None if warm is None else warm.active[b]
                wc = None if warm is None else warm.pieces[b]
                ms = self._solve_member(lay, tau_n[b], T_prev[b], a_prev[b], dt, wa, wc)
                self._store(lay, b, ms, v_all, modes, codes, active, diag, flags, cost)
        return self._finish(tau_c, T_prev, a_prev, dt, avail, stk, var, f_stuck, v_all, modes, codes, active,
                            diag, flags, cost, v_free)

    def _var_cols(self, lay: _Layout) -> np.ndarray:
        """The columns of v_all (2 per device) of a layout's variables, in layout order (cached)."""
        vc = self._vcols.get(lay.var)
        if vc is None:
            vc = self._vcols[lay.var] = np.array(
                [c for i in lay.var for c in ((2 * i, 2 * i + 1) if self.domains[i].rotatable else (2 * i,))], dtype=int)
        return vc

    # ------------------------------------------------------------------ batch path
    def _store(self, lay, b, ms: _MemberSolution, v_all, modes, codes, active, diag, flags, cost):
        for i, off, c, md in zip(lay.var, lay.offs, ms.codes, ms.modes):
            nv = 2 if self.domains[i].rotatable else 1
            v_all[b, 2 * i:2 * i + nv] = ms.v[off:off + nv]
            modes[b, i] = md
            codes[b, i] = c
        k = min(ms.active.size, active.shape[1])
        active[b, :k] = ms.active[:k]
        diag["iterations"][b] = ms.iterations
        diag["combinations"][b] = ms.combinations
        flags["nonconvex"][b] = ms.combinations > 1
        flags["truncated"][b] = ms.truncated
        flags["lower_relaxed"][b] = ms.relaxed
        flags["fallback"][b] = ms.fallback
        cost[b] = ms.cost

    def batch_constraint_rows(self, T_prev, alpha_prev_deg, dt: float):
        """The batch path's constraint rows with every device working (for inspection and tests):
        ``(taken, G, h, codes)``, ``taken`` (B,) the members whose rotatable devices each have one
        rate-window piece (those the vectorised rows serve), G (k, m, n), h (k, m) and the piece
        codes (k, devices) of the k taken members; None where the layout has no batch plan."""
        lay = self._layout((True,) * self.p)
        plan = self._batch_plan(lay, dt)
        if plan is None:
            return None
        T_prev = np.asarray(T_prev, dtype=float)
        taken, G, h, codes, _ = self._batch_rows(plan, lay, np.arange(T_prev.shape[0]), T_prev,
                                                 np.asarray(alpha_prev_deg, dtype=float))
        return taken, G, h, codes

    def member_constraint_rows(self, T_prev, alpha_prev_deg, dt: float):
        """The per-member path's constraint rows of one member with every device working, when each
        device's domain gives one piece (``(G, h, codes)``), else None (for inspection and tests)."""
        lay = self._layout((True,) * self.p)
        combo = []
        for i in lay.var:
            pcs, relaxed = self._pieces(i, float(alpha_prev_deg[i]), float(T_prev[i]), dt)
            if len(pcs) != 1 or relaxed:
                return None
            combo.append(pcs[0])
        G, h, _ = self._assemble(lay, tuple(combo))
        return G, h, tuple(pc.code for pc in combo)

    def _batch_plan(self, lay: _Layout, dt: float) -> _BatchPlan | None:
        """The constant parts of the rows of a layout's single-piece members for the step dt (cached
        per layout and dt): the rate-window templates (:meth:`_window_template`) of its rotatable
        devices stacked (a member's polygon is its template rotated by its previous angle:
        ``cos(prev + o) = cos prev cos o - sin prev sin o``), the fixed devices' +-1 rows in a
        constant G, the flat positions of the rotated entries, the padded arcs.  None when a
        rotatable device has no template (:meth:`_batch_rows_general` builds the rows then)."""
        key = (lay.var, dt)
        plan = self._plans.get(key, False)
        if plan is not False:
            return plan
        plan = None
        rot, rot_pos, fix, fix_pos, tpls = [], [], [], [], []
        for q, i in enumerate(lay.var):
            if self.domains[i].rotatable:
                tpl = self._window_template(i, dt)
                if tpl is None:
                    self._plans[key] = None
                    return None
                rot.append(i)
                rot_pos.append(q)
                tpls.append(tpl)
            else:
                fix.append(i)
                fix_pos.append(q)
        n = lay.n
        G0, inv_sc, rot_rows, row_dev, phi, hfac, lower_rows, cols, fix_rows = [], [], [], [], [], [], [], [], []
        r = 0
        for q, (i, off) in enumerate(zip(lay.var, lay.offs)):
            d = self.domains[i]
            if d.rotatable:
                ri = rot.index(i)
                _, ph, hf = tpls[ri]
                k = ph.shape[0]
                rot_rows += range(r, r + k)
                row_dev += [ri] * k
                phi.append(ph)
                hfac.append(hf)
                lower_rows.append(len(row_dev) - k + 2)
                cols.append(off)
                blk = np.zeros((k, n))
            else:
                k = 2
                fix_rows.append(r)
                blk = np.zeros((k, n))
                blk[0, off], blk[1, off] = 1.0, -1.0
            G0.append(blk)
            inv_sc += [1.0 / d.scale_N] * k
            r += k
        m = r
        rot_rows = np.array(rot_rows, dtype=int)
        row_dev = np.array(row_dev, dtype=int)
        phi = np.concatenate(phi) if phi else np.zeros((0, 2))
        col0 = np.array(cols, dtype=int)[row_dev] if rot else np.zeros(0, dtype=int)
        flat = np.concatenate((rot_rows * n + col0, rot_rows * n + col0 + 1))
        # the forward arcs of the rotatable devices, sorted by start per device, in one flat array
        # keyed by start + 360 q (q: the device): the arc that can hold a window starting at lo is
        # the last one starting at or before lo (else the device's last, which wraps past 360)
        keys, arcs_f, first, last = [], [], [], []
        for q, i in enumerate(rot):
            arcs = self.domains[i].forward_arcs
            if not arcs or any(not 0.0 <= a.start_deg < 360.0 for a in arcs):
                self._plans[key] = None
                return None
            order = sorted(range(len(arcs)), key=lambda j: arcs[j].start_deg)
            srt = [arcs[j] for j in order]
            ends = [a.start_deg + a.width_deg for a in srt]
            if any(srt[t + 1].start_deg < ends[t] - 1e-9 for t in range(len(srt) - 1)) or \
                    (len(srt) > 1 and ends[-1] > srt[0].start_deg + 360.0 + 1e-9):
                self._plans[key] = None       # overlapping arcs: the general rows
                return None
            first.append(len(keys))
            for j in order:
                a = arcs[j]
                keys.append(a.start_deg + 360.0 * q)
                arcs_f.append((a.start_deg, a.width_deg, a.width_deg >= 360.0 - 1e-9, a.factor_min, a.factor_max,
                               piece_code(j, 0, 0, False)))
            last.append(len(keys) - 1)
        af = list(zip(*arcs_f)) if arcs_f else [()] * 6
        dr = [self.domains[i] for i in rot]
        df = [self.domains[i] for i in fix]
        fr = np.array(fix_rows, dtype=int)
        plan = _BatchPlan(
            m=m, G0=np.concatenate(G0).reshape(1, m * n), inv_sc=np.array(inv_sc),
            rot=np.array(rot, dtype=int), rot_pos=np.array(rot_pos, dtype=int),
            fix=np.array(fix, dtype=int), fix_pos=np.array(fix_pos, dtype=int),
            cap=np.array([d.cap_N for d in dr]), rdt=np.array([d.thrust_rate_N_s * dt for d in dr]),
            astern=np.array([bool(d.reverse_cap_N > 0 and d.astern_arcs) for d in dr], dtype=bool),
            any_astern=any(d.reverse_cap_N > 0 and d.astern_arcs for d in dr),
            half_w=np.array([t[0] for t in tpls]), arc_key=np.array(keys), arc_first=np.array(first, dtype=int),
            arc_last=np.array(last, dtype=int), arc_off=360.0 * np.arange(len(rot)),
            arc_start=np.array(af[0], dtype=float), arc_width=np.array(af[1], dtype=float),
            arc_full=np.array(af[2], dtype=bool), arc_fmin=np.array(af[3], dtype=float),
            arc_fmax=np.array(af[4], dtype=float), arc_code=np.array(af[5], dtype=int),
            rot_rows=rot_rows, row_dev=row_dev, phix=phi[:, 0].copy(), phiy=phi[:, 1].copy(),
            hfac=np.concatenate(hfac) if hfac else np.zeros(0), lower=np.array(lower_rows, dtype=int),
            lower_rows=rot_rows[np.array(lower_rows, dtype=int)] if rot else np.zeros(0, dtype=int), flat=flat,
            rate_limited=np.array([q for q, d in enumerate(dr) if np.isfinite(d.thrust_rate_N_s * dt)], dtype=int),
            f_cap=np.array([d.cap_N for d in df]), f_rev=np.array([d.reverse_cap_N for d in df]),
            f_rdt=np.array([d.thrust_rate_N_s * dt for d in df]),
            f_etaf=np.array([d.eta_forward for d in df]), f_etar=np.array([d.eta_reverse for d in df]),
            f_hi=fr, f_lo=fr + 1)
        self._plans[key] = plan
        return plan

    def _batch_rows(self, plan: _BatchPlan, lay: _Layout, members, T_prev, a_prev):
        """The rows of the members whose every rotatable device's piece is its rate window in one
        arc (the condition and the rows of :meth:`window_piece`, vectorised over members and
        devices) and the fixed devices' intervals (:func:`~dpdesign.allocation.domains.fixed_interval`).
        Returns the mask of such members and their G (k, m, n), h (k, m) normalised, piece codes
        (k, number of var devices) and where a rotatable device has no lower bound (k, nrot) (its
        lower-bound row is the zero row 0 <= 1), or None without rotatable devices."""
        nb = members.size
        Tm, am = (T_prev, a_prev) if nb == T_prev.shape[0] else (T_prev[members], a_prev[members])
        codes = np.zeros((nb, len(lay.var)), dtype=int)
        h = np.empty((nb, plan.m))
        G = np.empty((nb, plan.m * lay.n))
        G[:] = plan.G0
        fast = np.ones(nb, dtype=bool)
        nolo = None
        if plan.rot.size:
            tp, ap = Tm[:, plan.rot], am[:, plan.rot]
            rdt = plan.rdt
            t_hi = np.minimum(plan.cap, tp + rdt)
            lo = (ap - plan.half_w) % 360.0
            # the one arc that can hold the window (sorted disjoint arcs), then the test of window_piece
            j = np.searchsorted(plan.arc_key, lo + plan.arc_off, side="right") - 1
            j = np.where(j < plan.arc_first, plan.arc_last, np.minimum(j, plan.arc_last))
            inside = plan.arc_full[j] | (((lo - plan.arc_start[j]) % 360.0) <= plan.arc_width[j] - 2.0 * plan.half_w)
            t_lo = tp - rdt
            radius = plan.arc_fmin[j] * t_hi
            has_lo = t_lo > 0.0
            lower = np.where(has_lo, plan.arc_fmax[j] * np.where(has_lo, t_lo, 0.0), 0.0)
            has_lo = lower > 0.0
            ok = (tp >= 0.0) & (t_hi > 0.0) & inside & ~(has_lo & (radius < lower * (1.0 + 1e-12)))
            if plan.any_astern:
                ok &= ~(plan.astern & (rdt - tp > 0.0))
            fast = _ALL(ok, axis=1)
            pr = np.radians(ap)
            c, s = np.cos(pr), np.sin(pr)
            cr, sr = c[:, plan.row_dev], s[:, plan.row_dev]
            gx = plan.phix * cr - plan.phiy * sr
            gy = plan.phix * sr + plan.phiy * cr
            L = plan.lower
            gx[:, L] = np.where(has_lo, gx[:, L], 0.0)
            gy[:, L] = np.where(has_lo, gy[:, L], 0.0)
            G[:, plan.flat] = np.concatenate((gx, gy), axis=1)
            hr = radius[:, plan.row_dev] * plan.hfac
            hr[:, L] = np.where(has_lo, -lower, 1.0)
            h[:, plan.rot_rows] = hr
            codes[:, plan.rot_pos] = plan.arc_code[j]
            nolo = ~has_lo
        if plan.fix.size:
            tp = Tm[:, plan.fix]
            t_lo = np.maximum(-plan.f_rev, tp - plan.f_rdt)
            t_hi = np.minimum(plan.f_cap, tp + plan.f_rdt)
            cross = t_lo > t_hi          # the previous thrust outside the (reduced) range: towards it
            if _ANY(cross, axis=None):
                tc = np.minimum(np.maximum(tp, -plan.f_rev), plan.f_cap)
                t_lo, t_hi = np.where(cross, tc, t_lo), np.where(cross, tc, t_hi)
            h[:, plan.f_hi] = np.where(t_hi >= 0, plan.f_etaf * t_hi, plan.f_etar * t_hi)
            h[:, plan.f_lo] = -np.where(t_lo >= 0, plan.f_etaf * t_lo, plan.f_etar * t_lo)
        h *= plan.inv_sc
        G = G.reshape(nb, plan.m, lay.n)
        if not _ALL(fast, axis=None):
            G, h, codes = G[fast], h[fast], codes[fast]
            if nolo is not None:
                nolo = nolo[fast]
        return fast, G, h, codes, nolo

    def _batch_rows_general(self, lay, members, T_prev, a_prev, dt):
        """:meth:`_batch_rows` for layouts without templates (a rate window wider than a piece or
        no rate limit), built from the arcs per device (also a full-circle window)."""
        ds = self.settings.domain
        delta = ds.delta_deg
        nb = members.size
        fast = np.ones(nb, dtype=bool)
        blocks, code_cols = [], []
        for i, off in zip(lay.var, lay.offs):
            d = self.domains[i]
            tp = T_prev[members, i]
            ap = a_prev[members, i]
            sc = d.scale_N
            rdt = d.thrust_rate_N_s * dt
            if not d.rotatable:
                rdt_lo = np.maximum(-d.reverse_cap_N, tp - rdt)
                rdt_hi = np.minimum(d.cap_N, tp + rdt)
                fast &= rdt_lo <= rdt_hi
                f_lo = np.where(rdt_lo >= 0, d.eta_forward * rdt_lo, d.eta_reverse * rdt_lo)
                f_hi = np.where(rdt_hi >= 0, d.eta_forward * rdt_hi, d.eta_reverse * rdt_hi)
                rows = np.zeros((nb, 2, 1))
                rows[:, 0, 0], rows[:, 1, 0] = 1.0, -1.0
                blocks.append((off, 1, rows, np.stack((f_hi, -f_lo), axis=1) / sc))
                code_cols.append(np.zeros(nb, dtype=int))
                continue
            dd = d.azimuth_rate_deg_s * dt
            if d.reverse_cap_N > 0 and d.astern_arcs:
                fast &= (-tp + rdt) <= 0.0
            fast &= tp >= 0.0
            t_hi = np.minimum(d.cap_N, tp + rdt)
            fast &= t_hi > 0.0
            t_lo = tp - rdt
            prev = ap % 360.0
            arcs = d.forward_arcs
            which = np.full(nb, -1)
            if 2.0 * dd < 360.0:
                if 2.0 * dd > ds.max_piece_deg or dd <= 1e-9:
                    return np.zeros(nb, dtype=bool), None, None, None, None
                lo = (ap - dd) % 360.0
                for j in range(len(arcs) - 1, -1, -1):
                    a = arcs[j]
                    inside = (a.width_deg >= 360.0 - 1e-9) | (((lo - a.start_deg) % 360.0) <= a.width_deg - 2.0 * dd)
                    which = np.where(inside, j, which)
                disc = False
            else:
                if len(arcs) != 1 or arcs[0].width_deg < 360.0 - 1e-9:
                    return np.zeros(nb, dtype=bool), None, None, None, None
                which[:] = 0
                disc = True
            fast &= which >= 0
            jj = np.maximum(which, 0)
            fmin = np.array([a.factor_min for a in arcs])[jj]
            fmax = np.array([a.factor_max for a in arcs])[jj]
            radius = fmin * t_hi
            lower = np.where(t_lo > 0, fmax * t_lo, 0.0)
            # the scalar path rejects a piece whose lower bound leaves it empty
            if disc:
                k = math.ceil(360.0 / delta - 1e-9)
                angles = prev[:, None] + 360.0 * np.arange(k + 1) / k
                fast &= np.max(radius[:, None] * np.cos(np.radians(angles - prev[:, None])), axis=1) >= lower * (1 + 1e-12)
                side = None
            else:
                w = 2.0 * dd
                rel = (prev - lo) % 360.0
                k1 = math.ceil(dd / delta - 1e-9)
                k2 = k1
                fast &= (np.ceil(rel / delta - 1e-9) == k1) & (np.ceil((w - rel) / delta - 1e-9) == k2)
                fast &= (rel > 1e-9) & (rel < w - 1e-9)
                angles = np.concatenate((lo[:, None] + rel[:, None] * np.arange(k1) / k1,
                                         (lo + rel)[:, None] + (w - rel)[:, None] * np.arange(k2 + 1) / k2), axis=1)
                fast &= radius >= lower * (1 + 1e-12)  # the vertex at prev
                side = (np.radians(lo - 90.0), np.radians(lo + w + 90.0))
            mid = np.radians(0.5 * (angles[:, :-1] + angles[:, 1:]))
            half = np.radians(0.5 * (angles[:, 1:] - angles[:, :-1]))
            nch = mid.shape[1]
            nside = 0 if side is None else 2
            rows = np.zeros((nb, nside + 1 + nch, 2))
            hh = np.zeros((nb, nside + 1 + nch))
            if side is not None:
                rows[:, 0, 0], rows[:, 0, 1] = np.cos(side[0]), np.sin(side[0])
                rows[:, 1, 0], rows[:, 1, 1] = np.cos(side[1]), np.sin(side[1])
            pr = np.radians(prev)
            has_lo = lower > 0
            rows[:, nside, 0] = np.where(has_lo, -np.cos(pr), 0.0)
            rows[:, nside, 1] = np.where(has_lo, -np.sin(pr), 0.0)
            hh[:, nside] = np.where(has_lo, -lower, 1.0)
            rows[:, nside + 1:, 0] = np.cos(mid)
            rows[:, nside + 1:, 1] = np.sin(mid)
            hh[:, nside + 1:] = radius[:, None] * np.cos(half)
            blocks.append((off, 2, rows, hh / sc))
            code_cols.append(np.array([piece_code(int(j), 0, 0, False) for j in range(len(arcs))])[jj]
                             if arcs else np.zeros(nb, dtype=int))
        if not _ANY(fast, axis=None):
            return fast, None, None, None, None
        sel = np.flatnonzero(fast)
        m = sum(bl[3].shape[1] for bl in blocks)
        G = np.zeros((sel.size, m, lay.n))
        h = np.empty((sel.size, m))
        r = 0
        for off, nv, rows, hh in blocks:
            k = hh.shape[1]
            G[:, r:r + k, off:off + nv] = rows[sel]
            h[:, r:r + k] = hh[sel]
            r += k
        return fast, G, h, np.stack(code_cols, axis=1)[sel], None

    def _batch_group(self, lay, members, whole, g_all, tau_n, T_prev, a_prev, dt, warm, v_all, modes, codes, active,
                     diag, flags, cost) -> np.ndarray:
        """Vectorised rows of the single-piece members (:meth:`_batch_rows`) and their batched
        solve (:meth:`_batch_active_set`, then DAQP member by member on the built rows); returns
        which members of ``members`` are done.  ``whole``: ``members`` is every member in order;
        ``g_all``: the linear terms of ``members``."""
        nb = members.size
        plan = self._batch_plan(lay, dt)
        if plan is not None:
            fast, G, h, cc, nolo = self._batch_rows(plan, lay, members, T_prev, a_prev)
        else:
            fast, G, h, cc, nolo = self._batch_rows_general(lay, members, T_prev, a_prev, dt)
        if not _ANY(fast, axis=None):
            return fast
        allfast = bool(_ALL(fast, axis=None))
        sel = np.flatnonzero(fast)
        m = G.shape[1]
        var = list(lay.var)
        g = g_all if allfast else g_all[sel]
        if warm is not None:
            if whole and allfast:
                guess, wp = warm.active, warm.pieces
            else:
                bsel = members[sel]
                guess, wp = warm.active[bsel], warm.pieces[bsel]
            same = (wp[:, var] == cc).all(axis=1)
            guess = np.where(same[:, None] & (guess < m), guess, -1)
            if nolo is not None:
                guess = self._guess_without_lower(plan, guess, nolo)
        else:
            guess = np.full((sel.size, 1), -1, dtype=int)
        x, _, ok, guess, its = self._batch_active_set(lay, g, G, h, guess)
        # members still unproved: DAQP member by member on the rows built here (the raw call, warm
        # started from the guess), its answers verified together (kkt_verified_batch); the few that
        # fail that are polished and verified one by one (solve_qp_daqp), else left to the full path
        bad = np.flatnonzero(~ok)
        if bad.size and self._use_daqp:
            xs, lams, flags_d, iters = daqp_raw_batch(lay.H, g[bad], G[bad], h[bad], guess[bad])
            good = flags_d & kkt_verified_batch(lay.H, g[bad], G[bad], h[bad], xs, lams, self.settings.tol)
            for jj in np.flatnonzero(~good):
                j = bad[jj]
                sol = solve_qp_daqp(lay.H, g[j], G[j], h[j], guess[j], self.settings.tol)
                if sol.converged:
                    xs[jj], lams[jj] = sol.x, 0.0
                    lams[jj, sol.active] = sol.lam
                    good[jj] = True
            gb = bad[good]
            x[gb] = xs[good]
            ok[gb] = True
            its[gb] += iters[good]
            act = lams[good] > 0.0
            order = np.argsort(~act, axis=1, kind="stable")[:, :guess.shape[1]]
            guess[gb] = np.where(np.take_along_axis(act, order, axis=1), order, -1)
        allok = bool(_ALL(ok, axis=None))
        if allok and allfast:
            done = np.ones(nb, dtype=bool)
            so = None if whole else members
            xo, go, gk, ito = x, g, guess, its
        else:
            done = np.zeros(nb, dtype=bool)
            done[sel[ok]] = True
            so = members[sel[ok]]
            xo, go, gk, ito, cc = x[ok], g[ok], guess[ok], its[ok], cc[ok]
        bo = slice(None) if so is None else so
        vc = self._var_cols(lay)
        k = min(gk.shape[1], active.shape[1])
        if so is None:
            v_all[:, vc] = xo
            codes[:, var] = cc
            active[:, :k] = gk[:, :k]
        else:
            v_all[so[:, None], vc] = xo
            codes[so[:, None], var] = cc
            active[so, :k] = gk[:, :k]
        rot = self._rot_of(lay)
        if rot.size:
            if so is None:
                modes[:, rot] = 1
            else:
                modes[so[:, None], rot] = 1
        diag["iterations"][bo] = ito
        diag["combinations"][bo] = 1
        flags["batched"][bo] = True
        tq = tau_n[bo]
        cost[bo] = ((0.5 * (xo @ lay.H) + go) * xo).sum(axis=1) + (tq * tq) @ lay.Q
        return done

    @staticmethod
    def _guess_without_lower(plan: _BatchPlan, guess: np.ndarray, nolo: np.ndarray) -> np.ndarray:
        """The guessed active rows where a device's lower-bound row of the previous step is now the
        zero row (its thrust fell to within the rate window of zero): that row is replaced by the
        device's other side (both sides active: the device at zero force, the usual next step of
        a thrust lowered at its rate limit while the pod turns), or dropped when no side is
        guessed.  Only a guess: the test decides."""
        lim = plan.rate_limited           # only a rate-limited device has a lower-bound row
        if not lim.size:
            return guess
        hits = (guess[:, :, None] == plan.lower_rows[lim]) & nolo[:, None, lim]
        if not _ANY(hits, axis=None):
            return guess
        hits = _ANY(hits, axis=1)
        for c in np.flatnonzero(_ANY(hits, axis=0)):
            L = plan.lower_rows[lim[c]]
            hit = hits[:, c]
            S0, E0 = L - 2, L - 1
            gq = guess[hit]
            inS, inE = (gq == S0).any(axis=1), (gq == E0).any(axis=1)
            rep = np.where(inS & ~inE, E0, np.where(inE & ~inS, S0, -1))
            guess[hit] = np.where(gq == L, rep[:, None], gq)
        return guess

    def _rot_of(self, lay: _Layout) -> np.ndarray:
        """The rotatable devices of a layout (cached)."""
        r = self._lay_rot.get(lay.var)
        if r is None:
            r = self._lay_rot[lay.var] = np.array([i for i in lay.var if self.domains[i].rotatable], dtype=int)
        return r

    def _batch_active_set(self, lay, g, G, h, guess):
        """The guess test of :func:`~dpdesign.allocation.dense_qp.guess_test_batch`, then up to
        ``batch_rounds`` vectorised repairs of the members that fail it, one change of the active
        set per round (the most negative multiplier's row leaves it, else the most violated row
        joins it); every accepted member passed the primal and dual feasibility test (x solves the
        KKT system of its rows, so it is stationary).  Returns x, lam, ok, the active rows (-1
        padded, width n) and the KKT solves per member."""
        nsel = h.shape[0]
        width = lay.n
        used = guess[:, :width] >= 0
        k = int(_ANY(used, axis=0).nonzero()[0].max(initial=-1)) + 1
        gs = np.full((nsel, width), -1, dtype=int)
        k0 = min(width, guess.shape[1])
        gs[:, :k0] = guess[:, :k0]
        kk = max(k, 1)
        tol = self.settings.tol
        x, lam, ok, r, tol_p, tol_d = guess_test_batch(lay.Hinv, g, G, h, gs[:, :kk], tol, lay.H)
        its = np.ones(nsel, dtype=int)
        for _ in range(self.settings.batch_rounds):
            bad = np.flatnonzero(~ok)
            if bad.size == 0:
                break
            gb = gs[bad]
            lb = lam[bad]
            neg = lb.min(axis=1) < -tol_d[bad]
            jdrop = lb.argmin(axis=1)
            rb = r[bad]
            jadd = rb.argmax(axis=1)
            free = (gb < 0)
            has_free = _ANY(free, axis=1)
            slot = free.argmax(axis=1)
            add = ~neg & has_free & (rb[np.arange(bad.size), jadd] > tol_p[bad])
            ch = neg | add
            if not _ANY(ch, axis=None):
                break
            rows = np.arange(bad.size)
            gb[rows[neg], jdrop[neg]] = -1
            gb[rows[add], slot[add]] = jadd[add]
            sub = bad[ch]
            gs[sub] = gb[ch]
            kk = max(kk, int(slot[add].max(initial=-1)) + 1)
            xs, ls, oks, rs, _, _ = guess_test_batch(lay.Hinv, g[sub], G[sub], h[sub], gs[sub, :kk], tol, lay.H)
            if ls.shape[1] > lam.shape[1]:
                lam = np.concatenate((lam, np.zeros((nsel, ls.shape[1] - lam.shape[1]))), axis=1)
            x[sub], lam[sub], ok[sub], r[sub] = xs, ls, oks, rs
            its[sub] += 1
        return x, lam, ok, gs, its

    # ------------------------------------------------------------------ set-points
    def _factor(self, i: int, angle_deg: np.ndarray) -> np.ndarray:
        xp, fp, eff = self._tables[i]
        if xp is None:
            return np.full(np.shape(angle_deg), eff)
        return eff * np.interp(np.asarray(angle_deg) % 360.0, xp, fp)

    def _held_forces(self, T, a) -> np.ndarray:
        """Delivered forces (B, p, 2) of set-points (T, alpha) (a stuck device's)."""
        f = np.zeros(T.shape + (2,))
        for i, d in enumerate(self.domains):
            t = T[:, i]
            if d.rotatable:
                direc = a[:, i] + np.where(t < 0, 180.0, 0.0)
            else:
                direc = np.full(t.shape, d.direction_deg) + np.where(t < 0, 180.0, 0.0)
            mag = self._factor(i, direc) * np.abs(t)
            f[:, i, 0] = mag * np.cos(np.radians(direc))
            f[:, i, 1] = mag * np.sin(np.radians(direc))
        return f

    def _tau_of(self, f: np.ndarray) -> np.ndarray:
        """The generalised force (..., 3) of the device forces f (..., p, 2): one product with the
        (2p, 3) matrix of (7.11)."""
        return f.reshape(f.shape[:-2] + (2 * self.p,)) @ self._tau_mat

    def _finish(self, tau_c, T_prev, a_prev, dt, avail, stk, var, f_stuck, v_all, modes, codes, active, diag,
                flags, cost, v_free=None) -> ThrustLevelResult:
        """Set-points, forces and status of B members from the normalised solutions ``v_all``,
        vectorised over the rotatable and the fixed devices (the arithmetic of :meth:`_finish_one`).
        ``avail``, ``stk``, ``var`` (B, p) or None (every device works; ``f_stuck`` None: none stuck)."""
        st = self.settings
        dv = self._dev
        B = v_all.shape[0]
        f = np.zeros((B, self.p, 2)) if f_stuck is None else f_stuck.copy()
        T = np.zeros((B, self.p)) if stk is None else np.where(stk, T_prev, 0.0)
        alpha = a_prev.copy()
        R, F = dv["rot"], dv["fix"]
        if R.size:
            sc = dv["sc_rot"]
            fx, fy = sc * v_all[:, dv["vx_rot"]], sc * v_all[:, dv["vy_rot"]]
            mag = np.hypot(fx, fy)
            direc = np.degrees(np.arctan2(fy, fx))
            zero = mag <= st.zero_thrust_tol * sc
            if dv["tab_rot"]:
                eta = np.empty_like(direc)
                eta[:] = dv["eff_rot"]
                for q, xp, fp, eff in dv["tab_rot"]:        # _factor
                    eta[:, q] = eff * np.interp(direc[:, q] % 360.0, xp, fp)
                eta = np.maximum(eta, 1e-300)
            else:
                eta = np.maximum(dv["eff_rot"], 1e-300)
            astern = modes[:, R] < 0
            if _ANY(astern, axis=None):
                t = np.where(zero, 0.0, np.where(astern, -mag / eta, mag / eta))
                a_new = np.where(zero, a_prev[:, R], np.where(astern, direc - 180.0, direc))
            else:
                t = np.where(zero, 0.0, mag / eta)
                a_new = np.where(zero, a_prev[:, R], direc)
            a_new = (a_new + 180.0) % 360.0 - 180.0
            fx = np.where(zero, 0.0, fx)
            fy = np.where(zero, 0.0, fy)
            mag = np.where(zero, 0.0, mag)
            zero_r = zero
            if var is None:
                idle_r = zero
                T[:, R] = t
                alpha[:, R] = a_new
                f[:, R, 0] = fx
                f[:, R, 1] = fy
            else:
                on = var[:, R]
                idle_r = on & zero
                T[:, R] = np.where(on, t, T[:, R])
                alpha[:, R] = np.where(on, a_new, alpha[:, R])
                f[:, R, 0] = np.where(on, fx, f[:, R, 0])
                f[:, R, 1] = np.where(on, fy, f[:, R, 1])
        if F.size:
            sc = dv["sc_fix"]
            alpha[:, F] = dv["dir_fix"]
            fa = sc * v_all[:, 2 * F]
            zero = np.abs(fa) <= st.zero_thrust_tol * sc
            t = np.where(fa >= 0, fa / dv["etaf_fix"], fa / dv["etar_fix"])
            t = np.where(zero, 0.0, t)
            fa = np.where(zero, 0.0, fa)
            if var is None:
                T[:, F] = t
                f[:, F, 0] = fa * dv["c_fix"]
                f[:, F, 1] = fa * dv["s_fix"]
            else:
                on = var[:, F]
                T[:, F] = np.where(on, t, T[:, F])
                f[:, F, 0] = np.where(on, fa * dv["c_fix"], f[:, F, 0])
                f[:, F, 1] = np.where(on, fa * dv["s_fix"], f[:, F, 1])
        if avail is not None:
            f *= avail[:, :, None]
            T = np.where(avail, T, 0.0)
        tau_a = self._tau_of(f)
        slack = tau_c - tau_a
        saturated = (np.abs(slack) / self.S).max(axis=1) > st.met_tol
        stopped = None
        if R.size:
            # pods turning round (_turn_pods) and idle pods steered by the cost (_idle_angles), one
            # step towards each pod's target (the idle pods' target wins, as _idle_angles runs last)
            turn = (self._turn_pods(T, f, T_prev, dt, v_free, var, saturated, fx, fy, mag, zero_r)
                    if v_free is not None else None)
            if turn is not None and turn[2] is not None:
                stopped = turn[2]
                tau_a = self._tau_of(f)
                slack = tau_c - tau_a
                saturated = (np.abs(slack) / self.S).max(axis=1) > st.met_tol
            im = idle_r & saturated[:, None]
            mask, target = (turn[0], turn[1]) if turn is not None else (None, None)
            if _ANY(im, axis=None):
                psi, nz = self._idle_targets(slack)
                im &= nz
                target = psi if target is None else np.where(im, psi, target)
                mask = im if mask is None else mask | im
            if mask is not None:
                alpha[:, R] = np.where(mask, self._towards_rot(a_prev[:, R], target, dt), alpha[:, R])
        fb = flags["fallback"]
        status = tuple(map(_STATUS.__getitem__, (np.where(fb, 2, saturated.view(np.int8)) if _ANY(fb, axis=None)
                                                 else saturated.view(np.int8)).tolist()))
        if stopped is None:
            stopped = np.zeros(T.shape[0], dtype=bool)
        dg = Diagnostics(diag["iterations"], diag["combinations"], flags["nonconvex"], flags["truncated"],
                         flags["lower_relaxed"], flags["batched"], cost, stopped)
        return ThrustLevelResult(T, alpha, f, tau_a, slack, status, saturated, self.names, dg,
                                 WarmStart(active, codes))

    def _towards_rot(self, a_prev: np.ndarray, target: np.ndarray, dt: float) -> np.ndarray:
        """:meth:`_towards` of every rotatable device at once (columns of ``a_prev``, ``target``
        (B, rotatable devices)): the same arithmetic, the allowed sectors padded."""
        dv = self._dev
        dd = dv["rate_rot"] * dt
        e = (target - a_prev + 180.0) % 360.0 - 180.0
        out = (a_prev + np.minimum(np.maximum(e, -dd), dd) + 180.0) % 360.0 - 180.0
        if dv["sec_lo"] is None:
            return out
        part = dv["part_rot"]
        ap, tg, ddp = a_prev[:, part], target[:, part], dd[part]
        sec = ap
        for lo, hi in zip(dv["sec_lo"], dv["sec_hi"]):
            rel = (ap - lo) % 360.0
            inside = rel <= hi - lo
            s = lo + rel
            t = lo + (tg - lo) % 360.0
            t = np.where(t > hi, np.where(t - hi < lo + 360.0 - t, hi, lo), t)
            sec = np.where(inside, (s + np.minimum(np.maximum(t - s, -ddp), ddp) + 180.0) % 360.0 - 180.0, sec)
        out[:, part] = sec
        return out

    def _idle_targets(self, slack):
        """The targets of idle pods while the demand is not met (:meth:`_idle_angles`): the descent
        direction of the cost for each rotatable device's force, deg (B, nrot), and where it is
        defined (non-zero)."""
        dv = self._dev
        sq = slack * self._slack_w
        gx = sq[:, 0:1] - dv["ly_rot"] * sq[:, 2:3]
        gy = sq[:, 1:2] + dv["lx_rot"] * sq[:, 2:3]
        return np.degrees(np.arctan2(gy, gx)), np.hypot(gx, gy) > 0

    def _idle_angles(self, alpha, a_prev, dt, slack, mask) -> np.ndarray:
        """Pod angles of azimuths planned at zero thrust while the demand is not met: towards the
        descent direction of the cost for their force, 2 B_k' Q s (s the normalised force error),
        limited to the rate window, the allowed way round (:meth:`_towards`).  Returns a new array."""
        out = alpha.copy()
        sq = slack / self.S * np.array([self.settings.q_xy, self.settings.q_xy, self.settings.q_yaw]) / self.S
        for i, d in enumerate(self.domains):
            if not d.rotatable or not mask[:, i].any():
                continue
            lx, ly = d.position_m
            gx = sq[:, 0] - ly * sq[:, 2]
            gy = sq[:, 1] + lx * sq[:, 2]
            psi = np.degrees(np.arctan2(gy, gx))
            ok = mask[:, i] & (np.hypot(gx, gy) > 0)
            out[:, i] = np.where(ok, self._towards(i, a_prev[:, i], psi, dt), out[:, i])
        return out

    def _turn_pods(self, T, f, T_prev, dt, v_free, on, saturated, fx, fy, mag, idle):
        """Pods that do not help where they point turn round (T, f (B, p) changed in place).

        The QP only moves a pod within its rate window, so a pod can stay where it is locally best
        but globally wrong (pushing astern for yaw while the surge demand is not met, or idle at the
        edge of a forbidden sector).  The direction where azimuth k helps is that of its force in
        the unconstrained optimum ``v* = -H^-1 g`` (no domains: one product with the cached H^-1).
        A working azimuth (``on``; None: all) turns at its full rate towards that direction, the
        allowed way round its pod range (:meth:`_towards`), when it is planned at zero thrust, or
        when its planned force is at most ``turn_thrust_fraction`` of its cap and more than
        ``turn_angle_deg`` away from that direction while the demand is not met (``saturated``
        (B,)) and zero thrust is within its thrust-rate window; in the latter case it stops
        pushing (T = 0, no force) while it turns (settings ``turn_thrust_fraction = 0``: only idle
        pods turn; the QP's forces are then returned unchanged).  Idle pods while the demand is not
        met are then steered by :meth:`_idle_angles`.  Vectorised over the rotatable devices.
        ``fx, fy, mag, idle`` (B, nrot): the rotatable devices' planned forces, N, and which are
        planned at zero thrust (as in ``f``).  Returns None when no pod turns, else the pods that
        turn (B, nrot), their targets (deg) and the members where a pod stopped (B,) (the forces
        changed) or None."""
        st = self.settings
        dv = self._dev
        R = dv["rot"]
        cos_lim = math.cos(math.radians(st.turn_angle_deg))
        sc = dv["sc_rot"]
        px, py = sc * v_free[:, dv["vx_rot"]], sc * v_free[:, dv["vy_rot"]]
        pm = np.hypot(px, py)
        wrong = (~idle & (mag <= st.turn_thrust_fraction * dv["cap_rot"]) & (fx * px + fy * py < cos_lim * mag * pm)
                 & (np.abs(T_prev[:, R]) <= dv["trate_rot"] * dt) & saturated[:, None])
        cand = (idle | wrong) & (pm > st.zero_thrust_tol * sc)
        if on is not None:
            cand &= on[:, R]
        if not _ANY(cand, axis=None):
            return None
        stop = cand & wrong
        psi = np.degrees(np.arctan2(py, px))
        if not _ANY(stop, axis=None):
            return cand, psi, None
        T[:, R] = np.where(stop, 0.0, T[:, R])
        f[:, R, :] = np.where(stop[:, :, None], 0.0, f[:, R, :])
        return cand, psi, _ANY(stop, axis=1)

    def _towards_one(self, i: int, a_prev: float, target: float, dt: float) -> float:
        """:meth:`_towards` of one member, in plain Python."""
        dd = self.domains[i].azimuth_rate_deg_s * dt
        secs = self.domains[i].thruster.allowed_sectors_deg
        if any(hi - lo >= 360.0 - 1e-9 for lo, hi in secs):
            e = (target - a_prev + 180.0) % 360.0 - 180.0
            return (a_prev + min(max(e, -dd), dd) + 180.0) % 360.0 - 180.0
        out = a_prev
        for lo, hi in secs:
            if (a_prev - lo) % 360.0 <= hi - lo:
                s = lo + (a_prev - lo) % 360.0
                t = lo + (target - lo) % 360.0
                if t > hi:
                    t = hi if t - hi < lo + 360.0 - t else lo
                out = (s + min(max(t - s, -dd), dd) + 180.0) % 360.0 - 180.0
        return out

    def _towards(self, i: int, a_prev: np.ndarray, target: np.ndarray, dt: float) -> np.ndarray:
        """Pod angle after one step of device i from ``a_prev`` towards ``target`` (deg, (B,)) at its
        azimuth rate: the shorter way when fully rotatable, else inside the allowed sector it is in
        (never through a forbidden one; a target outside the sector: its nearer end)."""
        d = self.domains[i]
        dd = d.azimuth_rate_deg_s * dt
        secs = d.thruster.allowed_sectors_deg
        if any(hi - lo >= 360.0 - 1e-9 for lo, hi in secs):
            return _wrap180(a_prev + np.clip(_wrap180(target - a_prev), -dd, dd))
        out = np.asarray(a_prev, dtype=float).copy()
        for lo, hi in secs:
            inside = ((a_prev - lo) % 360.0) <= hi - lo
            s = lo + (a_prev - lo) % 360.0
            t = lo + (target - lo) % 360.0
            t = np.where(t > hi, np.where(t - hi < lo + 360.0 - t, hi, lo), t)
            out = np.where(inside, _wrap180(s + np.clip(t - s, -dd, dd)), out)
        return out
