"""The large-problem path of the LMI synthesis (SCS on the direct conic data, chosen
automatically above LARGE_PROBLEM_STATES states), forced on a modest plant: the float64
re-check and the independent closed-loop certificate decide what is certified."""

import pytest

from dpdesign.certify.norms import hinf_sweep
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.synthesis import LARGE_PROBLEM_STATES, LmiSynthesiser

from lmi_reference import hinf_riccati_optimum


@pytest.mark.slow
def test_large_problem_path_certifies_30_states_when_forced():
    p = random_plant(30)
    assert p.n < LARGE_PROBLEM_STATES
    assert not LmiSynthesiser(p, DesignGoals("hinf")).large          # automatic: Clarabel below the threshold
    # an iteration cap, not a wall-clock limit, so a loaded machine gets the same answer
    # (SCS reaches "optimal" in < 10^4 iterations here, ~3 s); speed is benchmarks/bench_lmi.py's job
    # (the LMI path: a pure objective is otherwise answered by its Riccati optimum first)
    syn = LmiSynthesiser(p, DesignGoals("hinf"), large_problem=True, scs_settings={"max_iters": 50_000},
                         riccati=False)
    res = syn.solve()
    assert res.solver == "SCS" and res.attempts[-1].interface == "direct"
    # against the Riccati optimum of the same plant: never below it, within 1 % above it (the
    # large-problem margin costs about 0.5 %), and K achieves it by a dense frequency sweep
    ref = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    assert ref * (1 - 1e-6) <= res.hinf_bound <= 1.01 * ref
    achieved, _ = hinf_sweep(p.A - p.B_u @ res.K, p.B_w, p.C_z - p.D_zu @ res.K)
    assert abs(achieved - ref) <= 5e-3 * ref


def test_large_path_certifies_the_closed_loop_just_above_its_norm():
    """Issue 14 item 3: the first-order path's LMI level carries its margin (LARGE_PROBLEM_EPS, ~0.2 %
    here); the closed loop's own bounded-real certificate (re-checked in float64) reports a level just
    above its achieved norm (Hamiltonian iteration) instead, within 1e-3 of the interior-point
    optimum of the same LMIs (Clarabel), never below what the closed loop achieves."""
    from dpdesign.control.lmi.regions import disk, half_plane

    p = random_plant(10)
    goals = DesignGoals("hinf", region=(half_plane(0.05), disk(5.0)))
    # the LMIs themselves (central=False: not the central Riccati family of test_lmi_central.py)
    ipm = LmiSynthesiser(p, goals, central=False).solve()
    assert ipm.solver == "CLARABEL" and ipm.hinf_bound_lmi is None        # interior point: as before
    res = LmiSynthesiser(p, goals, large_problem=True, scs_settings={"max_iters": 50_000}, central=False).solve()
    assert res.solver == "SCS" and res.certificate.ok
    assert res.hinf_bound_lmi is not None and res.hinf_bound < res.hinf_bound_lmi
    assert res.lmi_checks["hinf_closed_loop_brl"].ok and res.lmi_checks["hinf_closed_loop_P_positive"].ok
    assert res.certificate.hinf_achieved <= res.hinf_bound <= res.certificate.hinf_achieved * (1 + 2e-4)
    assert res.hinf_bound <= ipm.hinf_bound * (1 + 1e-3)
    assert res.hinf_bound_lmi > ipm.hinf_bound * (1 + 1e-3)                # what the LMI level alone gave


def test_large_path_solution_failing_its_common_X_is_certified_on_the_closed_loop(monkeypatch):
    """Issue 14 item 3: a first-order solution whose common X fails the float64 re-check of a region
    piece is not re-solved: K is fixed and every promise gets its own certificate on the closed loop -- a
    Lyapunov matrix per region piece and the bounded-real Riccati one -- each re-checked in float64; the
    poles (numpy eigenvalues) and the Hamiltonian norm confirm them independently.  Whether SCS's common X
    passes its re-check depends on the machine (on one it failed the half-plane by ~2e-3 in scaled
    units, on another it passed), so the failure is imposed: the re-check of the common X reports its
    region pieces as failed."""
    import numpy as np

    from dpdesign.control.lmi import decode
    from dpdesign.control.lmi.objectives import LmiCheck
    from dpdesign.control.lmi.regions import disk, half_plane

    real = decode.check_lmis

    def region_fails(*args, **kwargs):
        out = real(*args, **kwargs)
        out["checks"] = {n: (LmiCheck(c.name, abs(c.lambda_max) + 1e-3, c.tol) if n.startswith("region") else c)
                         for n, c in out["checks"].items()}
        return out

    monkeypatch.setattr(decode, "check_lmis", region_fails)     # the re-check of a solver's common X
    p = random_plant(24)
    res = LmiSynthesiser(p, DesignGoals("hinf", region=(half_plane(0.05), disk(5.0))), large_problem=True,
                         central=False).solve()
    assert res.solver == "SCS" and len(res.attempts) == 1 and res.certificate.ok
    assert "certified on the closed loop instead" in res.attempts[0].note
    own = {k: c for k, c in res.lmi_checks.items() if "(own X)" in k}
    assert len(own) == 4 and all(c.ok for c in own.values())
    assert res.lmi_checks["hinf_closed_loop_brl"].ok and res.hinf_bound_lmi is None
    poles = np.linalg.eigvals(p.A - p.B_u @ res.K)
    assert np.max(poles.real) < -0.05 and np.max(np.abs(poles)) < 5.0
    assert res.certificate.hinf_achieved <= res.hinf_bound <= res.certificate.hinf_achieved * (1 + 2e-4)
    assert res.single_objective_optimum <= res.hinf_bound
