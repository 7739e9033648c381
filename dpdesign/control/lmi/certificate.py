"""Independent certificates of an LMI design (issue 3, item 3), computed from the closed
loop A_cl = A - B_u K alone, in the original coordinates:

* the closed-loop poles lie in every region piece (5.34)-(5.35) (lambda_max f_D(p) < 0);
* the H-inf norm by the Hamiltonian level-set iteration (:func:`dpdesign.certify.norms.hinf_hamiltonian`,
  App. A) and the H2 norm from the controllability Gramian (:func:`dpdesign.certify.norms.h2`) are at
  most the bounds the synthesis reports;
* the certified r_max of Corollary 5.1 (:class:`dpdesign.certify.rmax.RmaxSolver`, its own
  bisection, scaling and float64 re-check) is at least the prescribed value.  From
  :data:`dpdesign.certify.rmax.RATE_ONLY_STATES` states the bisection (about 20 margin SDPs: 27 s at
  40 states, far more at 80) is replaced by one SCS margin SDP at the prescribed rate, polished and re-checked in float64
  (:meth:`~dpdesign.certify.rmax.RmaxSolver.certify_rate`): the certified value is then a lower bound of
  at least the prescribed rate, not the resolved bracket (the full bisection runs only if it fails).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.certify.rmax import RATE_ONLY_STATES, RmaxResult, RmaxSolver
from dpdesign.control.closedloop import sorted_poles
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import PoleCheck, check_poles


@dataclass
class IndependentCertificate:
    """Closed-loop facts checked against the synthesis' promises."""

    poles: np.ndarray
    pole_check: PoleCheck
    hinf_achieved: float | None
    h2_achieved: float | None
    rmax: RmaxResult | None
    failures: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures

    def as_dict(self) -> dict:
        d = {"poles": [[float(p.real), float(p.imag)] for p in self.poles],
             "region_margins": dict(self.pole_check.margins),
             "hinf_achieved": self.hinf_achieved, "h2_achieved": self.h2_achieved,
             "failures": list(self.failures), "ok": self.ok}
        if self.rmax is not None:
            d["rmax_certified_rad_s"] = self.rmax.rmax_rad_s
            d["rmax_certified_deg_s"] = self.rmax.rmax_deg_s
            d["rmax_bracket_rad_s"] = [self.rmax.rmax_rad_s, self.rmax.upper_rad_s]
        return d


def certify_closed_loop(p: LtiPlant, goals: DesignGoals, K: np.ndarray, hinf_bound: float | None,
                        h2_bound: float | None, rmax_rtol: float = 1e-3,
                        mirror: np.ndarray | None = None, time_left=None) -> IndependentCertificate:
    """Check every promise of ``goals`` (with the reported bounds) on the closed loop of ``K``.

    ``time_left()`` (the synthesis' budget, None: none): the one-rate r_max solve of 40 states and more gets
    the time left, and when it does not certify the bisection (minutes at 80 states) is not started: the
    r_max promise then fails here instead.

    ``mirror``: a +/-1 state signature J (:func:`dpdesign.control.lmi.conic.mirror_signature`); the
    r_max bisection uses its symmetry reduction only if J A_cl J = A_cl and J S_T J = -S_T
    hold exactly (:class:`dpdesign.certify.rmax.RmaxSolver` checks that), and verifies its
    certificate on both inequalities (5.28) regardless."""
    cl = p.closed_loop(K)
    A = cl["A"]
    poles = sorted_poles(A)
    failures: list[str] = []
    if np.max(poles.real) >= 0:
        failures.append(f"closed loop not Hurwitz (pole with real part {np.max(poles.real):.4g})")
        return IndependentCertificate(poles, check_poles(poles, goals.region), None, None, None, failures)
    pc = check_poles(poles, goals.region)
    for label, mgn in pc.margins.items():
        if not mgn < 0:
            failures.append(f"a closed-loop pole lies outside the region piece '{label}' (margin {mgn:.3g})")
    g_ach = nu_ach = None
    if hinf_bound is not None:
        g_ach = float(hinf_hamiltonian(A, cl["B"], cl["C"], cl["D"]).value)
        if not g_ach <= hinf_bound:
            failures.append(f"H-inf norm of the closed loop {g_ach:.8g} exceeds the reported bound {hinf_bound:.8g}")
    if h2_bound is not None:
        nu_ach = float(h2(A, cl["B"], cl["C2"]))
        if not nu_ach <= h2_bound:
            failures.append(f"H2 norm of the closed loop {nu_ach:.8g} exceeds the reported bound {h2_bound:.8g}")
    rm = None
    if goals.rmax_rad_s is not None:
        solver = RmaxSolver(rtol=rmax_rtol)
        fast = p.n >= RATE_ONLY_STATES
        rm = solver.certify_rate(A, p.S_T, goals.rmax_rad_s, time_limit=time_left) if fast else None
        if rm is None and fast and time_left is not None:
            failures.append(f"r_max not certified at the prescribed {goals.rmax_rad_s:.6g} rad/s by the independent "
                            "margin SDP (the bisection is not started under a time budget)")
            return IndependentCertificate(poles, pc, g_ach, nu_ach, None, failures)
        if rm is None:
            rm = solver.solve(A, p.S_T, mirror=mirror)
        if not rm.rmax_rad_s >= goals.rmax_rad_s:
            failures.append(f"certified r_max of the closed loop {rm.rmax_rad_s:.6g} rad/s is below the "
                            f"prescribed {goals.rmax_rad_s:.6g} rad/s")
    return IndependentCertificate(poles, pc, g_ach, nu_ach, rm, failures)
