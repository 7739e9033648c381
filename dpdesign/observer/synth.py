"""Observer design from a typed spec: gains (4.4.3; the free gains by the critical-lf rule or by
the LMI of :mod:`dpdesign.observer.lmi_gains`) -> observer r_max (Thm 4.2) -> optional 4.3
structured-P check (Thm 4.1, with the same free gains).  No file I/O: the spec is parsed by
:mod:`dpdesign.files.observer_spec`, the gain file written by :mod:`dpdesign.files.observer_gains`."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from dpdesign.certify.rmax import RmaxResult, RmaxSolver
from dpdesign.core.errors import InfeasibleError
from dpdesign.observer.consistent import (
    ConsistentObserver,
    StructuredPResult,
    check_assumptions,
    consistent_observer,
    structured_p_certificate,
)
from dpdesign.observer.lmi_gains import LmiGainResult, LmiObjective, synthesise_free_gains
from dpdesign.observer.lmi_noise import synthesise_noise_gains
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
    #: the LMI synthesis of the free gains (``free_gains: {rule: lmi}``); ``tuning.gains`` then
    #: holds the synthesised K31, K61 and ``tuning.free`` the critical-lf starting point
    lmi: LmiGainResult | None = None

    @property
    def method(self) -> str:
        return ("pole placement 4.4.3, free gains by the critical-lf rule" if self.lmi is None else
                "pole placement 4.4.3, free gains by LMI synthesis "
                f"(Theorem 4.2, objective {self.lmi.objective.value})")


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
    """Model and gains of the simplified observer of 4.4 for a loaded spec: the notch pole placement
    of 4.4.3, the free gains by the spec's rule (``critical-lf``, or the LMI synthesis of
    ``free_gains: {rule: lmi}``), and the error dynamics A_z (4.90) as a state space.

    Parameters
    ----------
    spec : ObserverSpec
        A parsed observer spec (:func:`dpdesign.load_spec` or
        :func:`dpdesign.files.observer_spec.load_observer_spec`).
    free : bool
        Design the free gains (K31, K61) by the spec's rule; ``False`` keeps the critical-lf
        starting point and skips an LMI synthesis.

    Returns
    -------
    ObserverDesign
        The ``spec``, the simplified ``model``, the ``tuning`` (notch and free gains) and the
        ``system`` (inputs the measurements ``y_*`` and the thrust ``tau_*``, outputs the estimates),
        with the LMI synthesis record ``lmi`` when one ran.

    Raises
    ------
    dpdesign.core.errors.SpecError
        The gains break the commuting assumption A3b (named with the spec's file and key).
    dpdesign.core.errors.InfeasibleError
        The LMI synthesis of the free gains has no solution.
    dpdesign.core.errors.NumericalError
        No solver attempt of that synthesis gives a certified answer.

    Examples
    --------
    >>> from dpdesign.files.observer_spec import load_observer_spec
    >>> d = design_observer(load_observer_spec("specs/observers/cs2-position.yaml"))
    >>> d.system.A.shape, d.system.inputs[:3], d.system.outputs[:3]
    ((21, 21), ['y_x', 'y_y', 'y_psi'], ['x_hat', 'y_hat', 'psi_hat'])
    """
    v = spec.vessel
    model = SimplifiedModel(v.M, v.D, v.G, spec.Tb_inv, spec.sensors, spec.position.wave,
                            spec.velocity.wave if spec.velocity else None,
                            spec.acceleration.wave if spec.acceleration else None)
    tun = tune_simplified(model, spec.position.notch, spec.velocity.notch if spec.velocity else None,
                          spec.acceleration.notch if spec.acceleration else None,
                          spec.acceleration.weight if spec.acceleration else None, spec.omega_b, free,
                          spec.zeta_b)
    from dpdesign.observer.assumptions import require_commuting

    require_commuting("A3b", {"K11": tun.gains.K11, "K21": tun.gains.K21, "K31": tun.gains.K31},
                      file=str(spec.path), key="wave_models.position")
    if spec.lmi is None or not free:
        return ObserverDesign(spec, model, tun, observer_system(model, tun.gains))
    synth = synthesise_noise_gains if spec.lmi.objective is LmiObjective.NOISE else synthesise_free_gains
    lmi = synth(model, tun.gains, spec.lmi, spec.vessel.yaw_rate_limit_rad_s, spec.rmax_rtol)
    tun = replace(tun, gains=lmi.gains)
    require_commuting("A3b", {"K31": tun.gains.K31}, file=str(spec.path), key="free_gains")
    return ObserverDesign(spec, model, tun, lmi.system, lmi)


def observer_rmax(system: ObserverSystem, rtol: float = 1e-3) -> RmaxResult:
    """Certified observer r_max of Theorem 4.2 (4.92) with the shared certified solver."""
    ev = np.linalg.eigvals(system.A)
    if np.max(ev.real) >= 0:
        raise InfeasibleError(
            f"the observer error dynamics A_z (4.90) is not Hurwitz (largest real part {np.max(ev.real):.3g}); "
            "Theorem 4.2 needs A_z Hurwitz.  With an acceleration weight K_f = 1 and an integrating bias the "
            "surge/sway bias is unobservable at low frequency: use a weight below 1")
    return RmaxSolver(rtol=rtol).solve(system.A, system.S_z, system.mirror)


def consistent_from_spec(spec: ObserverSpec, design: ObserverDesign | None = None) -> ConsistentObserver:
    """The 4.3 observer built from the same spec (its assumption checks raise on violation); with an
    LMI design its K31 and K41 are the synthesised K31, K61 (the Theorem 4.1 check then covers them)."""
    c = spec.consistent
    v = spec.vessel
    vel_wc = spec.velocity.notch.omega_c_rad_s if spec.velocity else None
    cons = consistent_observer(v.M, v.D, v.G, c.Tb_inv, spec.sensors, spec.position.wave, spec.position.notch,
                               vel_wc, c.accel_weight, spec.omega_b, file=str(spec.path))
    if design is None or design.lmi is None:
        return cons
    g = replace(cons.gains, K31=design.tuning.gains.K31.copy(), K41=design.tuning.gains.K61.copy())
    check_assumptions(v.D, c.Tb_inv, spec.position.wave, spec.sensors, g, str(spec.path))
    return replace(cons, gains=g)


def synthesise_observer(spec: ObserverSpec) -> ObserverSynthResult:
    """Tune the observer of ``spec``, certify its r_max and (if asked) check the 4.3 structured P."""
    design = design_observer(spec)
    rmax = design.lmi.rmax if design.lmi is not None else observer_rmax(design.system, spec.rmax_rtol)
    cons = struct = None
    if spec.consistent is not None:
        cons = consistent_from_spec(spec, design)
        struct = structured_p_certificate(cons, *spec.consistent.yaw_rate_range_rad_s)
    return ObserverSynthResult(spec.name, design, rmax, cons, struct)
