"""Data for observer plots like thesis Fig. 4.4 (computed, not drawn), the notch
depth at the wave peak and its sensitivity to a wrong wave period."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.observer.model import ObserverSystem


@dataclass(frozen=True)
class Curve:
    label: str
    input: str
    output: str
    magnitude_db: np.ndarray


@dataclass(frozen=True)
class Fig44Data:
    """Four panels of Fig. 4.4: frequency (Hz) and magnitude curves per panel."""

    freq_hz: np.ndarray
    panels: dict[str, tuple[Curve, ...]]


@dataclass(frozen=True)
class NotchSensitivity:
    """|h(j w_true)| when the true peak period differs from the design T_p by ``period_error``."""

    channel: tuple[str, str]
    design_period_s: float
    period_error: np.ndarray
    magnitude: np.ndarray

    @property
    def magnitude_db(self) -> np.ndarray:
        return 20 * np.log10(np.maximum(self.magnitude, 1e-300))


def _curve(sysm: ObserverSystem, label: str, inp: str, out: str, w: np.ndarray) -> Curve:
    h = sysm.response(inp, out, w)
    return Curve(label, inp, out, 20 * np.log10(np.maximum(np.abs(h), 1e-300)))


def fig44_data(sysm: ObserverSystem, f_min_hz: float = 1e-2, f_max_hz: float = 1e1, n: int = 300) -> Fig44Data:
    """Measured position -> estimate, heading (and yaw rate) -> estimate, acceleration -> estimate,
    position -> velocity estimate (Fig. 4.4)."""
    f = np.logspace(np.log10(f_min_hz), np.log10(f_max_hz), n)
    w = 2 * np.pi * f
    panels = {"position": (_curve(sysm, "North", "y_x", "x_hat", w), _curve(sysm, "East", "y_y", "y_hat", w))}
    hd = [_curve(sysm, "heading", "y_psi", "psi_hat", w)]
    if "y_r" in sysm.inputs:
        hd.append(_curve(sysm, "yaw rate", "y_r", "r_hat", w))
    else:
        hd.append(_curve(sysm, "heading to yaw rate", "y_psi", "r_hat", w))
    panels["heading"] = tuple(hd)
    acc = tuple(_curve(sysm, name, f"y_{c}dot", f"{c}dot_hat", w)
                for name, c in (("surge", "u"), ("sway", "v")) if f"y_{c}dot" in sysm.inputs)
    if acc:
        panels["acceleration"] = acc
    panels["velocity"] = (_curve(sysm, "North to surge", "y_x", "u_hat", w),
                          _curve(sysm, "East to sway", "y_y", "v_hat", w))
    return Fig44Data(f, panels)


def notch_depth(sysm: ObserverSystem, inp: str, out: str, omega0: float) -> float:
    """|h(j w0)| of one channel at the wave peak (the notch depth, linear)."""
    return float(abs(sysm.response(inp, out, np.array([omega0]))[0]))


def notch_sensitivity(sysm: ObserverSystem, inp: str, out: str, design_period_s: float,
                      errors: np.ndarray | None = None) -> NotchSensitivity:
    """Attenuation at the true peak 2 pi / (T_p (1 + e)) for relative period errors e."""
    e = np.linspace(-0.2, 0.2, 41) if errors is None else np.asarray(errors, dtype=float)
    if np.any(e <= -1):
        raise ValueError("period errors must be > -1 (a positive true period)")
    w = 2 * np.pi / (design_period_s * (1 + e))
    return NotchSensitivity((inp, out), float(design_period_s), e, np.abs(sysm.response(inp, out, w)))
