"""The one simulator kernel: B closed loops of one vessel and one design advanced together,
every block on arrays of shape (B,) per component (each row contiguous), so that Python's
per-step overhead is paid once per batch.  The single run (:func:`dpdesign.sim.loop.simulate`)
is B = 1 with every series recorded; a capability campaign
(:func:`dpdesign.sim.batch.simulate_batch`) is B runs with the metrics accumulated per window.

Blocks, in the order of one base step k (h = ``timing.step_s``):

* environment -- wave-frequency motion, elevation zeta and Newman's drift force
  (:class:`~dpdesign.modelling.environment.SeaBatch`, computed per window of :data:`WINDOW`
  steps from the seeds; they do not depend on the vessel's response), current (2.69)-(2.70)
  and wind;
* plant -- (2.63)-(2.72) integrated by classical RK4 (:class:`~dpdesign.modelling.plant.PlantDynamics`)
  with the thruster force, the drift force and the current held over each step (the plant is
  smooth and non-stiff: |lambda h| < 0.03 at h = 0.05 s for Cybership II);
* sensors -- position reference and IMU with the gravity compensator (3.15)-(3.29)
  (:mod:`.sensors`), noise from ``default_rng([seed, 0x5E45])`` per run;
* estimator -- :mod:`.estimators` (perfect, or the linear observer of 4.4 with its FOH/ZOH
  discretisation), every base step, in two phases around the controller;
* controller -- (5.16)-(5.17), (5.44) or the backstepping law (5.76)-(5.78) (:mod:`.controller`),
  every ``control_every`` steps (zero-order hold);
* actuation -- an actuator bank (:mod:`.actuation`): ``command`` at the control steps,
  ``track`` and ``tau`` every step.

Recording: ``record="all"`` keeps every column of :data:`SERIES` plus the bank's columns on
the whole grid (the single run), ``"table"`` the Table 6.3 signals and the bank's columns,
``"none"`` nothing of length n.  Metrics are accumulated per window over the analysed part
(mean and M2 combined by Chan's pairwise update): the Table 6.3 indicators, the power and
energy of 7.4.2 and the capability quantities (position footprint, heading error, thrust
utilisation and saturation from the bank's :meth:`capability`).

Backend (:mod:`dpdesign.core.backend`): with B > 1 every state component is an array (B,);
with B = 1 the blocks run the same code on Python floats (numpy's per-call overhead on (1,)
arrays would dominate a single run), the matrix products on (k, 1) arrays.

A run whose demand or state stops being finite has diverged at t_k: it is restarted at rest
so that it does not disturb the other runs, its metrics are not reported, and its recorded
rows end at the divergence.  When no run is left the loop stops.  Floating-point overflow in a
diverging run is expected and not reported as a numpy warning.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from dpdesign.allocation.force import AllocationSettings
from dpdesign.control.law import ControlLaw
from dpdesign.control.reference import reference_trajectory
from dpdesign.core.backend import ARRAYS, backend
from dpdesign.core.errors import GainFileError
from dpdesign.modelling.environment import SeaBatch
from dpdesign.modelling.plant import PlantDynamics, plant_model
from dpdesign.modelling.waves import no_waves, wave_components
from dpdesign.sim.actuation import IdealActuation, RudderAllocation
from dpdesign.sim.controller import make_controller
from dpdesign.sim.estimators import LinearObserverEstimator, PerfectEstimator
from dpdesign.sim.failures import FailureEvent
from dpdesign.sim.metrics import TABLE_SIGNALS
from dpdesign.sim.scenario import Scenario
from dpdesign.sim.sensors import Imu, NoiseStreams, PositionSensor
from dpdesign.sim.thrust_actuation import ThrustLevelActuation, thrust_level_vessel

#: steps per window of the environment, the noise streams and the metric accumulators
WINDOW = 4096
#: the timed blocks (s of wall time each, in a run's ``timings``)
BLOCKS = ("environment", "sensors", "estimator", "controller", "allocation", "thrusters", "plant", "logging")
#: the series of a fully recorded run (then the actuator bank's columns)
SERIES = ("zeta", "x", "y", "psi", "x_lf", "y_lf", "psi_lf", "u", "v", "r", "udot", "vdot", "rdot",
          "x_hat", "y_hat", "psi_hat", "u_hat", "v_hat", "r_hat", "udot_hat", "vdot_hat", "rdot_hat",
          "x_d", "y_d", "psi_d", "tau_c_surge", "tau_c_sway", "tau_c_yaw", "tau_surge", "tau_sway", "tau_yaw",
          "drift_surge", "drift_sway", "drift_yaw", "acc_x_meas", "acc_y_meas", "r_meas")


class RunStatus(str, Enum):
    """How a run ended."""

    OK = "ok"
    DIVERGED = "diverged"
    #: the low-frequency position left ``lost_offset_m`` of the set-point (the run was stopped)
    LOST = "lost"
    #: the simulation raised (a campaign records it and goes on)
    FAILED = "failed"


@dataclass(frozen=True)
class BatchMember:
    """One run of a batch: its scenario (only the swept sections may differ) and seed."""

    scenario: Scenario
    seed: int


@dataclass(frozen=True)
class KernelRun:
    """One run's outcome: status, time of divergence or loss (s, or None), the accumulated sums
    over the analysed window (see :class:`KernelResult`), the recorded series (or None)."""

    seed: int
    status: RunStatus
    diverged_at_s: float | None
    columns: dict[str, np.ndarray] | None


@dataclass(frozen=True)
class KernelResult:
    """The runs, the grid, the bank's names, and per run b the analysed-window statistics:
    ``mean``, ``std``, ``rms`` (len(TABLE_SIGNALS), B), ``peak_power``, ``energy`` (p, B),
    ``off_max`` (m), ``head_max`` (rad), ``util_peak``, ``util_mean``, ``sat_fraction`` (B,);
    ``t_window`` the analysed time span; timings per block (s); meta."""

    runs: tuple[KernelRun, ...]
    t: np.ndarray
    thrusters: tuple[str, ...]
    stats: dict[str, np.ndarray]
    t_window: tuple[float, float]
    timings: dict[str, float]
    wall_s: float
    n_steps: int
    step_s: float
    meta: dict = field(default_factory=dict)


def check_gains_match(scn: Scenario, gf: ControlLaw, rtol: float = 1e-6) -> None:
    """Refuse a gain file whose design model (M, D) is not the scenario vessel's (GainFileError)."""
    v = scn.vessel
    for key, mine, theirs in (("vessel.M", v.M, gf.M), ("vessel.D", v.D, gf.D)):
        if theirs.shape != mine.shape or not np.allclose(theirs, mine, rtol=rtol, atol=rtol * np.max(np.abs(mine))):
            raise GainFileError(str(gf.path), key,
                                f"the design model of the scenario's vessel {v.name!r} ({v.source}): "
                                f"{np.round(mine, 6).tolist()}", f"{np.round(theirs, 6).tolist()}")


