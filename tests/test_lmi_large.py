"""The large-problem path of the LMI synthesis (SCS on the direct conic data, chosen
automatically above LARGE_PROBLEM_STATES states), forced on a modest plant: the float64
re-check and the independent closed-loop certificate decide what is certified."""

import time

import numpy as np
import scipy.linalg as sla

from dpdesign.lmi import DesignGoals, LmiSynthesizer, LtiPlant
from dpdesign.lmi.synthesis import LARGE_PROBLEM_STATES


def _plant(n: int, seed: int = 0) -> LtiPlant:
    rng = np.random.default_rng(seed + n)
    blocks = [np.array([[0.1, 0.5], [-0.5, 0.1]])]
    while sum(b.shape[0] for b in blocks) < n:
        s, w = -rng.uniform(0.1, 1.0), rng.uniform(0.0, 1.0)
        blocks.append(np.array([[s, w], [-w, s]]))
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    A = Q @ sla.block_diag(*blocks)[:n, :n] @ Q.T
    B = rng.standard_normal((n, 3))
    B /= np.linalg.norm(B, axis=0)
    E = rng.standard_normal((n, 3))
    E /= np.linalg.norm(E, axis=0)
    C1 = rng.standard_normal((3, n))
    C1 /= np.linalg.norm(C1, axis=1)[:, None]
    C = np.vstack([C1, np.zeros((3, n))])
    D = np.vstack([0.1 * rng.standard_normal((3, 3)), np.eye(3)])
    return LtiPlant(A, E, B, C, D, np.zeros((6, 3)))


def test_large_problem_path_certifies_30_states_when_forced():
    p = _plant(30)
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
