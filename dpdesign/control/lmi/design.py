"""LMI designs from typed specs (thesis 5.3.2): the DP plant of (5.20)-(5.23), (5.44) with
acceleration feedback as decision variable (:class:`DpLmiSpec`), and any LTI plant (5.29)
(:class:`LtiPlantSpec`).  Synthesis and its certificates are :mod:`.synthesis`; the spec
files are read by :mod:`dpdesign.files.lmi_spec`, the gain files written by
:mod:`dpdesign.files.gainfile`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dpdesign.certify.norms import channel_norms
from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.analysis import Analysis, analysis_rmax
from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.control.design import AnalysisSettings, Design
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.pdl_synthesis import pdl_lmi_synthesis
from dpdesign.control.lmi.plant import DpPlant, LtiPlant, dp_plant
from dpdesign.control.lmi.robust_synthesis import (
    INTERIOR_SAMPLES,
    INTERIOR_SEED,
    RobustLmiResult,
    robust_lmi_synthesis,
)
from dpdesign.control.lmi.synthesis import LmiResult, LmiSynthesiser, SynthesisOutcome
from dpdesign.core.errors import NotCertifiedError, SpecError, TimeLimitError
from dpdesign.core.spec import TypedSpec
from dpdesign.modelling.loading import interior_points
from dpdesign.modelling.vessel import Vessel

METHOD = "lmi"
#: the ``kind`` of a spec (and gain file) for any LTI plant (5.29)
LTI_KIND = "lti-plant"
#: the values of DpLmiSpec.robust_lyapunov (``design.robust: true`` / ``parameter_dependent``)
LYAPUNOV_COMMON = "common"
LYAPUNOV_PARAMETER_DEPENDENT = "parameter_dependent"


@dataclass(frozen=True, kw_only=True)
class LtiPlantSpec(TypedSpec):
    """A validated ``kind: lti-plant`` spec: the plant (5.29) and the design goals."""

    plant: LtiPlant
    goals: DesignGoals


@dataclass(frozen=True, kw_only=True)
class DpLmiSpec(TypedSpec):
    """A validated ``method: lmi`` controller spec: vessel, filter, disturbance sizes, the
    performance-output weights (H-inf and optionally a separate H2 output) and the goals."""

    vessel: Vessel
    filter: AccelerationFilter
    disturbances: dict[str, float]
    hinf_weights: dict[str, float] | None
    h2_weights: dict[str, float] | None
    goals: DesignGoals
    analysis: AnalysisSettings
    #: design one K for every vertex of the vessel's loading set (:mod:`.robust_synthesis`)
    robust: bool = False
    #: the Lyapunov matrices of a robust design: one common X (``design.robust: true``), or one X_i per
    #: vertex with a common slack (``design.robust: parameter_dependent``, :mod:`.pdl_synthesis`)
    robust_lyapunov: str = "common"


@dataclass
class LtiLmiDesign:
    """The LMI design u = -K x of an LTI plant with its closed loop (5.30): A, B, C, D, C2."""

    spec: LtiPlantSpec
    result: LmiResult
    closed_loop: dict[str, np.ndarray]


@dataclass
class DpLmiDesign:
    """The LMI design of a DP plant, with the same analysis as every commutating design."""

    spec: DpLmiSpec
    result: LmiResult
    dp: DpPlant
    design: Design
    analysis: Analysis
    norm_notes: list[str] = field(default_factory=list)
    #: the robust synthesis over the loading set (``design.robust: true``), or None
    robust: RobustLmiResult | None = None


#: advice on the scaling of a DP spec after numerical trouble (the spec's own keys)
DP_SCALING_ADVICE = ("rescale the disturbances and weights: give 'disturbances' as the size of a typical disturbance "
                     "(N, N m; e.g. 1e5 N and 1e7 N m for a 5000 t vessel) and the 'performance' weights (1/unit) so "
                     "that such a disturbance moves each weighted output by about one (forces weighted about "
                     "1/disturbance size)")


def synthesise_goals(plant: LtiPlant, goals: DesignGoals, rtol: float, path: Path | None,
                     scaling_advice: str | None = None) -> LmiResult:
    """:class:`~.synthesis.LmiSynthesiser` for the plant and goals (a goal the plant cannot pose
    is a spec error naming the ``design`` section); raises NumericalError / InfeasibleError, and
    TimeLimitError (exit 5) when the goals' time budget ran out, also when a certified point was found
    by then (its bound is in the message and the error's ``best``; a design whose search did not finish
    is not a spec's answer).  ``scaling_advice``: how to rescale this kind of spec, the first advice
    after numerical trouble."""
    try:
        syn = LmiSynthesiser(plant, goals, rmax_rtol=rtol,
                             **({} if scaling_advice is None else {"scaling_advice": scaling_advice}))
    except ValueError as exc:
        raise SpecError(str(path), "design", "a well-posed design", str(exc)) from None
    res = syn.solve()
    if res.outcome is SynthesisOutcome.TIME_LIMIT:
        name = "H-inf" if goals.objective == "hinf" else "H2"
        raise TimeLimitError(f"{path}: time limit of {goals.time_limit_s:g} s reached after {res.synthesis_s:.1f} s "
                             f"and {len(res.attempts)} solver calls: the search did not finish. The best design "
                             f"certified by then has the {name} bound {res.objective_value:.8g} "
                             f"(||K||_2 = {res.gain_norm:.4g}); a lower one may exist. No gain file written: give "
                             "more time (--time-limit / design.time_limit_s)", best=res)
    return res


def design_lti_lmi(spec: LtiPlantSpec) -> LtiLmiDesign:
    r = synthesise_goals(spec.plant, spec.goals, DEFAULT_RTOL, spec.path)
    return LtiLmiDesign(spec, r, spec.plant.closed_loop(r.K))


def design_dp_lmi(spec: DpLmiSpec) -> DpLmiDesign:
    """Synthesise the DP plant's state feedback, split it into Ki, Kp, Kd, Ka and analyse the
    closed loop (5.50) like a pole-placement design (its r_max: :func:`~dpdesign.control.analysis.analysis_rmax`,
    the certificate's when it has one)."""
    vessel, filt, an = spec.vessel, spec.filter, spec.analysis
    hinf_w, h2_w = spec.hinf_weights, spec.h2_weights
    dp = dp_plant(vessel.M, vessel.D, filt, vessel.G, spec.disturbances, hinf_w or h2_w, h2_w if hinf_w else None)
    rob = None
    if spec.robust:
        # one K for the nominal plant and every vertex of the loading set (same filter and weights)
        verts = vessel.loading.vertices
        plants = [dp_plant(v.M, v.D, filt, vessel.G, spec.disturbances, hinf_w or h2_w, h2_w if hinf_w else None).plant
                  for v in verts]
        inside = None
        if spec.goals.uses_h2:     # evidence for the guaranteed H2 cost: seeded random loadings inside the set
            inside = [(v.name, dp_plant(v.M, v.D, filt, vessel.G, spec.disturbances, hinf_w or h2_w,
                                        h2_w if hinf_w else None).plant)
                      for v, _ in interior_points(vessel.loading, INTERIOR_SAMPLES, INTERIOR_SEED)]
        if spec.robust_lyapunov == LYAPUNOV_PARAMETER_DEPENDENT:
            rob = pdl_lmi_synthesis(dp.plant, plants, [v.name for v in verts], spec.goals,
                                    an.rmax_rtol).as_robust(dp.plant, spec.goals)
        else:
            rob = robust_lmi_synthesis(dp.plant, plants, [v.name for v in verts], spec.goals, an.rmax_rtol, inside)
        r = rob.result
    else:
        r = synthesise_goals(dp.plant, spec.goals, an.rmax_rtol, spec.path, DP_SCALING_ADVICE)
    gains = dp.split_gain(r.K)
    cl = closed_loop(vessel.M, vessel.D, gains["Ki"], gains["Kp"], gains["Kd"], gains["Ka"], filt, vessel.G)
    rm = analysis_rmax(cl, an.rmax_rtol, None if r.certificate is None else r.certificate.rmax)
    norms, norm_notes = {}, []
    for inp, out in an.channels:
        ch = cl.channel(inp, out)
        try:
            cn = channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D)
        except NotCertifiedError as exc:  # the KYP cross-check failed; the Hamiltonian value stands
            cn = channel_norms(ch.label, ch.A, ch.B, ch.C, ch.D, lmi=False)
            norm_notes.append(f"{ch.label}: bounded-real LMI cross-check not certified ({exc.message}); "
                              "H-inf from the Hamiltonian iteration only")
        norms[f"{inp}->{out}"] = (inp, out, cn)
    design = Design(name=spec.name, method=METHOD, vessel=vessel, Ki=gains["Ki"], Kp=gains["Kp"], Kd=gains["Kd"],
                    Ka=gains["Ka"], filter=filt, tuning=None, closed_loop=cl, channels=an.channels,
                    rmax_rtol=an.rmax_rtol, robust_lyapunov=an.robust_lyapunov, description=spec.description,
                    spec_path=spec.path,
                    spec_sha256=spec.sha256, M_a=None)
    return DpLmiDesign(spec, r, dp, design, Analysis(cl.poles, rm, norms), norm_notes, rob)