def sea_inputs(scn: Scenario, seed: int):
    """The wave components of ``seed`` (drawn from ``default_rng([seed, 0x5EA])``), the response,
    the wave direction and the drift coefficient: the scenario's ``drift``, else the vessel's
    wave-drift table at the wave direction (``environment.wave_drift``), else none."""
    rng = np.random.default_rng([seed, 0x5EA])
    w = scn.waves
    comp = wave_components(w.sea, rng, w.n_components) if w.sea is not None else no_waves()
    beta = w.sea.direction_rad if w.sea is not None else 0.0
    drift = scn.drift
    env = scn.vessel.environment
    if drift is None and w.sea is not None and env is not None and env.wave_drift is not None:
        drift = env.wave_drift.coefficient(float(np.rad2deg(beta)))   # the vessel's table at this direction
    return comp, w.response, beta, drift


def make_estimator(scn: Scenario):
    """The scenario's estimator (:mod:`.estimators`)."""
    if scn.estimator.kind == "perfect":
        return PerfectEstimator()
    if scn.estimator.observer is None:   # parsed, not designed: the pipeline's reader designs it
        raise ValueError(f"the observer of {scn.estimator.observer_spec} is not designed: read the scenario with "
                         "dpdesign.pipeline.inputs.read_scenario (the files reader only parses the spec)")
    return LinearObserverEstimator(scn.estimator.observer, scn.step_s)


