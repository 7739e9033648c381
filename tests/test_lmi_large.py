"""The large-problem path of the LMI synthesis (SCS on the direct conic data, chosen
automatically above LARGE_PROBLEM_STATES states), forced on a modest plant: the float64
re-check and the independent closed-loop certificate decide what is certified."""

import time

import numpy as np

from dpdesign.lmi import DesignGoals, LmiSynthesizer
from dpdesign.lmi.plant import random_plant
from dpdesign.lmi.synthesis import LARGE_PROBLEM_STATES


def test_large_problem_path_certifies_30_states_when_forced():
    p = random_plant(30)
    assert p.n < LARGE_PROBLEM_STATES
    assert not LmiSynthesizer(p, DesignGoals("hinf")).large          # automatic: Clarabel below the threshold
    t0 = time.perf_counter()
    syn = LmiSynthesizer(p, DesignGoals("hinf"), large_problem=True, scs_settings={"time_limit_secs": 12.0})
    res = syn.solve()
    assert time.perf_counter() - t0 < 15.0
    assert res.solver == "SCS" and res.attempts[-1].interface == "direct"
    assert all(c.ok for c in res.lmi_checks.values())
    assert res.certificate is not None and res.certificate.ok
    assert res.certificate.hinf_achieved <= res.hinf_bound
    assert np.max(res.poles.real) < 0
