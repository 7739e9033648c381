"""Observer design from a typed spec: gains (4.4.3) -> observer r_max (Thm 4.2) -> optional
4.3 structured-P check (Thm 4.1).  No file I/O: the spec is parsed by
:mod:`dpdesign.files.observer_spec`, the gain file written by :mod:`dpdesign.files.observer_gains`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.certify.rmax import RmaxResult, RmaxSolver
from dpdesign.core.errors import InfeasibleError
from dpdesign.observer.consistent import (
    ConsistentObserver,
    StructuredPResult,
    consistent_observer,
    structured_p_certificate,
)
from dpdesign.observer.model import ObserverSystem, SimplifiedModel, observer_system
from dpdesign.observer.spec import ObserverSpec
from dpdesign.observer.tuning import SimplifiedTuning, tune_simplified


@dataclass
class ObserverDesign:
    """The simplified observer of 4.4 designed from a spec."""

    spec: ObserverSpec
    model: SimplifiedModel
    tuning: SimplifiedTuning
    system: ObserverSystem


@dataclass
class ObserverSynthResult:
    name: str
    design: ObserverDesign
    rmax: RmaxResult
    consistent: ConsistentObserver | None
    structured: StructuredPResult | None

    @property
    def spec(self) -> ObserverSpec:
        return self.design.spec


def design_observer(spec: ObserverSpec, free: bool = True) -> ObserverDesign:
    """Model and gains of the simplified observer for a loaded spec."""
    v = spec.vessel
    model = SimplifiedModel(v.M, v.D, v.G, spec.Tb_inv, spec.sensors, spec.position.wave,
                            spec.velocity.wave if spec.velocity else None,
                            spec.acceleration.wave if spec.acceleration else None)
    tun = tune_simplified(model, spec.position.notch, spec.velocity.notch if spec.velocity else None,
                          spec.acceleration.notch if spec.acceleration else None,
                          spec.acceleration.weight if spec.acceleration else None, spec.omega_b, free)
    from dpdesign.observer.assumptions import require_commuting

    require_commuting("A3b", {"K11": tun.gains.K11, "K21": tun.gains.K21, "K31": tun.gains.K31},
                      file=str(spec.path), key="wave_models.position")
    return ObserverDesign(spec, model, tun, observer_system(model, tun.gains))


def observer_rmax(system: ObserverSystem, rtol: float = 1e-3) -> RmaxResult:
    """Certified observer r_max of Theorem 4.2 (4.92) with the shared certified solver."""
    ev = np.linalg.eigvals(system.A)
    if np.max(ev.real) >= 0:
        raise InfeasibleError(
            f"the observer error dynamics A_z (4.90) is not Hurwitz (largest real part {np.max(ev.real):.3g}); "
            "Theorem 4.2 needs A_z Hurwitz.  With an acceleration weight K_f = 1 and an integrating bias the "
            "surge/sway bias is unobservable at low frequency: use a weight below 1")
    return RmaxSolver(rtol=rtol).solve(system.A, system.S_z, system.mirror)


def consistent_from_spec(spec: ObserverSpec) -> ConsistentObserver:
    """The 4.3 observer built from the same spec (its assumption checks raise on violation)."""
    c = spec.consistent
    v = spec.vessel
    vel_wc = spec.velocity.notch.omega_c_rad_s if spec.velocity else None
    return consistent_observer(v.M, v.D, v.G, c.Tb_inv, spec.sensors, spec.position.wave, spec.position.notch,
                               vel_wc, c.accel_weight, spec.omega_b, file=str(spec.path))


def synthesize_observer(spec: ObserverSpec) -> ObserverSynthResult:
    """Tune the observer of ``spec``, certify its r_max and (if asked) check the 4.3 structured P."""
    design = design_observer(spec)
    rmax = observer_rmax(design.system, spec.rmax_rtol)
    cons = struct = None
    if spec.consistent is not None:
        cons = consistent_from_spec(spec)
        struct = structured_p_certificate(cons, *spec.consistent.yaw_rate_range_rad_s)
    return ObserverSynthResult(spec.name, design, rmax, cons, struct)