def make_actuation(scn: Scenario, alpha_max_deg: float | None, B: int = 1,
                   events: list[tuple[FailureEvent, ...]] | None = None, xp=ARRAYS):
    """The scenario's actuator bank for B runs (:mod:`.actuation`) with backend ``xp``: ideal, the
    chapter-7 rudder allocation, or (a vessel whose thrusters are all thrust-level devices) the
    constrained allocation of :mod:`.thrust_actuation` with each run's failure ``events`` (default:
    the scenario's for every run; this bank works on (p, B) arrays whatever ``xp``)."""
    a = scn.allocation
    if a.kind == "ideal":
        return IdealActuation(B)
    if thrust_level_vessel(scn.vessel):
        ev = events if events is not None else [scn.events] * B
        return ThrustLevelActuation(scn.vessel, scn.step_s, scn.step_s * scn.timing.control_every, B, ev)
    settings = AllocationSettings(alpha_max_deg=alpha_max_deg, layout=a.layout, r_o_N=(a.r_o_mN * 1e-3, 0.0))
    return RudderAllocation(scn.vessel, settings, a.rate_limits, B, xp)


class _Accumulator:
    """Mean, M2 and sum of squares per (signal, run) over consecutive windows
    (Chan et al.'s pairwise update of the mean and M2)."""

    def __init__(self, nsig: int, B: int):
        self.n = 0
        self.mean = np.zeros((nsig, B))
        self.m2 = np.zeros((nsig, B))
        self.sq = np.zeros((nsig, B))

    def add(self, y: np.ndarray) -> None:       # y: (m, nsig, B)
        m = y.shape[0]
        if m == 0:
            return
        mb = np.mean(y, axis=0)
        m2b = np.sum((y - mb[None]) ** 2, axis=0)
        n = self.n + m
        delta = mb - self.mean
        self.mean = self.mean + delta * (m / n)
        self.m2 = self.m2 + m2b + delta * delta * (self.n * m / n)
        self.sq = self.sq + np.sum(y * y, axis=0)
        self.n = n


def run_kernel(members: list[BatchMember], law: ControlLaw, alpha_max_deg: float | None = None,
               record: str = "none", progress: Callable[[float], None] | None = None,
               lost_offset_m: float | None = None, estimator=None, actuation=None) -> KernelResult:
    """Run the members together (module docstring).  ``members`` must share everything but the
    swept sections (checked by the callers); ``estimator`` and ``actuation`` override the
    scenario's (initialised here for B runs; nothing passed in is mutated otherwise)."""
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # a diverging run is detected
        return _run(members, law, alpha_max_deg, record, progress, lost_offset_m, estimator, actuation)


