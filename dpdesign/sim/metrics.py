"""Performance indicators of thesis Table 6.3 and the power/energy of Fig. 7.14-7.16.

Over the analysed window (the last 20 min of 30 in 6.3.1), per signal y with n samples:
empirical mean y_bar, standard deviation s_y (normalised by n - 1), and the RMS value
||y||_RMS = sqrt(mean(y^2)), so that ||y||_RMS^2 = y_bar^2 + (n - 1)/n s_y^2.  Computed for
the positions (total motion x, y, psi and the low-frequency part x_lf, ...) and the produced
thrust tau_1..3 (``tau_surge`` ...), and normalised by the same indicator of a baseline design.

Power (7.4.2): "absorbed hydrodynamic power is proportional to the cube of the shaft speed",
P_i(t) = |omega_i(t)|^3, shown normalised by the largest peak over the compared runs
(Fig. 7.14); energy E_i(t) = int_0^t P_i dt (trapezoidal), likewise normalised (Fig. 7.15).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.sim.failures import FailureEvent, FailureTransient, failure_transient

if TYPE_CHECKING:   # the result type of dpdesign.sim.loop (which runs the kernel that uses TABLE_SIGNALS)
    from dpdesign.sim.run_result import SimResult

TABLE_SIGNALS = ("x", "y", "psi", "x_lf", "y_lf", "psi_lf", "tau_surge", "tau_sway", "tau_yaw")


@dataclass(frozen=True)
class Indicators:
    """mean, std (s) and RMS of one signal over the window."""

    mean: float
    std: float
    rms: float


@dataclass(frozen=True)
class RunMetrics:
    label: str
    design: str
    seed: int
    alpha_max_deg: float | None
    window_s: tuple[float, float]
    indicators: dict[str, Indicators]
    peak_power: dict[str, float]     # per thruster: max power, in ``power_unit``
    energy: dict[str, float]         # per thruster: int power dt, in ``power_unit`` x s
    #: ``kW`` (thrust-level devices: P = P_rated (|T| / T_rated)^1.5) or ``(rev/s)^3`` (Appendix E
    #: devices: |omega|^3, the hydrodynamic power up to a constant, 7.4.2)
    power_unit: str = "(rev/s)^3"
    #: per failure event of the run (:class:`~dpdesign.sim.failures.FailureTransient` as a mapping)
    failures: tuple[dict, ...] = ()


def indicators(y: np.ndarray) -> Indicators:
    """The Table 6.3 indicators of one signal: its mean, standard deviation (ddof = 1) and RMS.

    Parameters
    ----------
    y : array_like
        The samples (at least two).

    Returns
    -------
    Indicators
        ``mean``, ``std`` and ``rms``, in the signal's unit.

    Examples
    --------
    >>> indicators([1.0, -1.0, 1.0, -1.0])
    Indicators(mean=0.0, std=1.1547005383792515, rms=1.0)
    """

    y = np.asarray(y, dtype=float)
    return Indicators(float(np.mean(y)), float(np.std(y, ddof=1)), float(np.sqrt(np.mean(y * y))))


def power(omega: np.ndarray) -> np.ndarray:
    """Hydrodynamic power up to a constant, |omega|^3 (7.4.2)."""
    return np.abs(np.asarray(omega, dtype=float)) ** 3


def energy_series(t: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Cumulative energy int_0^t |omega|^3 dt (trapezoidal), same length as t."""
    p = power(omega)
    out = np.zeros_like(p)
    out[1:] = np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(t))
    return out


def power_series(res: SimResult) -> tuple[dict[str, np.ndarray], str]:
    """Per thruster the power series of a run and its unit: the ``power_<name>`` columns (kW) of
    thrust-level devices, else |omega|^3 of the ``omega_<name>`` columns, (rev/s)^3."""
    if all(f"power_{n}" in res.columns for n in res.thrusters):
        return {n: np.nan_to_num(res.columns[f"power_{n}"], nan=0.0) for n in res.thrusters}, "kW"
    return {n: power(res.columns[f"omega_{n}"]) for n in res.thrusters}, "(rev/s)^3"


