"""The Riccati route of a pure H-inf objective at 40 and 80 states (issue 14): the gamma-iteration
bracket of dpdesign/control/lmi/riccati.py (ordered Schur form of the game Hamiltonian) against the
independent reference bisection of tests/lmi_reference.py (scipy's solve_continuous_are), and the
certified design against that optimum.  These plants' optimal P is singular (the stable modes the
performance output does not see), which the feasibility test must accept to round-off."""

import numpy as np
import pytest

from dpdesign.control.lmi import riccati
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.synthesis import LmiSynthesiser

from lmi_reference import hinf_riccati_optimum

#: how far above the optimum the certified level may be: the issue's 1e-4 (the design at the default
#: suboptimality 1e-5; at 40 and 80 states the float64 re-check cannot tell at that level, and the
#: double-double certificate of dpdesign/certify/brl.py certifies 1.4e-5 above the optimum)
CERTIFIED_RTOL = {40: 1e-4, 80: 1e-4}


@pytest.mark.parametrize("n", [40, pytest.param(80, marks=pytest.mark.slow)])
def test_gamma_bracket_contains_the_reference_optimum(n):
    p = random_plant(n)
    ref = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu, rtol=1e-9)
    lo, hi = riccati.gamma_bracket(p)
    assert lo <= ref * (1 + 1e-9) and ref <= hi * (1 + 1e-7)
    # GAMMA_RTOL wide, widened by 1e-6 steps where scipy's solver (that poses the design) disagrees at hi
    assert hi - lo <= 1e-5 * hi


@pytest.mark.parametrize("n", [40, pytest.param(80, marks=pytest.mark.slow)])
def test_pure_hinf_is_the_certified_riccati_design(n):
    p = random_plant(n)
    res = LmiSynthesiser(p, DesignGoals("hinf")).solve()
    ref = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    assert res.solver == "riccati" and res.certificate.ok
    assert all(c.ok for c in res.lmi_checks.values())
    # never below the optimum (a certified level is an upper bound of the achieved norm, which is at
    # least the optimum), and within CERTIFIED_RTOL[n] above it
    assert ref * (1 - 1e-7) <= res.certificate.hinf_achieved <= res.hinf_bound <= ref * (1 + CERTIFIED_RTOL[n])
    assert res.single_objective_optimum == pytest.approx(ref, rel=1e-6)
    assert res.gain_norm == pytest.approx(float(np.linalg.norm(res.K, 2)))
    # certified by the closed loop's double-double bounded-real certificate (the float64 one fails there)
    assert res.lmi_checks["hinf_brl_riccati"].arithmetic == "double-double"
