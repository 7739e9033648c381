"""Figures of the report, each a function of computed data returning PNG bytes: Bode plots
like thesis Fig. 6.1-6.2, the T_f sensitivity, the observer's Fig. 4.4 and its notch
sensitivity.  The data come from :mod:`dpdesign.report.controllers` and
:mod:`dpdesign.observer.plotdata`."""

from __future__ import annotations

import numpy as np

from dpdesign.core.plotting import png_bytes, pyplot
from dpdesign.observer.plotdata import Fig44Data, NotchSensitivity

_STYLES = ["-", "--", "-.", ":"]


def bode_png(w: np.ndarray, curves: dict[str, tuple[np.ndarray, np.ndarray]], title: str) -> bytes:
    """Magnitude (dB) and phase (deg) against frequency (rad/s), one curve per design."""
    fig, (ax1, ax2) = pyplot().subplots(2, 1, figsize=(7, 6), sharex=True)
    for k, (name, (mag, ph)) in enumerate(curves.items()):
        ax1.semilogx(w, mag, _STYLES[k % 4], label=name)
        ax2.semilogx(w, ph, _STYLES[k % 4], label=name)
    ax1.set_ylabel("Gain [dB]")
    ax1.set_title(title)
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()
    ax2.set_ylabel("Phase [deg]")
    ax2.set_xlabel("Frequency [rad/s]")
    ax2.grid(True, which="both", alpha=0.3)
    return png_bytes(fig, bbox_tight=True)


def tf_sweep_png(rows: list[dict], e2p_tau_refs: dict[str, float] | None = None) -> bytes:
    """Normalised norms and r_max against the acceleration-filter constant T_f; optional
    horizontal reference lines (the thesis's energy-to-peak w1 -> tau1 ratios)."""
    fig, (ax1, ax2) = pyplot().subplots(1, 2, figsize=(10, 4))
    for name, val in (e2p_tau_refs or {}).items():
        ax1.axhline(val, color="0.5", lw=0.8, ls="--")
        ax1.annotate(f"thesis {name} e2p_tau {val:g}", (rows[0]["T_f_s"], val), fontsize=7, color="0.4",
                     xytext=(0, 2), textcoords="offset points")
    for name in sorted({r["design"] for r in rows}):
        rr = [r for r in rows if r["design"] == name]
        T = [r["T_f_s"] for r in rr]
        for key, st in (("e2p_tau", "-o"), ("hinf_x", "--s"), ("e2p_x", ":^"), ("hinf_tau", "-.v")):
            ax1.semilogx(T, [r[key] for r in rr], st, label=f"{name} {key}")
        ax2.semilogx(T, [r["rmax_deg_s"] for r in rr], "-o", label=name)
    ax1.set_xlabel("T_f [s]")
    ax1.set_ylabel("ratio to PID")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=7)
    ax2.set_xlabel("T_f [s]")
    ax2.set_ylabel("certified r_max [deg/s]")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8)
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
            ax.legend(fontsize=8)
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
