"""Figures of a simulation (matplotlib, Agg backend), each a function returning PNG bytes:

* :func:`fig_time_series` -- measured and LF-estimated North/East/heading with the surge
  acceleration, like Fig. 6.4-6.6;
* :func:`fig_thrust` -- commanded and produced thrust per DOF, like Fig. 6.7;
* :func:`fig_performance` -- standard-deviation ellipses of North/East (station keeping only)
  and RMS thrust per design, like Fig. 6.8;
* :func:`fig_thrusters` -- shaft speeds, rudder angles, normalised power and energy per
  allocation variant, like Fig. 7.11-7.16;
* :func:`fig_devices` -- thrust-level devices: delivered thrust with its limits, azimuth with the
  forbidden sectors shaded, power in kW with the power limit, failure times marked;
* :func:`fig_failure` -- the transient after a failure: the position track with the recovery
  radius, the distance from the set-point and the heading error over time.
"""

from __future__ import annotations

import numpy as np

from dpdesign.core.plotting import png_bytes, pyplot
from dpdesign.modelling.vessel import Thruster
from dpdesign.sim.failures import FailureEvent
from dpdesign.sim.metrics import energy_series, power
from dpdesign.sim.run_result import SimResult


def _png(fig) -> bytes:
    fig.tight_layout()
    return png_bytes(fig, bbox_tight=True)


