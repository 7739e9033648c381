"""LMI optimum vs independent Riccati optima (game Riccati bisection for H-inf, LQR for H2),
achieved norms of the returned K, tightness (thesis (5.31), (5.33); refs in lmi_reference)."""

import numpy as np
import pytest

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.core.errors import InfeasibleError

from lmi_reference import generic_plants, h2_riccati_optimum, hinf_riccati_optimum

PLANTS = generic_plants()
NAMES = sorted(PLANTS)


def _ref(p, obj):
    args = (p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    return hinf_riccati_optimum(*args) if obj == "hinf" else h2_riccati_optimum(*args)


def _achieved(p, K, obj):
    A, C = p.A - p.B_u @ K, p.C_z - p.D_zu @ K
    return hinf_hamiltonian(A, p.B_w, C).value if obj == "hinf" else h2(A, p.B_w, C)


def test_plants_have_cross_terms_and_one_is_ill_conditioned():
    assert len(PLANTS) >= 5
    for p in PLANTS.values():
        assert np.linalg.norm(p.C_z.T @ p.D_zu) > 0
    assert np.linalg.cond(PLANTS["random4-illscaled"].A) > 1e6


@pytest.mark.parametrize("obj", ["hinf", "h2"])
@pytest.mark.parametrize("name", NAMES)
def test_optimum_matches_riccati(name, obj):
    p = PLANTS[name]
    ref = _ref(p, obj)
    r = LmiSynthesiser(p, DesignGoals(obj)).solve()
    bound = r.objective_value
    achieved = _achieved(p, r.K, obj)
    assert abs(bound - ref) / ref < 1e-3          # LMI optimum = Riccati optimum
    assert abs(achieved - ref) / ref < 1e-3        # K achieves it (independent norm)
    assert achieved <= bound                       # the bound is never below the achieved norm
    assert bound >= ref * (1 - 1e-6)               # no bound below the true optimum


@pytest.mark.parametrize("obj", ["hinf", "h2"])
@pytest.mark.parametrize("name", ["random4", "random4-illscaled", "supply-vessel-dp"])
def test_tightness(name, obj):
    p = PLANTS[name]
    ref = _ref(p, obj)
    with pytest.raises(InfeasibleError) as ei:
        LmiSynthesiser(p, DesignGoals(obj, **{f"{obj}_bound": 0.999 * ref})).solve()
    assert ei.value.exit_code == 4
    assert ("H-inf bound" if obj == "hinf" else "H2 bound") in ei.value.message
    r = LmiSynthesiser(p, DesignGoals(obj, **{f"{obj}_bound": 1.001 * ref})).solve()
    assert abs(r.objective_value - ref) <= 1e-3 * ref        # the minimised norm reaches the optimum
    assert abs(_achieved(p, r.K, obj) - ref) <= 1e-3 * ref


def test_pure_objectives_are_the_riccati_optimum_certified():
    """A pure H-inf or H2 objective is answered by the Riccati design (dpdesign/control/lmi/riccati.py)
    and equals the independent Riccati optimum of tests/lmi_reference.py to 1e-4 (H-inf, at the
    default suboptimality 1e-5) and 1e-7 (H2), with every LMI re-checked in float64 and the closed
    loop certified independently; a multiobjective design reports it as its lower bound."""
    from dpdesign.control.lmi.objectives import DesignGoals
    from dpdesign.control.lmi.regions import half_plane
    from dpdesign.control.lmi.synthesis import LmiSynthesiser

    from lmi_reference import generic_plants, h2_riccati_optimum, hinf_riccati_optimum

    for name, p in generic_plants().items():
        r2 = LmiSynthesiser(p, DesignGoals("h2")).solve()
        assert r2.solver == "riccati" and r2.certificate.ok, name
        assert r2.h2_bound == pytest.approx(h2_riccati_optimum(p.A, p.B_u, p.B_w, p.h2_C, p.h2_D), rel=1e-7), name
        ri = LmiSynthesiser(p, DesignGoals("hinf")).solve()
        opt = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
        assert ri.certificate.ok and opt <= ri.hinf_bound <= opt * (1 + 1e-4), name
        assert ri.certificate.hinf_achieved <= ri.hinf_bound
    p = generic_plants()["unstable6"]
    multi = LmiSynthesiser(p, DesignGoals("hinf", region=(half_plane(0.5),))).solve()
    assert multi.single_objective_optimum == pytest.approx(hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu),
                                                           rel=1e-6)
    assert multi.hinf_bound >= multi.single_objective_optimum
