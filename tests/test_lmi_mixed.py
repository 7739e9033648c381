"""Mixed H2 + H-inf designs over one common X (thesis 5.3.2): the gamma^2-normalised
bounded-real LMI makes the feasible set independent of the internal output/state/input
scalings (dpdesign.control.lmi.objectives.hinf_form); bounds 1.5 x each single optimum are
feasible and every certified bound holds on the closed loop, by methods the synthesis's own
certificate does not use (the bounded-real LMI for H-inf, scipy's Lyapunov solver for H2)."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from dpdesign.certify.norms import hinf_lmi
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.synthesis import LmiSynthesiser

from lmi_reference import generic_plants, h2_riccati_optimum, hinf_riccati_optimum

PLANTS = generic_plants()


def _optima(p):
    args = (p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    return hinf_riccati_optimum(*args), h2_riccati_optimum(*args)


@pytest.mark.parametrize("obj", ["hinf", "h2"])
@pytest.mark.parametrize("name", ["random4", "unstable6", "two-mass", "supply-vessel-dp"])
def test_mixed_bounds_1p5_times_single_optima_feasible_and_certified(name, obj):
    p = PLANTS[name]
    gi, g2 = _optima(p)
    goals = DesignGoals(obj, hinf_bound=1.5 * gi, h2_bound=1.5 * g2)
    r = LmiSynthesiser(p, goals).solve()
    # the closed loop's norms, by other methods than the certificate's, are below the bounds
    A, C = p.A - p.B_u @ r.K, p.C_z - p.D_zu @ r.K
    assert hinf_lmi(A, p.B_w, C).value <= r.hinf_bound * (1 + 1e-5)
    W = solve_continuous_lyapunov(A, -p.B_w @ p.B_w.T)
    assert np.sqrt(np.trace(C @ W @ C.T)) <= r.h2_bound * (1 + 1e-9)
    # the minimised norm is at least its single-objective optimum and at most its bound
    single = gi if obj == "hinf" else g2
    assert single * (1 - 1e-6) <= r.objective_value <= 1.5 * single


@pytest.mark.parametrize("name", ["random4", "unstable6"])
def test_mixed_optimum_does_not_depend_on_internal_scaling(name):
    """Same mixed optimum with the conditioning scaling, without it, and with the H-inf and H2
    output scalings changed by factors of 16 and 1/8 (exact congruences of the gamma^2 form).
    With the linear-in-gamma form over a common X, unstable6 came out infeasible without
    scaling at 1.5 x the single optima."""
    p = PLANTS[name]
    gi, g2 = _optima(p)
    goals = DesignGoals("hinf", h2_bound=1.5 * g2)
    vals = []
    for variant in ("scaled", "identity", "outputs"):
        syn = LmiSynthesiser(p, goals, scale=(variant != "identity"), independent=False)
        if variant == "outputs":
            sc = replace(syn.scalings[0], g_inf=16.0 * syn.scalings[0].g_inf, g_2=syn.scalings[0].g_2 / 8.0)
            syn.scalings[0] = sc
            syn.scaled[0] = sc.scale_plant(p)
        r = syn.solve()
        assert r.h2_bound <= 1.5 * g2
        vals.append(r.hinf_bound)
    assert max(vals) / min(vals) - 1 < 1e-4, vals


def test_mixed_uses_the_squared_form_and_pure_designs_the_linear_one():
    p = PLANTS["random4"]
    syn = LmiSynthesiser(p, DesignGoals("hinf", h2_bound=10.0), independent=False)
    v, _ = syn.problem(0, ("h2_bound",), "hinf", "direct")
    assert v.hinf_form == "square"
    v, _ = syn.problem(0, (), "hinf", "direct")
    assert v.hinf_form == "linear"