def run_metrics(res: SimResult, t_start: float, events: tuple[FailureEvent, ...] = ()) -> RunMetrics:
    """Table 6.3 indicators over t >= ``t_start``, peak power and energy per thruster, and the
    transient of every failure ``event`` (:func:`~dpdesign.sim.failures.failure_transient`).

    Parameters
    ----------
    res : SimResult
        A run of :func:`~dpdesign.sim.loop.simulate`.
    t_start : float
        The start of the analysis window, s.
    events : tuple of FailureEvent
        The run's failure events.

    Returns
    -------
    RunMetrics
        ``indicators`` per Table 6.3 signal (``x``, ``y``, ``psi``, their low-frequency parts,
        ``tau_*``), ``peak_power`` and ``energy`` per thruster in ``power_unit`` (kW, or (rev/s)^3 for
        the Appendix E devices), the ``window_s`` and the ``failures``.

    Examples
    --------
    >>> import dataclasses, dpdesign
    >>> from dpdesign.pipeline.inputs import read_scenario
    >>> from dpdesign.sim.loop import simulate
    >>> scn = dataclasses.replace(read_scenario("specs/scenarios/cs2-sway-step.yaml"), duration_s=10.0)
    >>> m = run_metrics(simulate(scn, dpdesign.load_gains("tests/golden/cs2-pid.gains.yaml")), t_start=5.0)
    >>> m.window_s, sorted(m.peak_power), m.power_unit
    ((5.0, 10.0), ['bow', 'port', 'starboard'], '(rev/s)^3')
    """
    sel = res.t >= t_start - 1e-9
    ind = {k: indicators(res.columns[k][sel]) for k in TABLE_SIGNALS}
    pw, unit = power_series(res)
    peak = {n: float(np.max(p[sel])) for n, p in pw.items()}
    ts = res.t[sel]
    en = {n: float(np.cumsum(0.5 * (p[sel][1:] + p[sel][:-1]) * np.diff(ts))[-1]) if ts.size > 1 else 0.0
          for n, p in pw.items()}
    c = res.columns
    eta_d = np.column_stack([c["x_d"], c["y_d"], c["psi_d"]]) if "x_d" in c else np.zeros((res.t.size, 3))
    fails = tuple(transient_dict(failure_transient(e, res.t, c["x"], c["y"], c["psi"], eta_d, pw))
                  for e in events)
    return RunMetrics(res.label, res.design, res.seed, res.alpha_max_deg, (float(res.t[sel][0]), float(res.t[-1])),
                      ind, peak, en, unit, fails)


def transient_dict(tr: FailureTransient) -> dict:
    """A failure transient as the plain mapping of ``metrics.json``."""
    e = tr.event
    return {"time_s": e.time_s, "fail": e.target, "thrusters": list(e.thrusters), "mode": e.mode.value,
            "detection_delay_s": e.detection_delay_s, "return_radius_m": e.return_radius_m,
            "max_offset_m": tr.max_offset_m, "max_heading_err_deg": tr.max_heading_err_deg,
            "return_s": tr.return_s, "peak_power_after": tr.peak_power_kW}


@dataclass(frozen=True)
class NormalisedRow:
    """One design's Table 6.3 row: ratio to the baseline, mean and spread over seeds."""

    design: str
    n_seeds: int
    ratios: dict[str, tuple[float, float]]   # key "s_x", "rms_x", "mean_tau_surge", ... -> (mean, std)


def table_63(metrics: list[RunMetrics], baseline: str) -> list[NormalisedRow]:
    """Normalise every run to the baseline run of the same seed and variant, then average."""
    base = {(m.seed, m.alpha_max_deg): m for m in metrics if m.design == baseline}
    designs = list(dict.fromkeys(m.design for m in metrics))
    rows = []
    for d in designs:
        acc: dict[str, list[float]] = {}
        for m in metrics:
            if m.design != d or (m.seed, m.alpha_max_deg) not in base:
                continue
            b = base[(m.seed, m.alpha_max_deg)]
            for sig in TABLE_SIGNALS:
                for q in ("std", "rms", "mean"):
                    den = getattr(b.indicators[sig], q)
                    num = getattr(m.indicators[sig], q)
                    key = {"std": "s", "rms": "rms", "mean": "mean"}[q] + "_" + sig
                    acc.setdefault(key, []).append(num / den if den != 0 else float("nan"))
        n = len(next(iter(acc.values()))) if acc else 0
        rows.append(NormalisedRow(d, n, {k: (float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0)
                                         for k, v in acc.items()}))
    return rows


def power_fractions(metrics: list[RunMetrics], reference_alpha: float = 0.0) -> dict:
    """Peak power and energy of each variant relative to the ``reference_alpha`` run (Fig. 7.14-7.16)."""
    ref = {m.design: m for m in metrics if m.alpha_max_deg == reference_alpha}
    out = {}
    for m in metrics:
        r = ref.get(m.design)
        if r is None:
            continue
        out[m.label] = {n: {"peak_power": m.peak_power[n] / r.peak_power[n] if r.peak_power[n] else float("nan"),
                            "energy": m.energy[n] / r.energy[n] if r.energy[n] else float("nan")}
                        for n in m.peak_power}
    return out
