"""Each solve strategy of the LMI synthesis (dpdesign/control/lmi/strategies/) on its own: which problems
its ``accepts`` takes (the rules documented in control/lmi/central.py ``applies``, objectives.py
``DesignGoals.single_objective`` and the synthesiser's switches), and its ``solve`` on a small plant
checked against independent numbers: the game Riccati and LQR optima of tests/lmi_reference.py
(scipy's own Riccati solver, bisection), the Hamiltonian H-inf norm and the H2 norm of
dpdesign.certify.norms at the returned K, numpy eigenvalues for the pole region, numpy's SVD for
||K||_2, and, for the Riccati and central strategies, the LMI strategy's level on the same problem."""

import numpy as np
import pytest

from dpdesign.certify.norms import h2, hinf_hamiltonian, hinf_sweep
from dpdesign.control.lmi import advice, central
from dpdesign.control.lmi.central import CentralOutcome
from dpdesign.control.lmi.gainbound import GainBoundOrigin
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant, random_plant, random_unstable_plant
from dpdesign.control.lmi.regions import check_poles, disk, half_plane, min_damping
from dpdesign.control.lmi.strategies import (
    CHAIN,
    CentralStrategy,
    GainBoundStrategy,
    HighGain,
    LmiStrategy,
    RiccatiStrategy,
    StrategyName,
    accepted,
)
from dpdesign.control.lmi.strategies.gain_bound import level_search
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.core.errors import InfeasibleError

from lmi_reference import generic_plants, h2_riccati_optimum, hinf_riccati_optimum, rotation_plant

PLANTS = generic_plants()
#: half-planes and disks only: the central family's kind of region (central.KINDS)
REGION = (half_plane(0.05), disk(5.0))
#: a sector and a half-plane: the unbounded region whose H-inf infimum is approached by high gain
#: (tests/test_lmi_gainbound.py)
SECTOR = (min_damping(0.5), half_plane(0.5))

R, C, G, L = StrategyName.RICCATI, StrategyName.CENTRAL, StrategyName.GAIN_BOUND, StrategyName.LMI


