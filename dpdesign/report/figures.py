"""Figures of the report, each a function of computed data returning PNG bytes: Bode plots
like thesis Fig. 6.1-6.2, the T_f sensitivity, the observer's Fig. 4.4 and its notch
sensitivity.  The data come from :mod:`dpdesign.report.controllers` and
:mod:`dpdesign.observer.plotdata`."""

from __future__ import annotations

import numpy as np

from dpdesign.core.plotting import png_bytes, pyplot
from dpdesign.observer.plotdata import Fig44Data, NotchSensitivity

#: line styles and markers that tell eight designs apart without colour
_STYLES = [("-", None), ("--", None), ("-.", None), (":", None), ("-", "o"), ("--", "s"), ("-.", "^"), (":", "v")]


def _style(k: int, n_points: int) -> dict:
    ls, marker = _STYLES[k % len(_STYLES)]
    return {"linestyle": ls, "marker": marker, "markevery": max(1, n_points // 12), "markersize": 4}


def _legend_right(ax) -> None:
    """A legend beside the axes (outside the plotting area: it covers no data)."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def bode_png(w: np.ndarray, curves: dict[str, tuple[np.ndarray, np.ndarray]], title: str,
             gain_unit: str = "dB re 1 m/N") -> bytes:
    """Magnitude (dB re the channel's unit, e.g. 1 m/N for force to position) and phase (deg)
    against frequency (rad/s), one curve per design, told apart by line style and marker."""
    fig, (ax1, ax2) = pyplot().subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, (name, (mag, ph)) in enumerate(curves.items()):
        ax1.semilogx(w, mag, label=name, **_style(k, len(w)))
        ax2.semilogx(w, ph, label=name, **_style(k, len(w)))
    ax1.set_ylabel(f"gain [{gain_unit}]")
    ax1.set_title(title)
    ax1.grid(True, which="both", alpha=0.3)
    _legend_right(ax1)
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [rad/s]")
    ax2.grid(True, which="both", alpha=0.3)
    return png_bytes(fig, bbox_tight=True)


def tf_sweep_png(rows: list[dict], e2p_tau_refs: dict[str, float] | None = None, baseline: str = "baseline") -> bytes:
    """Normalised norms and r_max against the acceleration-filter constant T_f; optional
    horizontal reference lines (the thesis's energy-to-peak w1 -> tau1 ratios)."""
    fig, (ax1, ax2) = pyplot().subplots(1, 2, figsize=(13, 4), gridspec_kw={"wspace": 0.9})
    for name, val in (e2p_tau_refs or {}).items():
        ax1.axhline(val, color="0.5", lw=0.8, ls="--")
        ax1.annotate(f"thesis {name} e2p_tau {val:g}", (rows[0]["T_f_s"], val), fontsize=7, color="0.4",
                     xytext=(0, 2), textcoords="offset points")
    for j, name in enumerate(sorted({r["design"] for r in rows})):
        rr = [r for r in rows if r["design"] == name]
        T = [r["T_f_s"] for r in rr]
        # line style and marker per quantity, filled or open markers per design
        for key, st in (("e2p_tau", "-o"), ("hinf_x", "--s"), ("e2p_x", ":^"), ("hinf_tau", "-.v")):
            ax1.semilogx(T, [r[key] for r in rr], st, label=f"{name} {key}",
                         markerfacecolor=None if j % 2 == 0 else "none")
        ax2.semilogx(T, [r["rmax_deg_s"] for r in rr], label=name,
                     **_style(sorted({r["design"] for r in rows}).index(name), len(T)))
    ax1.set_xlabel("T_f [s]")
    ax1.set_ylabel(f"ratio to {baseline}")
    ax1.grid(True, which="both", alpha=0.3)
    _legend_right(ax1)
    ax2.set_xlabel("T_f [s]")
    ax2.set_ylabel("certified r_max [deg/s]")
    ax2.grid(True, which="both", alpha=0.3)
    _legend_right(ax2)
    return png_bytes(fig, bbox_tight=True)


def fig44_png(data: Fig44Data, wave_peak_hz: float | None = None) -> bytes:
    """Fig. 4.4-style 2x2 magnitude plots as PNG bytes."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    titles = {"position": "measured position -> estimate", "heading": "heading / yaw rate -> estimate",
              "acceleration": "acceleration -> estimate", "velocity": "position -> velocity estimate"}
    for ax, key in zip(axes.flat, ("position", "heading", "acceleration", "velocity")):
        for style, c in zip(("-", ":"), data.panels.get(key, ())):
            ax.semilogx(data.freq_hz, c.magnitude_db, style, label=c.label)
        if wave_peak_hz:
            ax.axvline(wave_peak_hz, color="grey", lw=0.8)
        ax.set_title(titles[key], fontsize=9)
        ax.set_ylim(-160, 20)
        ax.grid(True, which="both", lw=0.3)
        if key in data.panels:
            ax.legend(fontsize=8, loc="best")
        ax.set_ylabel("gain [dB]")
    for ax in axes[1]:
        ax.set_xlabel("frequency [Hz]")
    fig.tight_layout()
    return png_bytes(fig)


def notch_sensitivity_png(data: NotchSensitivity) -> bytes:
    """Gain at the true wave peak against the error of the design peak period, PNG bytes."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(100 * data.period_error, data.magnitude_db)
    ax.set_xlabel("error of the design peak period [%]")
    ax.set_ylabel("gain at the true wave peak [dB]")
    ax.set_title(f"notch sensitivity, {data.channel[0]} -> {data.channel[1]}", fontsize=9)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    return png_bytes(fig)


def loop_tradeoff_png(lp, name: str) -> bytes:
    """The trade-off a loop-designed observer's method explored (:class:`~dpdesign.report.observers.LoopTradeoff`):
    position notch width delta zeta against the certified r_max and the in-loop w1 -> x peak (the
    sweep), and every explored point's low-frequency gain against its cost."""
    plt = pyplot()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(14, 4), gridspec_kw={"wspace": 0.35})
    dz = np.array([p[0] for p in lp.sweep])
    r = np.array([p[1] for p in lp.sweep])
    h = np.array([p[2] for p in lp.sweep])
    ok = np.array([p[3] == "feasible" for p in lp.sweep])
    a1.plot(dz, r, "o-", color="C0")
    a1.axhline(lp.targets["yaw_rate_deg_s"], color="k", lw=0.8, ls="--", label="yaw-rate target")
    a1.set_xscale("log")
    a1.set_xlabel("position notch width delta zeta")
    a1.set_ylabel("certified observer r_max [deg/s]")
    a1.legend(fontsize=7)
    a2.plot(dz, h, "-", color="C1")
    a2.plot(dz[ok], h[ok], "o", color="C1", label="feasible")
    a2.plot(dz[~ok], h[~ok], "x", color="C3", label="breaks a target")
    a2.axvline(lp.chosen_delta_zeta, color="k", lw=0.8, ls=":", label="chosen")
    a2.set_xscale("log")
    a2.set_xlabel("position notch width delta zeta")
    a2.set_ylabel("max in-loop H-inf w1 -> x [m/N]")
    a2.legend(fontsize=7)
    lf = np.array([p[0] for p in lp.explored])
    cost = np.array([p[1] for p in lp.explored])
    fe = np.array([p[2] for p in lp.explored], dtype=bool)
    fin = np.isfinite(cost) & np.isfinite(lf)
    a3.plot(lf[fin & ~fe], cost[fin & ~fe], "x", color="C3", ms=4, label="explored, infeasible")
    a3.plot(lf[fin & fe], cost[fin & fe], "o", color="C2", ms=4, label="explored, feasible")
    if lp.chosen:
        a3.plot([lp.chosen["lf_gain"]], [lp.chosen["cost"]], "*", color="k", ms=12, label="chosen")
    a3.axvline(lp.targets["lf_gain_max"], color="k", lw=0.8, ls="--")
    a3.set_yscale("log")
    a3.set_xlabel("max gain measurement -> estimate below the band (x, y, psi)")
    a3.set_ylabel("max in-loop H-inf w1 -> x [m/N]")
    a3.legend(fontsize=7)
    for ax in (a1, a2, a3):
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{name}: loop design trade-off", fontsize=10)
    return png_bytes(fig)


def loading_png(path: dict, vessel: str) -> bytes:
    """Frozen r_max and H-inf w1 -> x of each design along a path through the loading set
    (:func:`dpdesign.report.robustness.compute_robustness`)."""
    fig, (ax1, ax2) = pyplot().subplots(1, 2, figsize=(12, 4), gridspec_kw={"wspace": 0.35})
    designs = [k for k in path if k != "label"]
    for k, name in enumerate(designs):
        t = [p[0] for p in path[name]]
        ax1.plot(t, [p[1] for p in path[name]], label=name, **_style(k, len(t)))
        ax2.plot(t, [p[2] for p in path[name]], label=name, **_style(k, len(t)))
    ax1.set_xlabel(path["label"], fontsize=8)
    ax1.set_ylabel("frozen r_max [deg/s]")
    ax1.set_title(f"{vessel}: r_max across the loading range", fontsize=9)
    ax1.grid(True, alpha=0.3)
    ax2.set_xlabel(path["label"], fontsize=8)
    ax2.set_ylabel("H-inf w1 -> x [m/N]")
    ax2.set_title(f"{vessel}: H-inf peak from surge force to North position", fontsize=9)
    ax2.grid(True, alpha=0.3)
    _legend_right(ax2)
    return png_bytes(fig, bbox_tight=True)
