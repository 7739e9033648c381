"""The closed loop: plant, environment, sensors, estimator, controller, allocation, thrusters.

Time stepping (base step h = ``timing.step_s``, default 0.05 s for Cybership II):

* The wave-frequency motion, the elevation zeta and Newman's drift force are computed on the
  whole time grid before the loop (vectorised, from the seed); they do not depend on the
  vessel's response (station keeping at fixed heading).
* The low-frequency plant (:mod:`dpdesign.modelling.plant`) is integrated by classical RK4 with the thruster
  force, the drift force and the current held over each step.  RK4 is chosen because the
  plant is smooth and non-stiff: its open-loop eigenvalues are below 0.5 1/s in magnitude
  (d/m of Table E.1 and of the identified model at DP speeds), so at h = 0.05 s |lambda h|
  < 0.03 and the local error, O((lambda h)^5), is far below any sensor noise; the fast
  wave-frequency content never passes through the integrator.  The closed loop's fastest
  poles (about 6 rad/s) matter for the controller's sampling, not for the integrator,
  because tau is held between control updates exactly as a digital controller holds it.
* The IMU and the estimator run every base step, the position reference at its own rate,
  the controller and the allocation every ``control_every`` steps (zero-order hold).
* Every recorded series is preallocated (``n_steps + 1`` rows); nothing grows in the loop.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from dpdesign.allocation.force import AllocationSettings
from dpdesign.control.law import ControlLaw
from dpdesign.control.reference import reference_trajectory
from dpdesign.core.errors import GainFileError
from dpdesign.modelling.environment import SeaBatch
from dpdesign.modelling.plant import PlantDynamics, current_body, plant_model
from dpdesign.modelling.waves import WaveMotion, no_waves, wave_components
from dpdesign.sim.actuation import AllocatedActuation, IdealActuation
from dpdesign.sim.controller import make_controller
from dpdesign.sim.estimators import Estimator, LinearObserverEstimator, PerfectEstimator
from dpdesign.sim.scenario import Scenario
from dpdesign.sim.sensors import Imu, PositionSensor

BLOCKS = ("environment", "sensors", "estimator", "controller", "allocation", "thrusters", "plant", "logging")


def check_gains_match(scn: Scenario, gf: ControlLaw, rtol: float = 1e-6) -> None:
    """Refuse a gain file whose design model (M, D) is not the scenario vessel's (GainFileError)."""
    v = scn.vessel
    for key, mine, theirs in (("vessel.M", v.M, gf.M), ("vessel.D", v.D, gf.D)):
        if theirs.shape != mine.shape or not np.allclose(theirs, mine, rtol=rtol, atol=rtol * np.max(np.abs(mine))):
            raise GainFileError(str(gf.path), key,
                                f"the design model of the scenario's vessel {v.name!r} ({v.source}): "
                                f"{np.round(mine, 6).tolist()}", f"{np.round(theirs, 6).tolist()}")


@dataclass(frozen=True)
class SimResult:
    """One run: time series (``columns``, each n_steps + 1 long), metadata and block timings (s)."""

    scenario: str
    design: str
    seed: int
    alpha_max_deg: float | None
    t: np.ndarray
    columns: dict[str, np.ndarray]
    thrusters: tuple[str, ...]
    timings: dict[str, float]
    n_steps: int
    step_s: float
    meta: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        a = "" if self.alpha_max_deg is None else f"-a{self.alpha_max_deg:g}"
        return f"{self.design}{a}-s{self.seed}"


def _columns(n: int, thr: tuple[str, ...]) -> dict[str, np.ndarray]:
    names = ["zeta", "x", "y", "psi", "x_lf", "y_lf", "psi_lf", "u", "v", "r", "udot", "vdot", "rdot",
             "x_hat", "y_hat", "psi_hat", "u_hat", "v_hat", "r_hat", "udot_hat", "vdot_hat", "rdot_hat",
             "x_d", "y_d", "psi_d", "tau_c_surge", "tau_c_sway", "tau_c_yaw", "tau_surge", "tau_sway", "tau_yaw",
             "drift_surge", "drift_sway", "drift_yaw", "acc_x_meas", "acc_y_meas", "r_meas"]
    names += [f"omega_{t}" for t in thr] + [f"delta_{t}" for t in thr]
    return {k: np.zeros(n) for k in names}


def sea_inputs(scn: Scenario, seed: int):
    """The wave components of ``seed`` (drawn from ``default_rng([seed, 0x5EA])``), the response,
    the wave direction and the drift coefficient of ``scn``."""
    rng = np.random.default_rng([seed, 0x5EA])
    w = scn.waves
    comp = wave_components(w.sea, rng, w.n_components) if w.sea is not None else no_waves()
    beta = w.sea.direction_rad if w.sea is not None else 0.0
    return comp, w.response, beta, scn.drift


