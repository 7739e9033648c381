"""Plots of the report (matplotlib, Agg backend): Bode plots like thesis Fig. 6.1-6.2
and the T_f sensitivity.  Each function takes computed data and returns PNG bytes."""

from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

_STYLES = ["-", "--", "-.", ":"]


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def bode_png(w: np.ndarray, curves: dict[str, tuple[np.ndarray, np.ndarray]], title: str) -> bytes:
    """Magnitude (dB) and phase (deg) against frequency (rad/s), one curve per design."""
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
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
    return _png(fig)


def tf_sweep_png(rows: list[dict], e2p_tau_refs: dict[str, float] | None = None) -> bytes:
    """Normalised norms and r_max against the acceleration-filter constant T_f; optional
    horizontal reference lines (the thesis's energy-to-peak w1 -> tau1 ratios)."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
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
    return _png(fig)