def _run(members, law, alpha_max_deg, record, progress, lost_offset_m, estimator, actuation) -> KernelResult:
    wall0 = time.perf_counter()
    clock = time.perf_counter
    timings = dict.fromkeys(BLOCKS, 0.0)
    scn = members[0].scenario
    B = len(members)
    xp = backend(B)
    h, n = scn.step_s, scn.n_steps
    t = np.arange(n + 1) * h
    c0 = clock()
    ref = reference_trajectory(scn.reference.setpoints, scn.reference.cor_m, t)
    eta_d, nu_d, nud_d = ref.eta_d, ref.nu_d, ref.nud_d
    items = [sea_inputs(m.scenario, m.seed) for m in members]
    sea = SeaBatch([i[0] for i in items], [i[1] for i in items], [i[2] for i in items], [i[3] for i in items], h)
    streams = NoiseStreams([m.seed for m in members], n + 1, WINDOW)
    pos_sensor = PositionSensor(scn.sensors.position, h, xp)
    imu = Imu(scn.sensors.imu, h, B, xp)
    timings["environment"] += clock() - c0
    plant = PlantDynamics(plant_model(scn.vessel, scn.plant.kind, scn.plant.nonlinear, scn.plant.coriolis), xp)
    est = estimator if estimator is not None else make_estimator(scn)
    est.initialise(eta_d[0], B, xp)
    act = actuation if actuation is not None else make_actuation(scn, alpha_max_deg, B,
                                                                 [m.scenario.events for m in members], xp)
    inflow = getattr(act, "inflow", None)      # banks with speed-dependent thrust losses
    ctrl = make_controller(law, h * scn.timing.control_every, scn.controller.feedforward, B, xp)
    thr = tuple(act.names)
    p = len(thr)
    cur_v = np.array([m.scenario.current.speed_m_s for m in members])
    cur_b = xp.unbatch(np.array([m.scenario.current.direction_rad for m in members]))
    has_cur = bool(np.any(cur_v != 0))
    cur_v = xp.unbatch(cur_v)
    winds = [m.scenario.wind for m in members]
    has_wind = any(w.speed_m_s != 0.0 for w in winds)
    if has_wind:
        wk = {k: np.array([getattr(w, k) for w in winds]) for k in
              ("speed_m_s", "direction_rad", "rho_a", "A_T_m2", "A_L_m2", "length_m", "c_x", "c_y", "c_n")}
        wk["on"] = (wk["speed_m_s"] != 0.0).astype(float)
        wk = {k: xp.unbatch(v) for k, v in wk.items()}
    #: the vessel's wind-load table (coefficients over the angle the relative wind comes from), else (2.78)
    wtab = scn.vessel.environment.wind if scn.vessel.environment is not None else None
    zero = xp.full(B, 0.0)

    S = (xp.full(B, eta_d[0, 0]), xp.full(B, eta_d[0, 1]), xp.full(B, eta_d[0, 2]),
         xp.full(B, 0.0), xp.full(B, 0.0), xp.full(B, 0.0))
    S0 = tuple(np.copy(a) for a in S)      # for restarts (B > 1 only, see diverge)
    tau_applied = xp.unbatch(np.zeros((3, B)))
    tau_c = np.zeros((3, B))
    every = scn.timing.control_every
    acc_est = scn.controller.acceleration_input == "estimate"
    produced = scn.estimator.thrust_input == "produced"
    alive = np.ones(B, dtype=bool)
    div_at = np.full(B, np.nan)
    div_row = np.full(B, n + 1)            # rows kept of a diverged run
    lost = np.zeros(B, dtype=bool)
    lost_check = max(1, int(round(1.0 / h)))
    # the recorded signals: the Table 6.3 ones, the bank's, then (record="all") the other series
    bank_cols = tuple(act.columns)
    extra = tuple(s for s in SERIES if s not in TABLE_SIGNALS) if record == "all" else ()
    names = TABLE_SIGNALS + bank_cols + extra
    col = {nm: i for i, nm in enumerate(names)}
    nt, nb = len(TABLE_SIGNALS), len(bank_cols)
    full = record == "all"
    if full:      # consecutive in SERIES order
        iu, iud, ih, itc, im = col["u"], col["udot"], col["x_hat"], col["tau_c_surge"], col["acc_x_meas"]
    i0 = int(np.searchsorted(t, scn.analysis_start_s - 1e-9))
    acc = _Accumulator(nt, B)
    peak = np.zeros((p, B))
    energy = np.zeros((p, B))
    last_pw = None
    off_max, head_max = np.zeros(B), np.zeros(B)
    util_peak, util_sum, sat_n = np.zeros(B), np.zeros(B), np.zeros(B)
    series = [] if record != "none" else None
    report_every = max(1, n // 50)
    ya = np.zeros((3, B))
    nu_c = (zero, zero, zero)
    tw = (0.0, 0.0, 0.0)
    rows_done = 0

    def diverge(bad: np.ndarray, k: int, row: int, wp) -> None:
        """Record the runs ``bad`` as diverged at t_k (rows before ``row`` kept) and restart them at rest."""
        new = alive & bad
        div_at[new] = k * h
        div_row[new] = row
        alive[new] = False
        if not alive.any():           # the loop stops: nothing to restart (always so with B = 1)
            return
        dead = np.flatnonzero(bad)
        for a, a0 in zip(S, S0):
            a[dead] = a0[dead]
        tau_applied[:, dead] = 0.0
        est.reset(dead)
        ctrl.reset(dead)
        act.reset(dead)
        imu.reset(dead, wp[3], wp[4])

    stop = False
    for k0 in range(0, n + 1, WINDOW):
        c0 = clock()
        k1 = min(n + 1, k0 + WINDOW)
        m = k1 - k0
        zw, wpos, wvel, wacc, fdw = sea.window(t[k0:k1])
        wpr, wvr, war, fdr = xp.unbatch(wpos), xp.unbatch(wvel), xp.unbatch(wacc), xp.unbatch(fdw)
        pos_sensor.load(streams.window(0, m))
        imu.load(streams.window(1, m), streams.window(2, m))
        rec = np.empty((m, len(names), B))
        if full:
            rec[:, col["zeta"]] = zw
            for i, nm in enumerate(("x_d", "y_d", "psi_d")):
                rec[:, col[nm]] = eta_d[k0:k1, i, None]
            for i, nm in enumerate(("drift_surge", "drift_sway", "drift_yaw")):
                rec[:, col[nm]] = fdw[:, i]
        timings["environment"] += clock() - c0
        for j in range(m):
            c1 = clock()
            k = k0 + j
            psi = S[2]
            if has_cur:
                nu_c = (cur_v * xp.cos(cur_b - psi), cur_v * xp.sin(cur_b - psi), zero)
            if has_wind:
                ur = wk["speed_m_s"] * xp.cos(wk["direction_rad"] - psi) - S[3]
                vr = wk["speed_m_s"] * xp.sin(wk["direction_rad"] - psi) - S[4]
                g = xp.arctan2(vr, ur)
                if wtab is None:
                    q = 0.5 * wk["rho_a"] * (ur * ur + vr * vr) * wk["on"]
                    tw = (q * wk["c_x"] * xp.cos(g) * wk["A_T_m2"], q * wk["c_y"] * xp.sin(g) * wk["A_L_m2"],
                          q * wk["c_n"] * xp.sin(2.0 * g) * wk["A_L_m2"] * wk["length_m"])
                else:                                  # table over the angle the wind comes FROM
                    q = 0.5 * wtab.density_kg_m3 * (ur * ur + vr * vr) * wk["on"]
                    c = np.asarray(wtab.coefficients(np.rad2deg(g) + 180.0))   # (3,) of a float, (B, 3)
                    c = c.tolist() if c.ndim == 1 else c.T
                    tw = (q * wtab.frontal_area_m2 * c[0], q * wtab.lateral_area_m2 * c[1],
                          q * wtab.lateral_area_m2 * wtab.length_m * c[2])
            fk = fdr[j]
            tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
            d = plant.derivative(S, tau_env, nu_c)
            nud = d[3:]
            # total motion = LF + WF (body-axis WF displacement rotated to Earth)
            cp, sp = xp.cos(psi), xp.sin(psi)
            wp, wv, wa = wpr[j], wvr[j], war[j]
            eta_t = (S[0] + cp * wp[0] - sp * wp[1], S[1] + sp * wp[0] + cp * wp[1], S[2] + wp[2])
            y_eta = pos_sensor.measure(k, j, eta_t)
            ax, ay, r_m = imu.measure(k, j, nud[0] + wa[0], nud[1] + wa[1], S[3] + wv[0], S[4] + wv[1],
                                      S[5] + wv[2], wp[3], wp[4])
            c2 = clock()
            eta_h, nu_h = est.estimate(k, y_eta, (ax, ay), r_m, (S, nud))
            c3 = clock()
            timings["sensors"] += c2 - c1
            timings["estimator"] += c3 - c2
            control = k % every == 0
            if control:
                tau_c = ctrl.output(eta_h, nu_h, eta_d[k], nu_d[k], nud_d[k])
                if not alive.all():
                    tau_c[:, ~alive] = 0.0
                fin = np.isfinite(tau_c[0] + tau_c[1] + tau_c[2])
                if not fin.all():                  # non-finite before the state is: diverged now
                    diverge(~fin, k, k, wp)
                    tau_c[:, ~fin] = 0.0
                    if not alive.any():
                        rows_done, stop = k, True
                        break
                c4 = clock()
                act.command(tau_c, k)
                c5 = clock()
                timings["controller"] += c4 - c3
                timings["allocation"] += c5 - c4
                c3 = c5
            r = rec[j]
            for i, v in enumerate(act.record().values()):     # actuator state at t_k
                r[nt + i] = v
            if k < n:
                act.track(h)
            if inflow is not None:
                inflow(S[3] - nu_c[0])                        # speed through the water
            tau_bank = act.tau()                              # the thrust over [t_k, t_k+1)
            tau_applied = xp.unbatch(tau_bank)
            c4 = clock()
            timings["thrusters"] += c4 - c3
            # the observer is propagated with the force of [t_k, t_k+1): commanded or produced
            nud_h = est.propagate(tau_bank if produced else tau_c)
            c5 = clock()
            timings["estimator"] += c5 - c4
            if control:
                ya = nud_h if acc_est else xp.batch([ax, ay, zero])
                ctrl.advance(ya)
            c3 = clock()
            timings["controller"] += c3 - c5
            r[0], r[1], r[2] = eta_t
            r[3], r[4], r[5] = S[0], S[1], S[2]
            r[6], r[7], r[8] = tau_applied
            if full:
                r[iu], r[iu + 1], r[iu + 2] = S[3], S[4], S[5]
                r[iud], r[iud + 1], r[iud + 2] = nud
                r[ih], r[ih + 1], r[ih + 2] = eta_h
                r[ih + 3:ih + 6] = nu_h
                r[ih + 6:ih + 9] = nud_h
                r[itc:itc + 3] = tau_c
                r[im], r[im + 1], r[im + 2] = ax, ay, r_m
            c6 = clock()
            timings["logging"] += c6 - c3
            if k == n:
                break
            tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
            S = plant.step(S, tau_env, nu_c, h)
            timings["plant"] += clock() - c6
            if progress is not None and k % report_every == 0:
                progress(k / n)
            fin = np.isfinite(S[0] + S[1] + S[2] + S[3] + S[4] + S[5])
            if not fin.all():
                diverge(~fin, k, k + 1, wp)
                if not alive.any():
                    rows_done, stop = k + 1, True
                    break
            if lost_offset_m is not None and k % lost_check == 0:
                far = np.hypot(S[0] - eta_d[k + 1, 0], S[1] - eta_d[k + 1, 1]) > lost_offset_m
                far &= alive
                if far.any():
                    div_at[far] = (k + 1) * h
                    alive[far] = False
                    lost[far] = True
                    if not alive.any():
                        rows_done, stop = k + 1, True
                        break
        c6 = clock()
        got = rows_done - k0 if stop else m
        if series is not None:
            series.append(rec[:got] if full else rec[:got, :nt + nb].copy())
        # the analysed part of this window
        a = max(0, i0 - k0)
        if a < got:
            y = rec[a:got, :nt]
            acc.add(y)
            tk = t[k0 + a:k0 + got]
            dx, dy = y[:, 0] - eta_d[k0 + a:k0 + got, 0, None], y[:, 1] - eta_d[k0 + a:k0 + got, 1, None]
            off_max = np.maximum(off_max, np.max(np.sqrt(dx * dx + dy * dy), axis=0))
            de = (y[:, 2] - eta_d[k0 + a:k0 + got, 2, None] + math.pi) % (2.0 * math.pi) - math.pi
            head_max = np.maximum(head_max, np.max(np.abs(de), axis=0))
            if p:
                win = {nm: rec[a:got, nt + i] for i, nm in enumerate(bank_cols)}
                pw = act.power(win)
                peak = np.maximum(peak, np.max(pw, axis=0))
                if last_pw is not None:
                    energy += 0.5 * (pw[0] + last_pw[1]) * (tk[0] - last_pw[0])
                energy += np.sum(0.5 * (pw[1:] + pw[:-1]) * np.diff(tk)[:, None, None], axis=0)
                last_pw = (tk[-1], pw[-1])
                util, sat = act.capability(win)
                ut = np.max(util, axis=1)
                util_peak = np.maximum(util_peak, np.max(ut, axis=0))
                util_sum += np.sum(ut, axis=0)
                sat_n += np.sum(np.any(sat, axis=1), axis=0)
        timings["logging"] += clock() - c6
        if stop:
            break
    cnt = acc.n
    std = np.sqrt(acc.m2 / (cnt - 1)) if cnt > 1 else np.zeros_like(acc.m2)
    rms = np.sqrt(acc.sq / cnt) if cnt else np.zeros_like(acc.sq)
    allrec = np.concatenate(series, axis=0) if series is not None else None
    runs = []
    for b, mem in enumerate(members):
        cols = None
        if allrec is not None:
            keep = int(min(div_row[b], allrec.shape[0])) if not alive[b] and not lost[b] else allrec.shape[0]
            cols = {nm: allrec[:keep, i, b].copy() for i, nm in enumerate(names[:allrec.shape[1]])}
            if full:
                cols = {nm: cols[nm] for nm in SERIES + bank_cols}
        status = RunStatus.OK if alive[b] else (RunStatus.LOST if lost[b] else RunStatus.DIVERGED)
        runs.append(KernelRun(mem.seed, status, None if alive[b] else float(div_at[b]), cols))
    stats = {"mean": acc.mean, "std": std, "rms": rms, "peak_power": peak, "energy": energy,
             "off_max": off_max, "head_max": head_max, "util_peak": util_peak,
             "util_mean": util_sum / cnt if (p and cnt) else np.zeros(B),
             "sat_fraction": sat_n / cnt if (p and cnt) else np.zeros(B)}
    meta = {"estimator": getattr(est, "name", type(est).__name__), **act.meta(), "batch": B,
            "plant": scn.plant.kind, "control_period_s": h * every}
    return KernelResult(tuple(runs), t, thr, stats, (float(t[min(i0, n)]), float(t[-1])), timings,
                        time.perf_counter() - wall0, n, h, meta)