#: steps per window of the environment (:class:`~dpdesign.modelling.environment.SeaBatch`)
ENV_WINDOW = 4096


def environment(scn: Scenario, seed: int, t: np.ndarray) -> tuple[WaveMotion, np.ndarray]:
    """WF motion with zeta and the drift force (n x 3) on the grid ``t`` for ``seed`` (the B = 1
    case of :class:`~dpdesign.modelling.environment.SeaBatch`, which the batched simulator uses)."""
    comp, resp, beta, drift = sea_inputs(scn, seed)
    sea = SeaBatch([comp], [resp], [beta], [drift], scn.step_s)
    n = t.size
    zeta, fd = np.zeros(n), np.zeros((n, 3))
    pos, vel, acc = np.zeros((n, 5)), np.zeros((n, 5)), np.zeros((n, 5))
    for k in range(0, n, ENV_WINDOW):
        z, p, v, a, f = sea.window(t[k:k + ENV_WINDOW])
        sl = slice(k, k + ENV_WINDOW)
        zeta[sl], pos[sl], vel[sl], acc[sl], fd[sl] = z[:, 0], p[..., 0], v[..., 0], a[..., 0], f[..., 0]
    return WaveMotion(t, zeta, pos, vel, acc), fd


def make_estimator(scn: Scenario) -> Estimator:
    if scn.estimator.kind == "perfect":
        return PerfectEstimator()
    return LinearObserverEstimator(scn.estimator.observer, scn.step_s)


def make_actuation(scn: Scenario, alpha_max_deg: float | None):
    a = scn.allocation
    if a.kind == "ideal":
        return IdealActuation()
    settings = AllocationSettings(alpha_max_deg=alpha_max_deg, layout=a.layout, r_o_N=(a.r_o_mN * 1e-3, 0.0))
    return AllocatedActuation(scn.vessel, settings, a.rate_limits)