def _legend_above(ax, ncol: int = 3) -> None:
    """A legend above the axes, outside the plotting area, so it covers no data."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol, fontsize=8, frameon=False)


def _cite(text: str | None) -> str:
    return f" (cf. thesis {text})" if text else ""


def fig_time_series(res: SimResult, t_window: tuple[float, float] | None = None, cite: str | None = None) -> bytes:
    """Measured and low-frequency estimated North, East and heading with their set-points, and the
    surge acceleration; ``cite``: the thesis figure this one reproduces (e.g. "Fig. 6.4-6.6")."""
    t = res.t
    sel = slice(None) if t_window is None else (t >= t_window[0]) & (t <= t_window[1])
    c = res.columns
    fig, ax = pyplot().subplots(4, 1, figsize=(8, 9.5), sharex=True)
    for a, (meas, est, ref, lab) in zip(ax[:3], (("x", "x_hat", "x_d", "North [m]"), ("y", "y_hat", "y_d", "East [m]"),
                                                 ("psi", "psi_hat", "psi_d", "heading [deg]"))):
        k = 180 / np.pi if meas == "psi" else 1.0
        a.plot(t[sel], k * c[meas][sel], "-", lw=0.6, label="measured (LF + WF)")
        a.plot(t[sel], k * c[est][sel], "--", lw=1.2, label="LF estimate")
        a.plot(t[sel], k * c[ref][sel], ":", color="k", lw=1.0, label="set-point")
        a.set_ylabel(lab)
    ax[3].plot(t[sel], c["acc_x_meas"][sel], "-", lw=0.6, label="compensated IMU")
    ax[3].plot(t[sel], c["udot_hat"][sel], "--", lw=1.2, label="LF estimate")
    ax[3].set_ylabel("surge acc. [m/s^2]")
    ax[3].set_xlabel("time [s]")
    _legend_above(ax[0])
    _legend_above(ax[3], ncol=2)
    fig.suptitle(f"{res.scenario}: {res.label}{_cite(cite)}")
    return _png(fig)


def fig_thrust(res: SimResult, t_window: tuple[float, float] | None = None, cite: str | None = None) -> bytes:
    """Commanded tau_c and produced tau (after allocation and thrusters) per DOF, each panel with
    its own scale (Fig. 6.7: "observe the different y-axis scalings")."""
    t = res.t
    sel = slice(None) if t_window is None else (t >= t_window[0]) & (t <= t_window[1])
    c = res.columns
    fig, ax = pyplot().subplots(3, 1, figsize=(8, 7), sharex=True)
    for a, (dof, unit) in zip(ax, (("surge", "N"), ("sway", "N"), ("yaw", "N m"))):
        a.plot(t[sel], c[f"tau_c_{dof}"][sel], "-", lw=0.8, label="commanded tau_c")
        a.plot(t[sel], c[f"tau_{dof}"][sel], "--", lw=0.8, alpha=0.8, label="produced tau")
        a.set_ylabel(f"{dof} [{unit}]")
    _legend_above(ax[0], ncol=2)
    ax[2].set_xlabel("time [s]")
    fig.suptitle(f"{res.scenario}: {res.label} thrust{_cite(cite)}")
    return _png(fig)


_STYLES = ["-", "--", "-.", ":"]


def fig_performance(rows: list[tuple[str, float, float, float, float]], ellipses: bool = True,
                    cite: str | None = None) -> bytes:
    """rows: (design, s_x, s_y, rms_tau1, rms_tau2), absolute values (m, N).  ``ellipses``: the
    standard-deviation ellipses of North/East (Fig. 6.8), meaningful for station keeping about a
    fixed set-point only (not for a step response, whose spread is the step itself)."""
    fig, axes = pyplot().subplots(1, 2 if ellipses else 1, figsize=(10 if ellipses else 5.5, 4.5), squeeze=False)
    a2 = axes[0, -1]
    if ellipses:
        a1 = axes[0, 0]
        th = np.linspace(0, 2 * np.pi, 200)
        for k, (d, sx, sy, _t1, _t2) in enumerate(rows):
            a1.plot(sy * np.sin(th), sx * np.cos(th), _STYLES[k % 4], label=d)
        a1.set_xlabel("East s_y [m]")
        a1.set_ylabel("North s_x [m]")
        a1.set_aspect("equal", adjustable="datalim")
        _legend_above(a1, ncol=2)
        a1.set_title(f"position standard deviation{_cite(cite)}", fontsize=9, pad=28)
    x = np.arange(len(rows))
    a2.bar(x - 0.2, [r[3] for r in rows], 0.4, label="||tau1||_RMS")
    a2.bar(x + 0.2, [r[4] for r in rows], 0.4, label="||tau2||_RMS", hatch="//")
    a2.set_xticks(x, [r[0] for r in rows], rotation=20)
    a2.set_ylabel("RMS thrust [N]")
    _legend_above(a2, ncol=2)
    return _png(fig)


def fig_thrusters(results: list[SimResult], t_max: float | None = None, cite: str | None = None) -> bytes:
    """Shaft speeds, rudder angles, normalised power |w|^3 and energy per variant."""
    if not results:
        raise ValueError("no runs to plot")
    thr = results[0].thrusters
    fig, ax = pyplot().subplots(4, len(thr), figsize=(4 * len(thr), 10), sharex=True, squeeze=False)
    pmax = {n: max(float(np.max(power(r.columns[f"omega_{n}"]))) for r in results) or 1.0 for n in thr}
    emax = {n: max(float(energy_series(r.t, r.columns[f"omega_{n}"])[-1]) for r in results) or 1.0 for n in thr}
    styles = ["--", "-.", ":", "-"]
    for i, r in enumerate(results):
        sel = slice(None) if t_max is None else r.t <= t_max
        ls = styles[i % len(styles)]
        lab = f"alpha_max = {r.alpha_max_deg:g} deg" if r.alpha_max_deg is not None else r.label
        for j, n in enumerate(thr):
            w = r.columns[f"omega_{n}"]
            ax[0, j].plot(r.t[sel], w[sel], ls, label=lab)
            ax[1, j].plot(r.t[sel], np.rad2deg(r.columns[f"delta_{n}"][sel]), ls)
            ax[2, j].plot(r.t[sel], power(w[sel]) / pmax[n], ls)
            ax[3, j].plot(r.t[sel], energy_series(r.t, w)[sel] / emax[n], ls)
    for j, n in enumerate(thr):
        ax[0, j].set_title(n)
        ax[0, j].set_ylabel("shaft speed [Hz]")
        ax[1, j].set_ylabel("rudder [deg]")
        ax[2, j].set_ylabel("normalised power")
        ax[3, j].set_ylabel("normalised energy")
        ax[3, j].set_xlabel("time [s]")
    _legend_above(ax[0, 0], ncol=2)
    fig.suptitle(f"{results[0].scenario}{_cite(cite)}")
    return _png(fig)


def _forbidden_deg(t: Thruster) -> list[tuple[float, float]]:
    """The pod angles outside ``allowed_sectors_deg``, as (lo, hi) in [-180, 180] for shading."""
    if t.fully_rotatable:
        return []
    grid = np.arange(-180.0, 180.25, 0.25)
    ok = np.zeros(grid.size, dtype=bool)
    for a, b in t.allowed_sectors_deg:
        ok |= (grid - a) % 360.0 <= (b - a) + 1e-9
    out, start = [], None
    for g, o in zip(grid, ok):
        if not o and start is None:
            start = g
        elif o and start is not None:
            out.append((start, g))
            start = None
    if start is not None:
        out.append((start, 180.0))
    return out


def fig_devices(res: SimResult, thrusters: tuple[Thruster, ...], events: tuple[FailureEvent, ...] = (),
                t_window: tuple[float, float] | None = None) -> bytes:
    """Per thrust-level device: the delivered thrust (N, after losses) with the largest thrust it
    can deliver (dashed: cap x efficiency, and the reverse cap), the azimuth (deg) with the angles
    the pod cannot take shaded, the power (kW) with its limit; failure times as vertical lines."""
    t = res.t
    sel = slice(None) if t_window is None else (t >= t_window[0]) & (t <= t_window[1])
    c = res.columns
    fig, ax = pyplot().subplots(3, len(thrusters), figsize=(3.6 * len(thrusters), 8), sharex=True, squeeze=False)
    for j, th in enumerate(thrusters):
        n = th.name
        a0, a1, a2 = ax[0, j], ax[1, j], ax[2, j]
        a0.plot(t[sel], 1e-3 * c[f"thrust_{n}"][sel], lw=0.8)
        a0.axhline(1e-3 * th.thrust_cap_N * th.efficiency, ls="--", color="r", lw=0.8, label="limit")
        if th.reverse_cap_N > 0 and not th.rotatable:
            a0.axhline(-1e-3 * th.reverse_cap_N * th.efficiency, ls="--", color="r", lw=0.8)
        if th.rotatable:
            a0.axhline(0.0, color="k", lw=0.5)
        a0.set_title(f"{n} ({th.type})", fontsize=9)
        a0.set_ylabel("delivered thrust [kN]")
        if f"azimuth_{n}" in c:
            a1.plot(t[sel], c[f"azimuth_{n}"][sel], ".", ms=1.0)      # dots: no false lines across +-180
            for lo, hi in _forbidden_deg(th):
                a1.axhspan(lo, hi, color="r", alpha=0.15, lw=0)
            a1.set_ylim(-185.0, 185.0)
            a1.set_yticks([-180, -90, 0, 90, 180])
            a1.set_ylabel("azimuth [deg]")
        else:
            a1.text(0.5, 0.5, f"fixed direction {th.direction_deg:g} deg", ha="center", va="center",
                    transform=a1.transAxes, fontsize=8)
            a1.set_yticks([])
        a2.plot(t[sel], c[f"power_{n}"][sel], lw=0.8)
        if np.isfinite(th.max_power_kW):
            a2.axhline(th.max_power_kW, ls="--", color="r", lw=0.8)
        a2.set_ylabel("power [kW]")
        a2.set_xlabel("time [s]")
        for e in events:
            for a in (a0, a1, a2):
                a.axvline(e.time_s, color="k", ls=":", lw=1.0)
    lab = "dashed red: limits (thrust: cap x efficiency; power: max_power_kW); shaded: angles the pod cannot take"
    if events:
        lab += "; dotted: failures (" + ", ".join(f"{e.target} at {e.time_s:g} s" for e in events) + ")"
    fig.suptitle(f"{res.scenario}: {res.label}: thrusters\n{lab}", fontsize=10)
    return _png(fig)


def fig_failure(res: SimResult, events: tuple[FailureEvent, ...]) -> bytes:
    """The transient after the failures: the total position track (North up, East right) with the
    set-point and the first event's recovery radius, and over time the distance from the
    set-point and the heading error, failure and detection times marked."""
    t, c = res.t, res.columns
    fig = pyplot().figure(figsize=(11, 5))
    g = fig.add_gridspec(2, 2, width_ratios=[1, 1.4])
    a_xy = fig.add_subplot(g[:, 0])
    a_d = fig.add_subplot(g[0, 1])
    a_h = fig.add_subplot(g[1, 1], sharex=a_d)
    e0 = events[0]
    before = t < e0.time_s
    dx, dy = c["x"] - c["x_d"], c["y"] - c["y_d"]
    a_xy.plot(dy[before], dx[before], lw=0.6, color="0.6", label="before the failure")
    a_xy.plot(dy[~before], dx[~before], lw=0.8, label="after")
    ang = np.linspace(0, 2 * np.pi, 200)
    a_xy.plot(e0.return_radius_m * np.sin(ang), e0.return_radius_m * np.cos(ang), "k--", lw=0.8,
              label=f"recovery radius {e0.return_radius_m:g} m")
    a_xy.plot([0], [0], "k+", ms=10)
    a_xy.set_aspect("equal", adjustable="datalim")
    a_xy.set_xlabel("East from set-point [m]")
    a_xy.set_ylabel("North from set-point [m]")
    _legend_above(a_xy, ncol=1)
    d = np.hypot(dx, dy)
    he = np.rad2deg((c["psi"] - c["psi_d"] + np.pi) % (2 * np.pi) - np.pi)
    a_d.plot(t, d, lw=0.7)
    a_d.axhline(e0.return_radius_m, color="k", ls="--", lw=0.8)
    a_d.set_ylabel("distance [m]")
    a_h.plot(t, he, lw=0.7)
    a_h.set_ylabel("heading error [deg]")
    a_h.set_xlabel("time [s]")
    for e in events:
        for a in (a_d, a_h):
            a.axvline(e.time_s, color="r", ls=":", lw=1.0)
            if e.detection_delay_s:
                a.axvline(e.detected_s, color="g", ls=":", lw=1.0)
    a_d.set_title("failure (red), detection (green): " + ", ".join(
        f"{e.target} {e.mode.value} at {e.time_s:g} s" for e in events), fontsize=9)
    fig.suptitle(f"{res.scenario}: {res.label}: failure transient")
    return _png(fig)
