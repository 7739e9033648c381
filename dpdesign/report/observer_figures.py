"""PNG plots of the observer data (matplotlib, Agg backend); compute is in plotdata."""

from __future__ import annotations

import io
from pathlib import Path

from dpdesign.core.atomic import write_bytes_atomic
from dpdesign.observer.plotdata import Fig44Data, NotchSensitivity


def _fig():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    _fig().close(fig)
    return buf.getvalue()


def plot_fig44(data: Fig44Data, path: str | Path, wave_peak_hz: float | None = None) -> Path:
    """Fig. 4.4-style 2x2 magnitude plots, written atomically as PNG."""
    return write_bytes_atomic(path, fig44_png(data, wave_peak_hz))


def fig44_png(data: Fig44Data, wave_peak_hz: float | None = None) -> bytes:
    """Fig. 4.4-style 2x2 magnitude plots as PNG bytes."""
    plt = _fig()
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
    return _png(fig)


def plot_notch_sensitivity(data: NotchSensitivity, path: str | Path) -> Path:
    """Notch sensitivity plot, written atomically as PNG."""
    return write_bytes_atomic(path, notch_sensitivity_png(data))


def notch_sensitivity_png(data: NotchSensitivity) -> bytes:
    """Gain at the true wave peak against the error of the design peak period, PNG bytes."""
    plt = _fig()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(100 * data.period_error, data.magnitude_db)
    ax.set_xlabel("error of the design peak period [%]")
    ax.set_ylabel("gain at the true wave peak [dB]")
    ax.set_title(f"notch sensitivity, {data.channel[0]} -> {data.channel[1]}", fontsize=9)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    return _png(fig)
