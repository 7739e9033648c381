"""The types of the per-step thrust-level allocation (:mod:`dpdesign.allocation.thrust_level`):
settings, outcomes as enums, the result of B members and its warm start, the per-layout QP data
shared by the per-member and the batched paths."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from dpdesign.allocation.domains import DomainSettings


class AllocationStatus(enum.Enum):
    """The outcome of one member's thrust-level allocation (``ThrustLevelResult.status``).

    Attributes
    ----------
    MET
        The force error is below ``met_tol``.
    SATURATED
        The slack is used (a demand beyond the domains).
    FALLBACK
        The active-set method did not converge and the interior-point fallback (cvxpy/Clarabel)
        gave the verified solution (see ``saturated`` for its slack).

    Examples
    --------
    >>> AllocationStatus("met") is AllocationStatus.MET
    True
    """

    MET = "met"
    SATURATED = "saturated"
    FALLBACK = "fallback"


class QPSolver(enum.Enum):
    """The per-member QP solver of the thrust-level allocation (``ThrustLevelSettings.solver``).

    Attributes
    ----------
    AUTO
        DAQP when installed, else the numpy active-set method.
    DAQP
        Always DAQP.
    NUMPY
        Always the numpy method (:func:`~dpdesign.allocation.dense_qp.solve_qp`).

    Examples
    --------
    >>> [s.value for s in QPSolver]
    ['auto', 'daqp', 'numpy']
    """

    AUTO = "auto"
    DAQP = "daqp"
    NUMPY = "numpy"


class Weighting(enum.Enum):
    """The device weights w_k of the thrust-level QP (:mod:`~dpdesign.allocation.thrust_level`).

    Attributes
    ----------
    NORMALISED
        w_k = 1 on the normalised thrust (1 / cap_k^2 on the force).
    POWER
        w_k = P_k(cap_k) / max_j P_j(cap_j): the quadratic proxy of P ~ T^1.5 matched at full thrust.

    Examples
    --------
    >>> Weighting("power")
    <Weighting.POWER: 'power'>
    """

    NORMALISED = "normalised"
    POWER = "power"


@dataclass(frozen=True)
class ThrustLevelSettings:
    """Weights and tolerances of the per-step QP (:mod:`~dpdesign.allocation.thrust_level`'s module
    docstring states the problem).

    Parameters
    ----------
    domain : DomainSettings
        The polygons and pieces of the device domains.
    weighting : Weighting
        The device weights w_k.
    q_xy, q_yaw : float
        The slack weights Q = diag(q_xy, q_xy, q_yaw) on the normalised force error: yaw is met first.
    met_tol : float
        A member is ``MET`` when its normalised force error is below it (of F0, resp. F0 L0).
    max_combinations : int
        The combinations of domain pieces enumerated at most (beyond: coordinate descent, flagged
        ``truncated``).
    tol : float
        The QP solver's tolerance.
    max_iter : int
        The active-set iterations at most (per member).
    zero_thrust_tol : float
        A device below this fraction of its thrust scale is at zero thrust (and turns freely).
    solver : QPSolver
        The per-member QP solver.
    kernel_rounds : int
        The active-set rounds of the batched (compiled) kernel at most.
    turn_thrust_fraction, turn_angle_deg : float
        While a demand is not met, a pod at no more than this fraction of its cap pushing more than
        this angle away from where it would help stops and turns round.

    Examples
    --------
    >>> s = ThrustLevelSettings(weighting=Weighting.POWER)
    >>> s.weighting.value, s.q_yaw / s.q_xy
    ('power', 1000.0)
    """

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
    kernel_rounds: int = 40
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
    """Set-points of B members (B = 1 for :meth:`ThrustLevelAllocator.step`; p devices).

    Parameters
    ----------
    T_N : ndarray, shape (B, p)
        Thrust before losses, N (signed: an azimuth astern or a fixed device towards its negative
        side is negative).
    alpha_deg : ndarray, shape (B, p)
        The pod angle, deg in [-180, 180) (fixed devices: their direction).
    force_N : ndarray, shape (B, p, 2)
        The delivered force (F_x, F_y) per device, N.
    tau_achieved : ndarray, shape (B, 3)
        The sum of the forces and moments (7.11), [N, N, N m].
    slack : ndarray, shape (B, 3)
        tau_c - tau_achieved.
    status : tuple of AllocationStatus
        Per member.
    saturated : ndarray of bool, shape (B,)
        The slack is above ``met_tol``.
    names : tuple of str
        The devices.
    diagnostics : Diagnostics
        Per member: iterations, piece combinations tried, whether truncated, the QP cost, ...
    warm : WarmStart
        The warm start of the next step (pass it as ``warm``).

    Examples
    --------
    >>> import numpy as np
    >>> from dpdesign.allocation.thrust_level import ThrustLevelAllocator
    >>> from dpdesign.files.vessel_spec import load_vessel
    >>> alloc = ThrustLevelAllocator(load_vessel("specs/vessels/supply-vessel-truth.yaml"))
    >>> r = alloc.step([0.0, 0.0, 0.0], np.zeros(5), np.zeros(5), 0.1)   # no demand: no thrust
    >>> r.T_N.shape, r.status[0].value, bool(np.all(r.T_N == 0.0))
    ((1, 5), 'met', True)
    """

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
class Layout:
    """The QP layout of one set of working devices: the devices with variables, their column
    offsets, n variables, the normalised (7.11) matrix B_n (3, n), the Hessian H, its inverse and
    the slack weights Q (3,)."""

    var: tuple[int, ...]       # devices with variables
    offs: tuple[int, ...]      # column offset of each
    n: int
    Bn: np.ndarray             # (3, n)
    H: np.ndarray
    Hinv: np.ndarray
    Q: np.ndarray              # (3,)



@dataclass(slots=True)
class MemberSolution:
    """One member's QP solution on the per-member path: normalised v, the piece code and mode of
    each device with variables, active rows, KKT solves, combinations tried, truncated / relaxed /
    fallback flags, cost; v_free the unconstrained optimum -H^-1 g (turning pods)."""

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


#: the status of a member by code: 0 met, 1 saturated, 2 fallback
STATUS = (AllocationStatus.MET, AllocationStatus.SATURATED, AllocationStatus.FALLBACK)
