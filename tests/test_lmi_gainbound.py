"""Well-posed multiobjective designs (issue 14, item 1; dpdesign.control.lmi.gainbound): random
unstable plants with a sector (damping >= 0.5) and a half-plane (Re s < -0.5), whose H-inf
infimum with one common X (5.31), (5.37) is approached only by high gain.  Checked against
independent numbers: the closed-loop poles, the Hamiltonian H-inf norm of the returned K, its
float64 spectral norm, and the Riccati (game ARE) optimum without the region as a lower bound."""

import numpy as np
import pytest

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.control.lmi.gainbound import GainBoundOrigin, LevelEnd
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant, random_unstable_plant
from dpdesign.control.lmi.regions import check_poles, half_plane, min_damping
from dpdesign.control.lmi.synthesis import LmiSynthesiser

from lmi_reference import hinf_riccati_optimum

REGION = (min_damping(0.5), half_plane(0.5))


unstable_plant = random_unstable_plant


def _check(p: LtiPlant, r, max_gain: float):
    assert r.certificate is not None and r.certificate.ok
    K = r.K
    poles = np.linalg.eigvals(p.A - p.B_u @ K)
    assert check_poles(poles, REGION).ok                                     # region met
    achieved = hinf_hamiltonian(p.A - p.B_u @ K, p.B_w, p.C_z - p.D_zu @ K).value
    assert achieved <= r.hinf_bound                                          # bound >= achieved
    assert r.hinf_bound >= hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu) * (1 - 1e-6)
    assert np.linalg.norm(K, 2) <= max_gain                                  # the gain bound holds
    assert r.gain_norm == pytest.approx(np.linalg.norm(K, 2), rel=1e-12)


@pytest.mark.parametrize("n, seed", [(6, 0), (6, 1), (8, 0), (10, 1)])
def test_high_gain_infimum_is_bounded_and_certified(n, seed):
    p = unstable_plant(n, seed)
    r = LmiSynthesiser(p, DesignGoals("hinf", region=REGION)).solve()
    gb = r.gain_bound
    assert gb is not None and gb.origin is GainBoundOrigin.AUTOMATIC
    assert gb.value == pytest.approx(1e3 * gb.lqr_gain)
    assert gb.message.startswith(f"infimum approached by high gain; bounded at ||K||_2 <= {gb.value:.6g}")
    _check(p, r, gb.value)
    # the level found is above the solver's (uncertified) infimum: within 1e-3 of it when the bisection
    # bracket closed, within 5 % when the gain bound held it back (levels below need larger gains)
    assert gb.infimum_estimate is not None
    close = 1e-3 if gb.end is LevelEnd.BRACKET else 5e-2
    assert gb.infimum_estimate * (1 - 1e-6) <= r.hinf_bound <= (1 + close) * gb.infimum_estimate


def test_spec_gain_bound_overrides_and_costs_level():
    p = unstable_plant(6, 0)
    auto = LmiSynthesiser(p, DesignGoals("hinf", region=REGION)).solve()
    tight = auto.gain_bound.value / 30
    r = LmiSynthesiser(p, DesignGoals("hinf", region=REGION, max_gain=tight)).solve()
    assert r.gain_bound.origin is GainBoundOrigin.SPEC and r.gain_bound.value == tight
    _check(p, r, tight)
    assert r.hinf_bound >= auto.hinf_bound * (1 - 1e-4)     # a smaller gain costs level, never gains it


def test_well_posed_design_keeps_its_minimum_and_reports_its_gain():
    p = unstable_plant(6, 0)
    r = LmiSynthesiser(p, DesignGoals("hinf")).solve()      # no region: the optimum is attained
    assert r.gain_bound is None
    assert r.gain_norm == pytest.approx(np.linalg.norm(r.K, 2), rel=1e-12)
