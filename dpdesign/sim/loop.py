"""The single run: one closed loop of a scenario (plant, environment, sensors, estimator,
controller, allocation, thrusters), the B = 1 case of the one simulator kernel
(:mod:`dpdesign.sim.kernel`, whose docstring describes the time stepping) with every series
recorded on the grid (``n_steps + 1`` rows, preallocated per window; nothing grows in the loop).

A run that diverges raises :class:`SimulationDiverged` (a ``FloatingPointError``) with the
message ``the simulation diverged at t = ... s`` and the run's rows up to the divergence.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from dpdesign.control.law import ControlLaw
from dpdesign.modelling.environment import SeaBatch
from dpdesign.modelling.waves import WaveMotion
from dpdesign.sim.kernel import (
    BLOCKS,
    WINDOW,
    BatchMember,
    RunStatus,
    check_gains_match,
    make_actuation,
    make_estimator,
    run_kernel,
    sea_inputs,
)
from dpdesign.sim.run_result import SimResult
from dpdesign.sim.scenario import Scenario

__all__ = ["BLOCKS", "SimResult", "SimulationDiverged", "check_gains_match", "environment", "make_actuation",
           "make_estimator", "sea_inputs", "simulate"]


class SimulationDiverged(FloatingPointError):
    """A run's demand or state stopped being finite; ``result`` holds its rows up to t_k
    (``t`` and every column cut there)."""

    def __init__(self, message: str, result: SimResult | None = None):
        super().__init__(message, result)
        self.message, self.result = message, result

    def __str__(self) -> str:
        return self.message


#: steps per window of the environment (:class:`~dpdesign.modelling.environment.SeaBatch`): the kernel's
ENV_WINDOW = WINDOW


def environment(scn: Scenario, seed: int, t: np.ndarray) -> tuple[WaveMotion, np.ndarray]:
    """WF motion with zeta and the drift force (n x 3) on the grid ``t`` for ``seed`` (the B = 1
    case of :class:`~dpdesign.modelling.environment.SeaBatch`, which the kernel uses)."""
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


def simulate(scn: Scenario, gains: ControlLaw, seed: int = 0, alpha_max_deg: float | None = None,
             progress: Callable[[float], None] | None = None, estimator=None, actuation=None) -> SimResult:
    """Run one closed loop of scenario ``scn`` with the controller of ``gains`` (every series
    recorded; a campaign's many runs use :mod:`.batch`).

    ``estimator`` (:mod:`.estimators`) and ``actuation`` (an actuator bank of :mod:`.actuation`
    for B = 1) override the scenario's; they are initialised by the run.

    Parameters
    ----------
    scn : Scenario
        A scenario (``dpdesign.pipeline.inputs.read_scenario`` reads its file).
    gains : ControlLaw
        The controller: a gain file read by :func:`dpdesign.load_gains`.
    seed : int
        The seed of the waves and sensor noise.
    alpha_max_deg : float, optional
        The rudder sector half-width of this run (one of the scenario's ``allocation.alpha_max_deg``).
    progress : callable, optional
        Called with the simulated time, s.
    estimator, actuation : optional
        Replace the scenario's estimator and actuator bank.

    Returns
    -------
    SimResult
        The time ``t`` and the recorded ``columns`` (``x``, ``y``, ``psi``, ``tau_*``, ``omega_*``,
        ...), the thrusters, the block timings and the run's metadata.

    Raises
    ------
    dpdesign.core.errors.GainFileError
        The gain file's design model is not the scenario's vessel (the key named).
    SimulationDiverged
        The states left every plausible range (the partial result is attached).

    Examples
    --------
    >>> import dataclasses, dpdesign
    >>> from dpdesign.pipeline.inputs import read_scenario
    >>> scn = read_scenario("specs/scenarios/cs2-sway-step.yaml")   # a 0.30 m sway step at t = 2 s
    >>> gains = dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")
    >>> res = simulate(dataclasses.replace(scn, duration_s=10.0), gains)
    >>> res.t.size, float(res.t[-1]), bool(0.1 < res.columns["y"][-1] < 0.4)
    (201, 10.0, True)
    """
    check_gains_match(scn, gains)
    out = run_kernel([BatchMember(scn, seed)], gains, alpha_max_deg, record="all", progress=progress,
                     estimator=estimator, actuation=actuation)
    run = out.runs[0]
    meta = {"estimator": out.meta["estimator"], "allocation": out.meta["allocation"],
            "fast_allocation": "single_allocations" in out.meta, "plant": out.meta["plant"],
            "control_period_s": out.meta["control_period_s"], "gain_file": str(gains.path)}
    rows = next(iter(run.columns.values())).size
    res = SimResult(scn.name, gains.name, seed, alpha_max_deg, out.t[:rows], run.columns, out.thrusters,
                    out.timings, scn.n_steps, scn.step_s, meta)
    if run.status is RunStatus.DIVERGED:
        raise SimulationDiverged(f"the simulation diverged at t = {run.diverged_at_s:.2f} s", res)
    return res
