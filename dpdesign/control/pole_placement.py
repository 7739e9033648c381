"""The pole-placement design of thesis 5.3.1 / 5.4 (tuning of 5.4.2): from a typed
:class:`PolePlacementSpec` to a :class:`~dpdesign.control.design.Design`.

With the virtual mass M_a = M + Ka H_f(0) Pi (5.46), Kp = M_a Omega^2, Kd = 2 M_a Lambda Omega
- D and Ki fixed (6.3) or Ki = M_a Ki_bar (5.61) (:mod:`.tuning`); the closed loop is (5.21)
without and (5.50) with acceleration feedback.  The spec file's keys are read by
:mod:`dpdesign.files.controller_spec`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.design import AnalysisSettings, Design, Tuning
from dpdesign.control.tuning import pole_placement, virtual_mass
from dpdesign.core.errors import SpecError
from dpdesign.core.spec import TypedSpec
from dpdesign.modelling.vessel import Vessel

METHOD = "pole-placement"


@dataclass(frozen=True, kw_only=True)
class PolePlacementSpec(TypedSpec):
    """A validated ``method: pole-placement`` controller spec: the tuning of 5.4.2, the
    acceleration gain Ka (3 x n_a, from gain fractions gamma_j m_jj or given) and filter."""

    vessel: Vessel
    tuning: Tuning
    Ka: np.ndarray
    filter: AccelerationFilter
    analysis: AnalysisSettings

    @property
    def M_a(self) -> np.ndarray:
        """The virtual mass M + Ka H_f(0) Pi of (5.46)."""
        f = self.filter
        return virtual_mass(self.vessel.M, self.Ka, f.dc_gain if f.n_a else np.zeros((0, 0)), f.Pi)


def design_pole_placement(spec: PolePlacementSpec) -> Design:
    """Gains (5.59)-(5.61) and the closed loop of ``spec``."""
    v, t = spec.vessel, spec.tuning
    M_a = spec.M_a
    with np.errstate(over="ignore", invalid="ignore"):
        tun = pole_placement(v.D, t.Omega, t.Lambda, M_a, Ki=t.Ki, Ki_bar=t.Ki_bar)
    overflow = [k for k, g in (("Ki", tun.Ki), ("Kp", tun.Kp), ("Kd", tun.Kd)) if not np.all(np.isfinite(g))]
    if overflow:
        raise SpecError(str(spec.path), "tuning", "a tuning whose gains (5.59)-(5.61) are finite numbers",
                        f"{', '.join(overflow)} overflowing float64 (Omega_rad_s {np.diag(t.Omega).tolist()}, "
                        f"Lambda {np.diag(t.Lambda).tolist()})")
    cl = closed_loop(v.M, v.D, tun.Ki, tun.Kp, tun.Kd, spec.Ka, spec.filter, v.G)
    return Design(name=spec.name, method=METHOD, vessel=v, Ki=tun.Ki, Kp=tun.Kp, Kd=tun.Kd, Ka=spec.Ka,
                  filter=spec.filter, tuning=t, closed_loop=cl, channels=spec.analysis.channels,
                  rmax_rtol=spec.analysis.rmax_rtol, robust_lyapunov=spec.analysis.robust_lyapunov,
                  description=spec.description, spec_path=spec.path,
                  spec_sha256=spec.sha256, M_a=M_a)
