"""The large-problem path of the LMI synthesis (SCS on the direct conic data, chosen
automatically above LARGE_PROBLEM_STATES states), forced on a modest plant: the float64
re-check and the independent closed-loop certificate decide what is certified."""

import numpy as np

from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.synthesis import LmiSynthesizer
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.synthesis import LARGE_PROBLEM_STATES


def test_large_problem_path_certifies_30_states_when_forced():
    p = random_plant(30)
    assert p.n < LARGE_PROBLEM_STATES
    assert not LmiSynthesizer(p, DesignGoals("hinf")).large          # automatic: Clarabel below the threshold
    # an iteration cap, not a wall-clock limit, so a loaded machine gets the same answer
    # (SCS reaches "optimal" in < 10^4 iterations here, ~3 s); speed is benchmarks/bench_lmi.py's job
    syn = LmiSynthesizer(p, DesignGoals("hinf"), large_problem=True, scs_settings={"max_iters": 50_000})
    res = syn.solve()
    assert res.solver == "SCS" and res.attempts[-1].interface == "direct"
    assert all(c.ok for c in res.lmi_checks.values())
    assert res.certificate is not None and res.certificate.ok
    assert res.certificate.hinf_achieved <= res.hinf_bound
    assert np.max(res.poles.real) < 0