def simulate(scn: Scenario, gains: ControlLaw, seed: int = 0, alpha_max_deg: float | None = None,
             progress: Callable[[float], None] | None = None, estimator=None, actuation=None) -> SimResult:
    """Run one closed loop of scenario ``scn`` with the controller of ``gains``.

    ``estimator`` and ``actuation`` override the scenario's (pluggable interfaces of
    :mod:`.estimators` and :mod:`.actuation`).  Nothing passed in is mutated.
    """
    check_gains_match(scn, gains)
    timings = dict.fromkeys(BLOCKS, 0.0)
    clock = time.perf_counter
    h, n = scn.step_s, scn.n_steps
    t = np.arange(n + 1) * h
    c0 = clock()
    wm, fd = environment(scn, seed, t)
    ref = reference_trajectory(scn.reference.setpoints, scn.reference.cor_m, t)
    rng = np.random.default_rng([seed, 0x5E45])
    pos_sensor = PositionSensor(scn.sensors.position, h, n + 1, rng)
    imu = Imu(scn.sensors.imu, h, n + 1, rng)
    timings["environment"] = clock() - c0

    plant = PlantDynamics(plant_model(scn.vessel, scn.plant.kind, scn.plant.nonlinear, scn.plant.coriolis))
    est = estimator if estimator is not None else make_estimator(scn)
    act = actuation if actuation is not None else make_actuation(scn, alpha_max_deg)
    ctrl = make_controller(gains, h * scn.timing.control_every, scn.controller.feedforward)
    thr = tuple(act.names)
    cols = _columns(n + 1, thr)
    C = cols  # local alias
    wpos, wvel, wacc = wm.pos.tolist(), wm.vel.tolist(), wm.acc.tolist()
    fdl = fd.tolist()
    C["zeta"][:] = wm.zeta
    C["drift_surge"][:], C["drift_sway"][:], C["drift_yaw"][:] = fd[:, 0], fd[:, 1], fd[:, 2]
    C["x_d"][:], C["y_d"][:], C["psi_d"][:] = ref.eta_d[:, 0], ref.eta_d[:, 1], ref.eta_d[:, 2]
    if hasattr(est, "initialise"):
        est.initialise(ref.eta_d[0])

    s = (float(ref.eta_d[0, 0]), float(ref.eta_d[0, 1]), float(ref.eta_d[0, 2]), 0.0, 0.0, 0.0)
    tau_applied = (0.0, 0.0, 0.0)
    tau_c = np.zeros(3)
    cur, wind = scn.current, scn.wind
    every = scn.timing.control_every
    acc_est = scn.controller.acceleration_input == "estimate"
    produced = scn.estimator.thrust_input == "produced"
    report_every = max(1, n // 50)
    col_t = [C[k] for k in ("x", "y", "psi")]
    col_lf = [C[k] for k in ("x_lf", "y_lf", "psi_lf", "u", "v", "r")]
    col_acc = [C[k] for k in ("udot", "vdot", "rdot")]
    col_hat = [C[k] for k in ("x_hat", "y_hat", "psi_hat", "u_hat", "v_hat", "r_hat", "udot_hat", "vdot_hat",
                              "rdot_hat")]
    col_tc = [C[k] for k in ("tau_c_surge", "tau_c_sway", "tau_c_yaw")]
    col_tau = [C[k] for k in ("tau_surge", "tau_sway", "tau_yaw")]
    col_om = [C[f"omega_{x}"] for x in thr]
    col_de = [C[f"delta_{x}"] for x in thr]
    ya = np.zeros(3)
    for k in range(n + 1):
        c1 = clock()
        psi = s[2]
        nu_c = current_body(cur.speed_m_s, cur.direction_rad, psi) if cur.speed_m_s else (0.0, 0.0, 0.0)
        tw = wind.force(psi, s[3], s[4])
        fk = fdl[k]
        tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
        d = plant.derivative(s, tau_env, nu_c)
        nud = d[3:]
        # total motion = LF + WF (body-axis WF displacement rotated to Earth)
        cp, sp = math.cos(psi), math.sin(psi)
        wp, wv, wa = wpos[k], wvel[k], wacc[k]
        eta_t = (s[0] + cp * wp[0] - sp * wp[1], s[1] + sp * wp[0] + cp * wp[1], s[2] + wp[2])
        y_eta = pos_sensor.measure(k, eta_t)
        ax, ay, r_m = imu.measure(k, nud[0] + wa[0], nud[1] + wa[1], s[3] + wv[0], s[4] + wv[1], s[5] + wv[2],
                                  wp[3], wp[4])
        c2 = clock()
        eta_h, nu_h = est.estimate(k, y_eta, (ax, ay), r_m, (s, nud))
        c3 = clock()
        timings["sensors"] += c2 - c1
        timings["estimator"] += c3 - c2
        control = k % every == 0
        if control:
            tau_c = ctrl.output(eta_h, nu_h, ref.eta_d[k], ref.nu_d[k], ref.nud_d[k])
            c4 = clock()
            act.command(tau_c)
            c5 = clock()
            timings["controller"] += c4 - c3
            timings["allocation"] += c5 - c4
            c3 = c5
        # actuator state at t_k, then the thrust produced over [t_k, t_k+1)
        om, de = act.state()
        for j in range(len(thr)):
            col_om[j][k] = om[j]
            col_de[j][k] = de[j]
        if k < n:
            act.track(h)
        tau_applied = act.tau()
        c4 = clock()
        timings["thrusters"] += c4 - c3
        # the observer is propagated with the force of [t_k, t_k+1): commanded or produced
        nud_h = est.propagate(tau_applied if produced else tau_c)
        c5 = clock()
        timings["estimator"] += c5 - c4
        if control:
            if acc_est:
                ya[:] = nud_h
            else:
                ya[0], ya[1], ya[2] = ax, ay, 0.0
            ctrl.advance(ya)
        c3 = clock()
        timings["controller"] += c3 - c5
        # log the state at t_k
        for j in range(3):
            col_t[j][k] = eta_t[j]
            col_acc[j][k] = nud[j]
            col_tc[j][k] = tau_c[j]
            col_tau[j][k] = tau_applied[j]
        for j in range(6):
            col_lf[j][k] = s[j]
        col_hat[0][k], col_hat[1][k], col_hat[2][k] = eta_h
        col_hat[3][k], col_hat[4][k], col_hat[5][k] = nu_h
        col_hat[6][k], col_hat[7][k], col_hat[8][k] = nud_h
        C["acc_x_meas"][k], C["acc_y_meas"][k], C["r_meas"][k] = ax, ay, r_m
        c6 = clock()
        timings["logging"] += c6 - c3
        if k == n:
            break
        tau_env = (tau_applied[0] + fk[0] + tw[0], tau_applied[1] + fk[1] + tw[1], tau_applied[2] + fk[2] + tw[2])
        s = plant.step(s, tau_env, nu_c, h)
        c8 = clock()
        timings["plant"] += c8 - c6
        if progress is not None and k % report_every == 0:
            progress(k / n)
        if not all(map(math.isfinite, s)):
            raise FloatingPointError(f"the simulation diverged at t = {k * h:.2f} s (state {s})")
    meta = {"estimator": getattr(est, "name", type(est).__name__),
            "allocation": type(act).__name__, "fast_allocation": bool(getattr(act, "fast_path", False)),
            "plant": scn.plant.kind, "control_period_s": h * every, "gain_file": str(gains.path)}
    return SimResult(scn.name, gains.name, seed, alpha_max_deg, t, cols, thr, timings, n, h, meta)