def _ref(p: LtiPlant, obj: str) -> float:
    args = (p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    return hinf_riccati_optimum(*args) if obj == "hinf" else h2_riccati_optimum(*args)


def _achieved(p: LtiPlant, K: np.ndarray, obj: str) -> float:
    A, Cz = p.A - p.B_u @ K, p.C_z - p.D_zu @ K
    return hinf_hamiltonian(A, p.B_w, Cz).value if obj == "hinf" else h2(A, p.B_w, Cz)


# -- accepts ---------------------------------------------------------------------------------
ACCEPTS = {
    # a pure objective: its Riccati optimum, then the LMIs (no region: no central family; one objective:
    # nothing for the gain bound to make well-posed)
    "pure hinf": (PLANTS["random4"], DesignGoals("hinf"), {}, [R, L]),
    "pure h2": (PLANTS["random4"], DesignGoals("h2"), {}, [R, L]),
    "pure hinf, riccati off": (PLANTS["random4"], DesignGoals("hinf"), {"riccati": False}, [L]),
    # H-inf with half-planes and disks: the central family; a multiobjective design: the gain bound
    "hinf + half-plane/disk": (random_plant(8), DesignGoals("hinf", region=REGION), {}, [C, G, L]),
    "hinf + half-plane/disk, central off": (random_plant(8), DesignGoals("hinf", region=REGION),
                                            {"central": False}, [G, L]),
    "hinf + half-plane/disk, riccati off": (random_plant(8), DesignGoals("hinf", region=REGION),
                                            {"riccati": False}, [G, L]),
    "hinf + half-plane/disk, not well-posed": (random_plant(8), DesignGoals("hinf", region=REGION),
                                               {"well_posed": False}, [C, L]),
    # a sector is not a half-plane or disk; an H2 objective, an H-inf bound, a second norm: no central family
    "hinf + sector": (random_unstable_plant(6, 0), DesignGoals("hinf", region=SECTOR), {}, [G, L]),
    "h2 + half-plane/disk": (random_plant(8), DesignGoals("h2", region=REGION), {}, [G, L]),
    "hinf bound + half-plane/disk": (random_plant(8), DesignGoals("hinf", region=REGION, hinf_bound=10.0), {},
                                     [G, L]),
    "hinf + h2 bound + half-plane/disk": (random_plant(8), DesignGoals("hinf", region=REGION, h2_bound=10.0),
                                          {}, [G, L]),
    # a gain bound alone makes the design multiobjective; r_max goes to the central family only from 40 states
    "hinf + max_gain": (PLANTS["random4"], DesignGoals("hinf", max_gain=100.0), {}, [G, L]),
    "hinf + half-plane/disk + r_max, 9 states": (rotation_plant(), DesignGoals("hinf", region=REGION, rmax_rad_s=0.5),
                                                 {}, [G, L]),
}


@pytest.mark.parametrize("case", sorted(ACCEPTS))
def test_each_strategy_accepts_the_problems_it_should(case):
    p, goals, kw, want = ACCEPTS[case]
    syn = LmiSynthesiser(p, goals, **kw)
    assert accepted(CHAIN, syn) == want
    assert syn.central_applies is (C in want)
    assert LmiStrategy().accepts(syn)        # the last of the chain takes every problem


def test_the_central_family_is_the_design_from_40_states():
    assert central.CENTRAL_STATES == 40
    small, large = (LmiSynthesiser(random_plant(n), DesignGoals("hinf", region=REGION)) for n in (39, 40))
    assert not CentralStrategy().final(small) and CentralStrategy().final(large)
    assert CentralStrategy().accepts(small) and CentralStrategy().accepts(large)


# -- solve -----------------------------------------------------------------------------------
@pytest.mark.parametrize("obj", ["hinf", "h2"])
@pytest.mark.parametrize("name", ["random4", "unstable6"])
def test_riccati_strategy_reaches_the_independent_optimum_and_the_lmi_level(name, obj):
    """The Riccati strategy's certified level is the game Riccati / LQR optimum of lmi_reference (to its
    suboptimality 1e-5 and the certificate's back-off), never below it, achieved by its K; the LMI strategy
    (Clarabel, the same problem) certifies the same level to 1e-3."""
    p = PLANTS[name]
    ref = _ref(p, obj)
    res = RiccatiStrategy().solve(LmiSynthesiser(p, DesignGoals(obj)))
    assert res is not None and res.solver == "riccati" and res.certificate.ok
    level = res.objective_value
    assert ref * (1 - 1e-6) <= level <= ref * (1 + 1e-4)
    assert _achieved(p, res.K, obj) <= level
    assert res.single_objective_optimum == pytest.approx(ref, rel=1e-6)
    lmi = LmiStrategy().solve(LmiSynthesiser(p, DesignGoals(obj), riccati=False))
    assert lmi.solver == "CLARABEL" and lmi.certificate.ok
    assert lmi.objective_value >= ref * (1 - 1e-6)
    assert abs(lmi.objective_value - level) <= 1e-3 * ref


def test_central_strategy_certifies_a_member_in_the_region_at_the_lmi_level():
    """random_plant(8) with Re s < -0.05 and |s| < 5: the lowest central member has its poles in the region
    (numpy eigenvalues), a certified level above its swept norm and within 2e-4 of its Hamiltonian norm, and,
    the region being inactive there, within its excess 1e-5 of the unconstrained game Riccati optimum -- a
    lower bound of every design, so the LMI strategy's level on the same problem is no lower, and reaches
    it to 0.2 %."""
    p = random_plant(8)
    goals = DesignGoals("hinf", region=REGION)
    ctx = LmiSynthesiser(p, goals)
    res = CentralStrategy().solve(ctx)
    assert res is not None and res.solver == "riccati-central" and res.certificate.ok
    assert ctx.attempts[-1].status == CentralOutcome.CERTIFIED and "region inactive" in ctx.attempts[-1].note
    poles = np.linalg.eigvals(p.A - p.B_u @ res.K)
    assert np.max(poles.real) < -0.05 and np.max(np.abs(poles)) < 5.0
    swept, _ = hinf_sweep(p.A - p.B_u @ res.K, p.B_w, p.C_z - p.D_zu @ res.K)
    assert swept <= res.hinf_bound <= res.certificate.hinf_achieved * (1 + 2e-4)
    ref = _ref(p, "hinf")
    assert ref * (1 - 1e-6) <= res.hinf_bound <= ref * (1 + 2e-5)
    lmi = LmiStrategy().solve(LmiSynthesiser(p, goals, central=False))
    assert lmi.solver == "CLARABEL" and lmi.certificate.ok
    assert res.hinf_bound * (1 - 2e-5) <= lmi.hinf_bound <= res.hinf_bound * (1 + 2e-3)


def test_central_strategy_without_a_member_in_the_region_returns_none():
    """The region of tests/test_lmi_central.py that no member of random_plant(10) meets (decay 0.5, disk 3):
    None, the attempt says so, and the LMI strategy meets the region (numpy eigenvalues)."""
    p = random_plant(10, 0)
    goals = DesignGoals("hinf", region=(half_plane(0.5), disk(3.0)))
    ctx = LmiSynthesiser(p, goals)
    assert CentralStrategy().solve(ctx) is None
    assert [a.status for a in ctx.attempts] == [CentralOutcome.NO_MEMBER]
    res = LmiStrategy().solve(ctx)
    poles = np.linalg.eigvals(p.A - p.B_u @ res.K)
    assert np.max(poles.real) < -0.5 and np.max(np.abs(poles)) < 3.0


def _check_bounded(p: LtiPlant, res, kmax: float):
    assert res is not None and res.certificate.ok
    assert float(np.linalg.norm(res.K, 2)) <= kmax                                  # numpy's SVD
    assert check_poles(np.linalg.eigvals(p.A - p.B_u @ res.K), SECTOR).ok
    assert _achieved(p, res.K, "hinf") <= res.hinf_bound                           # Hamiltonian norm
    assert res.hinf_bound >= _ref(p, "hinf") * (1 - 1e-6)                          # game Riccati, no region


def test_gain_bound_strategy_bounds_a_high_gain_infimum():
    """random_unstable_plant(6, 0) with a sector: the LMI strategy watching for high gain stops (its X
    numerically singular); the gain-bound strategy returns a certified design with ||K||_2 within its
    automatic bound (1e3 ||K_LQR||_2) and a level above the solver's infimum; a spec bound of half that
    gain is met too, at a level no lower."""
    p = random_unstable_plant(6, 0)
    goals = DesignGoals("hinf", region=SECTOR)
    with pytest.raises(HighGain) as hg:
        LmiStrategy(watch_high_gain=True).solve(LmiSynthesiser(p, goals))
    ctx = LmiSynthesiser(p, goals)
    res = GainBoundStrategy().solve(ctx)
    assert res.gain_bound.origin is GainBoundOrigin.AUTOMATIC
    assert res.gain_bound.value == pytest.approx(1e3 * ctx.lqr_gain_norm, rel=1e-12)
    _check_bounded(p, res, res.gain_bound.value)
    assert hg.value.level <= res.hinf_bound
    tight = 0.5 * res.gain_norm
    ctx = LmiSynthesiser(p, DesignGoals("hinf", region=SECTOR, max_gain=tight))
    bounded = GainBoundStrategy().solve(ctx)
    assert bounded.gain_bound.origin is GainBoundOrigin.SPEC and bounded.gain_bound.value == tight
    _check_bounded(p, bounded, tight)
    assert bounded.hinf_bound >= res.hinf_bound * (1 - 1e-6)


def test_level_search_keeps_the_gain_bound_it_is_given():
    """The level bisection alone at a bound well below the automatic one: ||K||_2 <= the bound, and the
    goals it ran with are restored."""
    p = random_unstable_plant(6, 0)
    goals = DesignGoals("hinf", region=SECTOR)
    ctx = LmiSynthesiser(p, goals)
    kmax = 100.0 * ctx.lqr_gain_norm
    res = level_search(ctx, kmax, GainBoundOrigin.SPEC, None)
    assert ctx.goals is goals and res.goals is goals
    _check_bounded(p, res, kmax)


def test_lmi_strategy_meets_the_region_and_the_bound_and_proves_a_bound_below_the_optimum_infeasible():
    """random4 with Re s < -0.5: the LMI strategy's poles meet the region (numpy), its level is above the
    game Riccati optimum without the region and above the achieved norm; a bound 0.1 % below that
    optimum is proven infeasible."""
    p = PLANTS["random4"]
    ref = _ref(p, "hinf")
    res = LmiStrategy().solve(LmiSynthesiser(p, DesignGoals("hinf", region=(half_plane(0.5),))))
    assert res.certificate.ok and np.max(np.linalg.eigvals(p.A - p.B_u @ res.K).real) < -0.5
    assert ref * (1 - 1e-6) <= res.hinf_bound and _achieved(p, res.K, "hinf") <= res.hinf_bound
    with pytest.raises(InfeasibleError) as ei:
        LmiStrategy().solve(LmiSynthesiser(p, DesignGoals("hinf", hinf_bound=0.999 * ref)))
    assert ei.value.exit_code == 4 and "H-inf bound" in ei.value.message


def test_lmi_strategy_refuses_an_uncontrollable_mode_outside_the_region_before_any_solve():
    """x2 at -0.1 is uncontrollable by construction (its row of B_u is zero and A is diagonal): the PBH
    test of control/lmi/advice.py finds exactly it, and the region Re s < -1 is refused without a solver
    call."""
    A = np.diag([1.0, -0.1])
    p = LtiPlant(A, np.eye(2), np.array([[1.0], [0.0]]), np.array([[1.0, 1.0], [0.0, 0.0]]),
                 np.array([[0.0], [1.0]]), np.zeros((2, 2)))
    assert advice.uncontrollable_modes(p) == [complex(-0.1)]
    ctx = LmiSynthesiser(p, DesignGoals("hinf", region=(half_plane(1.0),)))
    with pytest.raises(InfeasibleError) as ei:
        LmiStrategy().solve(ctx)
    assert ctx.attempts == [] and "-0.1" in ei.value.message
    assert ei.value.diagnosis["conflicts"] == [["region"]]
