"""An observer designed for the loop (thesis 4.4.3 pole placement, its free tuning parameters
chosen by a deterministic search with the in-loop disturbance -> position peak as cost).

The simplified observer of 4.4 is fixed by a handful of numbers once the wave model is
chosen: the notch widths delta zeta and roll-offs w_c of (4.101) in the position and
acceleration channels, the acceleration weight K_f of (4.80) and the bandwidth w_b and damping
zeta_b of the low-frequency loop of the free-gain rule (:mod:`dpdesign.observer.tuning`).
4.4.3 tunes them for the observer alone.  In the output-feedback loop (5.71)-(5.72) with the
controllers the observer serves (:mod:`dpdesign.control.outputfeedback`) the quantity that
matters is how a force the observer does not model (the wave drift) reaches the position: the
H-inf norm of w1 -> x of plant + observer + controller.  This module chooses the parameters
named in the spec's search box by

    minimise   J(p) = max over the controllers of ||w1 -> x||_inf  (the loop with the observer of p)
    subject to (C1) every loop and A_z (4.90) Hurwitz;
               (C2) |y_i -> i^(j w)| <= g_max for w <= w0 / 5, i = x, y, psi (no position or
                    heading channel amplifies measured low-frequency motion or sensor noise);
               (C3) |y_i -> i^(j w0)| <= the notch-depth bound (the wave peak is removed, (4.101));
               (C4) observer r_max (Theorem 4.2, (4.92)) >= the yaw-rate target;
               (C5) optionally |y_a -> a^(j w)| <= a_max over the wave band w in [b_lo w0, b_hi w0]
                    for each measured acceleration a (the estimate the acceleration feedback
                    uses carries little of the measured wave-frequency acceleration, which is
                    w^2 times the wave motion).

               (C6) optionally ||e_a -> eta_i||_inf <= e_max in the loop, for each measured
                    acceleration a (DOF i) and each controller: the gain from an error of the
                    acceleration measurement (the attitude random walk of the VRU leaking into
                    the g-compensated accelerations, a bias) to the position.

               (C7) optionally ||n_i -> tau_i||_2 <= n_max in the loop, i = surge, sway, for each
                    controller: the H2 norm from white noise on the North / East position
                    measurement to the thrust of that DOF (the thrust noise a fast position
                    roll-off or low-frequency loop makes from sensor noise).

(C5)-(C7) are what the cost cannot see: w1 -> x has no wave-frequency input, yet an acceleration
estimate rolled off too late feeds the measured wave acceleration (the JONSWAP tail) into
Ka a_f and the thrust; and a low-frequency loop slowed down to meet (C2) (small w_b) lets the
velocity estimate integrate accelerometer errors that the position corrects only slowly, so the
position follows them (:func:`measurement_error_column`).

The method, every step deterministic (no random numbers, fixed evaluation order):

1. *Coarse grid*: each searched parameter p_k in [lo_k, hi_k] is mapped to u_k in [0, 1]
   (logarithmically for rates and widths, linearly for the weight K_f); the full tensor grid of
   ``grid_points`` values per parameter is evaluated in lexicographic order.
2. *Bounded local search*: a compass (pattern) search in u from the best grid point: try
   u_k +/- h per coordinate in order, clipped to [0, 1], move to the first improvement (by more
   than :data:`IMPROVEMENT_RTOL` relative: smaller differences are ties, so the path is the same
   on every machine);
   halve h when no coordinate improves; stop at h < h_min or after ``local_iterations`` moves.
   Points are ranked feasible first (by cost), then infeasible by their violation
   sum_c max(0, g_c / g_c,max - 1) over (C2), (C3), (C5), (C6) (+1 for a failed r_max screen),
   so that from a grid without a feasible point the same search first reduces the violation.
3. *Certification*: (C4) is screened for every point by the frozen-rate necessary condition
   (A_z +/- r S_z Hurwitz at the target r, a rigorous upper-bound test of (4.92)); a point that
   passes (C1)-(C3) and the screen and would improve the incumbent is certified coarsely (the
   Theorem 4.2 solver :func:`~dpdesign.observer.synth.observer_rmax` at ``screen_rtol``: its
   lower end is a certified r_max) and is accepted only if that reaches the target.  The chosen
   point is certified again at the spec's ``analysis.rmax_rtol``; if that falls short, the next
   feasible point by cost is, and so on (at most :data:`MAX_CERTIFY` points).
4. *Trade-off sweep*: around the chosen point the position notch width delta zeta is swept over
   its box (``tradeoff_points`` values, the other parameters fixed) and each point's in-loop peak
   and certified r_max (relative tolerance ``tradeoff_rtol``) recorded: the curve the report plots.

Every evaluated point is kept (:class:`LoopPoint`) so the gain file stores what was explored.
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass, field, replace

import numpy as np

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.certify.rmax import RmaxResult
from dpdesign.control.law import ControlLaw
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.core.errors import InfeasibleError
from dpdesign.core.spec import TypedSpec
from dpdesign.observer.linear import observer_matrices_from_system
from dpdesign.observer.model import POSITION_CHANNELS
from dpdesign.observer.spec import ObserverSpec
from dpdesign.observer.synth import ObserverDesign, design_observer, observer_rmax
from dpdesign.observer.tuning import NotchSpec


class LoopParameter(str, enum.Enum):
    """A free tuning parameter of the simplified observer (the key of ``loop_design.search``)."""

    ACCELERATION_WEIGHT = "acceleration_weight"            # K_f of (4.80), surge and sway
    OMEGA_B = "omega_b_rad_s"                              # w_b of the free-gain rule, every DOF
    ZETA_B = "zeta_b"                                      # damping of its pole pair
    POSITION_OMEGA_C = "position_omega_c_rad_s"            # w_c of (4.101), x, y, psi
    POSITION_DELTA_ZETA = "position_delta_zeta"            # notch width delta zeta, x, y, psi
    ACCELERATION_OMEGA_C = "acceleration_omega_c_rad_s"    # T_f^-1 of (4.109)
    ACCELERATION_DELTA_ZETA = "acceleration_delta_zeta"    # acceleration notch width

    @property
    def log_scale(self) -> bool:
        return self is not LoopParameter.ACCELERATION_WEIGHT

    @property
    def needs_acceleration(self) -> bool:
        return self in (LoopParameter.ACCELERATION_WEIGHT, LoopParameter.ACCELERATION_OMEGA_C,
                        LoopParameter.ACCELERATION_DELTA_ZETA)


class PointStatus(str, enum.Enum):
    """What an evaluated point is: feasible, or the first constraint it breaks."""

    FEASIBLE = "feasible"
    INVALID = "invalid parameters"          # the pole placement refused them (e.g. c <= 0)
    UNSTABLE = "unstable"                   # A_z or a loop not Hurwitz (C1)
    LF_GAIN = "low-frequency gain"          # (C2)
    NOTCH = "notch depth"                   # (C3)
    ACCELERATION_LEAK = "wave-band acceleration gain"   # (C5)
    ACCELERATION_ERROR = "acceleration-error gain"       # (C6)
    THRUST_NOISE = "position-noise thrust"               # (C7)
    RMAX_SCREEN = "frozen-rate screen"      # (C4) screened: A_z +/- r S_z not Hurwitz
    RMAX = "r_max below target"             # (C4): the coarse certified r_max is below the target


class LoopOutcome(str, enum.Enum):
    """How the search ended."""

    CERTIFIED = "certified"                 # a feasible point whose r_max is certified >= target
    NO_FEASIBLE = "no feasible point"       # the box holds no point meeting (C1)-(C3) and the screen
    NOT_CERTIFIED = "not certified"         # feasible points, none certified >= target


@dataclass(frozen=True)
class LoopTargets:
    """The targets and the search box of ``loop_design`` (the spec's inputs to the method)."""

    box: dict[LoopParameter, tuple[float, float]]
    lf_gain_max: float = 1.05
    lf_band_fraction: float = 0.2            # C2 holds for w <= lf_band_fraction * w0
    notch_depth_max: float = 1e-3
    acceleration_leak_max: float | None = None   # (C5); None: not constrained
    wave_band: tuple[float, float] = (0.5, 3.0)  # (C5) band, multiples of w0
    acceleration_error_gain_max: float | None = None   # (C6), m per m/s^2; None: not constrained
    thrust_noise_max: float | None = None               # (C7), N per unit-intensity m noise; None: not constrained
    yaw_rate_rad_s: float | None = None      # None: the vessel's yaw-rate limit
    grid_points: int = 3
    local_iterations: int = 40
    step_min: float = 1.0 / 64.0
    tradeoff_points: int = 7
    tradeoff_rtol: float = 2e-2
    screen_rtol: float = 1e-1                # the coarse r_max of a candidate that improves the incumbent


@dataclass(frozen=True, kw_only=True)
class LoopObserverSpec(TypedSpec):
    """An observer spec with ``loop_design``: the starting observer spec (the searched
    parameters at their box centre), the controllers of the loop and the targets."""

    observer: ObserverSpec
    laws: tuple[ControlLaw, ...]
    controller_specs: tuple[str, ...]
    targets: LoopTargets

    @property
    def vessel(self):
        return self.observer.vessel


@dataclass(frozen=True)
class LoopPoint:
    """One evaluated parameter point."""

    params: dict[str, float]
    status: PointStatus
    cost: float                                   # max in-loop ||w1 -> x||_inf (inf if not computed)
    peaks: dict[str, float] = field(default_factory=dict)    # per controller, m/N
    lf_gain: float = float("nan")                 # max over x, y, psi below lf_band_fraction * w0
    notch_depth: float = float("nan")             # max over x, y, psi at w0
    acceleration_leak: float = float("nan")       # max over the measured accelerations in the wave band
    acceleration_error_gain: float = float("nan")  # (C6): max over controllers and accelerations, m/(m/s^2)
    thrust_noise: float = float("nan")            # (C7): max over controllers, surge and sway
    stage: str = "grid"
    rmax_deg_s: float | None = None               # certified (trade-off sweep and certification only)
    violation: float = float("inf")               # 0 when feasible (module docstring, step 2)

    @property
    def feasible(self) -> bool:
        return self.status is PointStatus.FEASIBLE

    def as_dict(self) -> dict:
        return {"stage": self.stage, "params": dict(self.params), "status": self.status.value,
                "cost": self.cost if np.isfinite(self.cost) else None, "peaks": dict(self.peaks),
                "lf_gain": None if not np.isfinite(self.lf_gain) else self.lf_gain,
                "notch_depth": None if not np.isfinite(self.notch_depth) else self.notch_depth,
                "acceleration_leak": None if not np.isfinite(self.acceleration_leak) else self.acceleration_leak,
                "acceleration_error_gain": None if not np.isfinite(self.acceleration_error_gain)
                else self.acceleration_error_gain,
                "thrust_noise": None if not np.isfinite(self.thrust_noise) else self.thrust_noise,
                "rmax_deg_s": self.rmax_deg_s,
                "violation": self.violation if np.isfinite(self.violation) else None}


@dataclass
class LoopDesignResult:
    """The chosen observer design with its certificate and everything the search explored."""

    spec: LoopObserverSpec
    outcome: LoopOutcome
    chosen: LoopPoint | None
    design: ObserverDesign | None
    rmax: RmaxResult | None
    points: list[LoopPoint]
    tradeoff: list[LoopPoint]
    tau1_peaks: dict[str, float] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    def as_dict(self) -> dict:
        t = self.spec.targets
        return {
            "method": "deterministic grid + compass search of the 4.4.3 parameters, cost max in-loop "
                      "||w1 -> x||_inf over the controllers (dpdesign.control.observer_loop)",
            "outcome": self.outcome.value,
            "controllers": list(self.spec.controller_specs),
            "controller_names": [g.name for g in self.spec.laws],
            "targets": {"lf_gain_max": t.lf_gain_max, "lf_band_fraction": t.lf_band_fraction,
                        "notch_depth_max": t.notch_depth_max, "acceleration_leak_max": t.acceleration_leak_max,
                        "wave_band": list(t.wave_band), "acceleration_error_gain_max": t.acceleration_error_gain_max,
                        "thrust_noise_max": t.thrust_noise_max,
                        "yaw_rate_rad_s": target_rate(self.spec),
                        "yaw_rate_deg_s": float(np.rad2deg(target_rate(self.spec)))},
            "search": {"box": {k.value: list(v) for k, v in t.box.items()}, "grid_points": t.grid_points,
                       "local_iterations": t.local_iterations, "step_min": t.step_min,
                       "tradeoff_points": t.tradeoff_points, "tradeoff_rtol": t.tradeoff_rtol},
            "chosen": None if self.chosen is None else self.chosen.as_dict(),
            "tau1_peaks": dict(self.tau1_peaks),
            "explored": [p.as_dict() for p in self.points],
            "tradeoff": [p.as_dict() for p in self.tradeoff],
        }


def target_rate(spec: LoopObserverSpec) -> float:
    """The yaw-rate target of (C4), rad/s: the spec's or the vessel's limit."""
    r = spec.targets.yaw_rate_rad_s
    return float(spec.vessel.yaw_rate_limit_rad_s if r is None else r)


# --------------------------------------------------------------------------- one point
def observer_spec_at(spec: ObserverSpec, params: dict[str, float]) -> ObserverSpec:
    """``spec`` with the searched parameters set (one value for every channel of its kind)."""
    pos, acc = spec.position, spec.acceleration
    z_p = pos.wave.zeta
    d_p, wc_p = pos.notch.delta.copy(), pos.notch.omega_c_rad_s.copy()
    omega_b, zeta_b = spec.omega_b, spec.zeta_b
    for key, v in params.items():
        k = LoopParameter(key)
        if k is LoopParameter.POSITION_DELTA_ZETA:
            d_p = np.full(3, v) / z_p
        elif k is LoopParameter.POSITION_OMEGA_C:
            wc_p = np.full(3, v)
        elif k is LoopParameter.OMEGA_B:
            omega_b = np.full(3, v)
        elif k is LoopParameter.ZETA_B:
            zeta_b = float(v)
    out = replace(spec, position=replace(pos, notch=NotchSpec(d_p, wc_p)), omega_b=omega_b, zeta_b=zeta_b)
    if acc is not None:
        n = acc.wave.n
        d_a, wc_a, w_a = acc.notch.delta.copy(), acc.notch.omega_c_rad_s.copy(), acc.weight
        for key, v in params.items():
            k = LoopParameter(key)
            if k is LoopParameter.ACCELERATION_DELTA_ZETA:
                d_a = np.full(n, v) / acc.wave.zeta
            elif k is LoopParameter.ACCELERATION_OMEGA_C:
                wc_a = np.full(n, v)
            elif k is LoopParameter.ACCELERATION_WEIGHT:
                w_a = np.full(n, v)
        out = replace(out, acceleration=replace(acc, notch=NotchSpec(d_a, wc_a), weight=w_a))
    return out


#: how many feasible points (best first) step 3 certifies before it gives up
MAX_CERTIFY = 10


def _hinf(ch) -> float:
    return float(hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value)


def position_gains(design: ObserverDesign, w: np.ndarray) -> np.ndarray:
    """|y_i -> i^(j w)| for i = x, y, psi (rows) at the frequencies ``w``: a sweep of the
    observer's state space (:meth:`~dpdesign.observer.model.ObserverSystem.response`)."""
    return np.array([np.abs(design.system.response(i, o, w)) for i, o in POSITION_CHANNELS])


def acceleration_gains(design: ObserverDesign, w: np.ndarray) -> np.ndarray:
    """|y_a -> a^(j w)| for each measured acceleration (rows; none: an empty array)."""
    names = [n[2:] for n in design.system.inputs if n.startswith("y_") and n.endswith("dot")]
    return np.array([np.abs(design.system.response(f"y_{n}", f"{n}_hat", w)) for n in names]).reshape(len(names),
                                                                                                     np.size(w))


def measurement_error_column(loop, obs, inp: str) -> np.ndarray:
    """Input column of an additive error of the measurement ``inp`` (an observer input) in the
    loop of :func:`~dpdesign.control.outputfeedback.output_feedback_loop`, states
    [eta, nu, z, xi, a_f]: the error enters the observer's state equation through its column of
    B_o and, where D_o feeds it through to eta^ or nu'^, the integrator xi' = eta^ and the
    filter.  Refused when D_o feeds it into eta^ or nu^ (then it would reach tau directly)."""
    j = list(obs.inputs).index(inp)
    outs = list(obs.outputs)
    rows = {k: [outs.index(n) for n in names] for k, names in
            (("eta", ("x_hat", "y_hat", "psi_hat")), ("nu", ("u_hat", "v_hat", "r_hat")))}
    if np.any(obs.D[rows["eta"] + rows["nu"], j] != 0):
        raise ValueError(f"observer '{obs.name}' feeds {inp} through to eta^ or nu^: the error column needs "
                         "the algebraic loop of output_feedback_loop")
    nz = obs.A.shape[0]
    b = np.zeros(loop.n)
    b[6:6 + nz] = obs.B[:, j]
    return b


def acceleration_error_gain(loop, obs) -> float:
    """(C6): the largest ||e_a -> eta_i||_inf over the measured accelerations (a = u', v', r' of DOF i)."""
    dof = {"y_udot": 0, "y_vdot": 1, "y_rdot": 2}
    out = 0.0
    for inp, i in dof.items():
        if inp not in obs.inputs:
            continue
        C = np.zeros((1, loop.n))
        C[0, i] = 1.0
        out = max(out, float(hinf_hamiltonian(loop.A, measurement_error_column(loop, obs, inp)[:, None], C,
                                              np.zeros((1, 1))).value))
    return out


def thrust_noise(loop, obs) -> float:
    """(C7): the largest H2 norm from white noise on y_x (y_y) to tau1 (tau2) in the loop."""
    out = 0.0
    for inp, i in (("y_x", 0), ("y_y", 1)):
        b = measurement_error_column(loop, obs, inp)
        out = max(out, float(h2(loop.A, b[:, None], loop.K_tau[i:i + 1], np.zeros((1, 1)))))
    return out


def evaluate(spec: LoopObserverSpec, params: dict[str, float],
             stage: str = "grid") -> tuple[LoopPoint, ObserverDesign | None]:
    """Design the observer at ``params`` and check (C1)-(C3) and the (C4) screen; the cost is
    computed for every point whose loops are stable (so infeasible points still show on the
    trade-off plots)."""
    t = spec.targets
    params = {k: float(v) for k, v in params.items()}
    try:
        design = design_observer(observer_spec_at(spec.observer, params))
    except (ValueError, InfeasibleError):
        return LoopPoint(params, PointStatus.INVALID, float("inf"), stage=stage), None
    A = design.system.A
    if np.max(np.linalg.eigvals(A).real) >= 0:
        return LoopPoint(params, PointStatus.UNSTABLE, float("inf"), stage=stage), design
    obs = observer_matrices_from_system(design.system, spec.name)
    peaks = {}
    err = noise = 0.0
    for g in spec.laws:
        loop = output_feedback_loop(g, obs)
        if loop.max_real_pole >= 0:
            return LoopPoint(params, PointStatus.UNSTABLE, float("inf"), stage=stage), design
        peaks[g.name] = _hinf(loop.channel(0, "x"))
        if t.acceleration_error_gain_max is not None:
            err = max(err, acceleration_error_gain(loop, obs))
        if t.thrust_noise_max is not None:
            noise = max(noise, thrust_noise(loop, obs))
    cost = max(peaks.values())
    w0 = float(spec.observer.position.wave.omega0_rad_s[0])
    w_lf = np.logspace(np.log10(w0) - 5.0, np.log10(t.lf_band_fraction * w0), 240)
    lf = float(np.max(position_gains(design, w_lf)))
    depth = float(np.max(position_gains(design, np.array([w0]))))
    w_band = np.linspace(t.wave_band[0] * w0, t.wave_band[1] * w0, 200)
    ag = acceleration_gains(design, w_band)
    leak = float(np.max(ag)) if ag.size else float("nan")
    checks = [(PointStatus.LF_GAIN, lf, t.lf_gain_max), (PointStatus.NOTCH, depth, t.notch_depth_max)]
    if t.acceleration_leak_max is not None and ag.size:
        checks.append((PointStatus.ACCELERATION_LEAK, leak, t.acceleration_leak_max))
    if t.acceleration_error_gain_max is not None:
        checks.append((PointStatus.ACCELERATION_ERROR, err, t.acceleration_error_gain_max))
    if t.thrust_noise_max is not None:
        checks.append((PointStatus.THRUST_NOISE, noise, t.thrust_noise_max))
    broken = [c for c in checks if c[1] > c[2]]
    violation = float(sum(v / b - 1.0 for _, v, b in broken))
    status = broken[0][0] if broken else PointStatus.FEASIBLE
    r = target_rate(spec)
    S = design.system.S_z
    if max(np.max(np.linalg.eigvals(A + r * S).real), np.max(np.linalg.eigvals(A - r * S).real)) >= 0:
        violation += 1.0
        status = PointStatus.RMAX_SCREEN if not broken else status
    return LoopPoint(params, status, cost, peaks, lf, depth, stage=stage, acceleration_leak=leak,
                     acceleration_error_gain=err if t.acceleration_error_gain_max is not None else float("nan"),
                     thrust_noise=noise if t.thrust_noise_max is not None else float("nan"),
                     violation=violation), design


# --------------------------------------------------------------------------- the search
def _to_param(k: LoopParameter, box: tuple[float, float], u: float) -> float:
    lo, hi = box
    if k.log_scale:
        return float(np.exp(np.log(lo) + u * (np.log(hi) - np.log(lo))))
    return float(lo + u * (hi - lo))


def _params(keys: list[LoopParameter], box, u: np.ndarray) -> dict[str, float]:
    return {k.value: _to_param(k, box[k], float(uk)) for k, uk in zip(keys, u)}


def _rank(p: LoopPoint) -> tuple[int, float]:
    """Feasible points by cost, then infeasible ones by violation, then the rest (step 2)."""
    if p.feasible:
        return (0, p.cost)
    if np.isfinite(p.violation):
        return (1, p.violation)
    return (2, 0.0)


#: a point replaces the incumbent only if it is better by this relative margin (step 2), 1000 x
#: the tolerance of the H-inf norms that make the cost (:func:`~dpdesign.certify.norms.hinf_hamiltonian`,
#: rtol 1e-9): a smaller difference is a tie and the incumbent is kept, so that the search takes
#: the same path on every machine, whatever the last bits of its BLAS kernel (an AVX512 and an
#: AVX2 OpenBLAS round the norms differently, and a strict ``<`` followed those bits).
IMPROVEMENT_RTOL = 1e-6


def _better(a: LoopPoint, b: LoopPoint | None) -> bool:
    """``a`` ranks before ``b`` (:func:`_rank`) by more than :data:`IMPROVEMENT_RTOL` of ``b``'s
    cost or violation."""
    ra = _rank(a)
    if ra[0] == 2:
        return False
    if b is None:
        return True
    rb = _rank(b)
    if ra[0] != rb[0]:
        return ra[0] < rb[0]
    return ra[1] < rb[1] - IMPROVEMENT_RTOL * abs(rb[1])


def _screened(spec: LoopObserverSpec, p: LoopPoint, design: ObserverDesign | None,
              best: LoopPoint | None) -> LoopPoint:
    """A candidate that would improve the incumbent, with its coarse certified r_max (C4)."""
    if not p.feasible or not _better(p, best) or design is None:
        return p
    try:
        r = observer_rmax(design.system, spec.targets.screen_rtol)
    except InfeasibleError:
        return replace(p, status=PointStatus.RMAX, violation=1.0)
    ok = r.rmax_rad_s >= target_rate(spec)
    return replace(p, status=PointStatus.FEASIBLE if ok else PointStatus.RMAX, rmax_deg_s=r.rmax_deg_s,
                   violation=0.0 if ok else 1.0 - r.rmax_rad_s / target_rate(spec))


def loop_search(spec: LoopObserverSpec) -> tuple[list[LoopPoint], LoopPoint | None]:
    """Steps 1-2 of the module docstring: every evaluated point (in order) and the best
    (feasible if any was found, else None)."""
    t = spec.targets
    keys = list(t.box)
    points: list[LoopPoint] = []
    best, best_u = None, None
    levels = [0.5] if t.grid_points == 1 else list(np.linspace(0.0, 1.0, t.grid_points))
    for u in itertools.product(levels, repeat=len(keys)):
        p, design = evaluate(spec, _params(keys, t.box, np.array(u)), "grid")
        p = _screened(spec, p, design, best)
        points.append(p)
        if _better(p, best):
            best, best_u = p, np.array(u, dtype=float)
    if best is None:
        return points, None
    h, moves = 0.25 if t.grid_points <= 1 else 0.5 / (t.grid_points - 1), 0
    seen = {tuple(np.round(best_u, 12))}
    while h >= t.step_min and moves < t.local_iterations:
        moved = False
        for i, sgn in itertools.product(range(len(keys)), (1.0, -1.0)):
            u = best_u.copy()
            u[i] = float(np.clip(u[i] + sgn * h, 0.0, 1.0))
            key = tuple(np.round(u, 12))
            if key in seen:
                continue
            seen.add(key)
            p, design = evaluate(spec, _params(keys, t.box, u), "local")
            p = _screened(spec, p, design, best)
            points.append(p)
            if _better(p, best):
                best, best_u, moved = p, u, True
                moves += 1
                break
        if not moved:
            h *= 0.5
    return points, best if best.feasible else None


def _certify(spec: LoopObserverSpec, p: LoopPoint, rtol: float) -> tuple[ObserverDesign, RmaxResult]:
    design = design_observer(observer_spec_at(spec.observer, p.params))
    return design, observer_rmax(design.system, rtol)


def tradeoff_sweep(spec: LoopObserverSpec, chosen: LoopPoint) -> list[LoopPoint]:
    """Step 4: the position notch width over its box (or, when it is not searched, around the
    chosen value by factors 1/2..2), the other parameters at ``chosen``; each point certified."""
    t = spec.targets
    key = LoopParameter.POSITION_DELTA_ZETA
    if key in t.box:
        lo, hi = t.box[key]
    else:
        dz = float(spec.observer.position.notch.delta[0] * spec.observer.position.wave.zeta[0])
        lo, hi = dz / 2, dz * 2
    out = []
    for v in np.exp(np.linspace(np.log(lo), np.log(hi), t.tradeoff_points)):
        p, design = evaluate(spec, {**chosen.params, key.value: float(v)}, "tradeoff")
        r = None
        if design is not None and p.status not in (PointStatus.INVALID, PointStatus.UNSTABLE):
            try:
                r = observer_rmax(design.system, t.tradeoff_rtol).rmax_deg_s
            except InfeasibleError:
                r = None
        out.append(replace(p, rmax_deg_s=r))
    return out


def tau1_peaks(spec: LoopObserverSpec, design: ObserverDesign) -> dict[str, float]:
    """In-loop ||w1 -> tau1||_inf per controller at the chosen observer (reported, not a constraint)."""
    obs = observer_matrices_from_system(design.system, spec.name)
    return {g.name: _hinf(output_feedback_loop(g, obs).channel(0, "tau1")) for g in spec.laws}


def design_loop_observer(spec: LoopObserverSpec, tradeoff: bool = True) -> LoopDesignResult:
    """The method of the module docstring; raises nothing for an infeasible box (the outcome says
    so, and the caller refuses to write a gain file)."""
    points, best = loop_search(spec)
    if best is None:
        return LoopDesignResult(spec, LoopOutcome.NO_FEASIBLE, None, None, None, points, [])
    r_target = target_rate(spec)
    # the search's incumbent first (the feasible points within IMPROVEMENT_RTOL of its cost are
    # ties it won by coming first), then the other feasible points, some never screened (they did
    # not improve the incumbent when met), in order of cost
    others = sorted((q for q in points if q.feasible and q is not best), key=lambda q: q.cost)
    for p in [best, *others][:MAX_CERTIFY]:
        design, rm = _certify(spec, p, spec.observer.rmax_rtol)
        if rm.rmax_rad_s >= r_target:
            chosen = replace(p, rmax_deg_s=rm.rmax_deg_s)
            sweep = tradeoff_sweep(spec, chosen) if tradeoff else []
            return LoopDesignResult(spec, LoopOutcome.CERTIFIED, chosen, design, rm, points, sweep,
                                    tau1_peaks(spec, design))
    return LoopDesignResult(spec, LoopOutcome.NOT_CERTIFIED, None, None, None, points, [])
