"""Certified r_max (Corollary 5.1): certificates, invariances, tightness, solver failures."""

import numpy as np
import pytest

import dpdesign.certify.rmax as rmax_mod
from dpdesign.certify.rmax import CvxpyMarginProblem, RmaxSolver, polished_rate
from dpdesign.certify.scaling import commuting_balance, similarity
from dpdesign.core.errors import InfeasibleError
from dpdesign.core.solvers import SolveOutcome
from dpdesign.modelling.kinematics import S_T as make_S_T


def independent_check(A, S, P, r):
    """Eigenvalues of P and of both inequalities (5.28), computed here, not by the package."""
    P = 0.5 * (P + P.T)
    L0 = A.T @ P + P @ A
    L1 = P @ S + S.T @ P
    return (np.linalg.eigvalsh(P)[0], np.linalg.eigvalsh(L0 + r * L1)[-1], np.linalg.eigvalsh(L0 - r * L1)[-1])


@pytest.mark.parametrize("name", ["cs2-pid", "cs2-afb-low", "cs2-afb-high"])
def test_shipped_certificates_reverify(cs2_results, name):
    res = cs2_results[name]
    r = res.analysis.rmax
    cl = res.design.closed_loop
    lam_p, lam_plus, lam_minus = independent_check(cl.A, cl.S_T, r.P, r.rmax_rad_s)
    assert lam_p > 0 and lam_plus < 0 and lam_minus < 0
    assert r.converged and r.bracket_rel_width <= 1e-3
    assert r.rmax_rad_s < r.upper_rad_s <= r.frozen_bound_rad_s
    # the certificate stored in the gain file is the one verified
    P_file = np.array(res.document["rmax"]["certificate"]["P"])
    assert np.array_equal(P_file, r.P)


def test_homogeneity_rmax_of_scaled_closed_loop(cs2_results):
    """(cA)^T P + P (cA) +- r L1 < 0  <=>  A^T P + P A +- (r/c) L1 < 0, so r_max(cA) = c r_max(A)."""
    cl = cs2_results["cs2-afb-low"].design.closed_loop
    base = RmaxSolver().solve(cl.A, cl.S_T).rmax_rad_s
    for c in (0.1, 7.0):
        got = RmaxSolver().solve(c * cl.A, cl.S_T).rmax_rad_s
        assert got == pytest.approx(c * base, rel=2.5e-3)


def test_invariance_under_commuting_similarity(cs2_results):
    """T = diag(d) with equal x/y entries per rotated block commutes with S_T: r_max unchanged."""
    cl = cs2_results["cs2-pid"].design.closed_loop
    d = np.array([1e-3, 1e-3, 5.0, 30.0, 30.0, 0.2, 1.0, 4.0, 0.01])
    At = similarity(cl.A, d)
    S = cl.S_T
    assert np.allclose(np.diag(d) @ S, S @ np.diag(d))
    r1 = RmaxSolver().solve(cl.A, S).rmax_rad_s
    r2 = RmaxSolver().solve(At, S).rmax_rad_s
    assert r2 == pytest.approx(r1, rel=2.5e-3)


def test_tightness_above_bracket_is_not_certifiable(cs2_results):
    """At 0.5 % above the first uncertified value no P is found and the margin is not positive."""
    cl = cs2_results["cs2-afb-high"].design.closed_loop
    res = RmaxSolver().solve(cl.A, cl.S_T)
    d = commuting_balance(cl.A, cl.S_T)
    As = similarity(cl.A, d)
    prob = CvxpyMarginProblem(As, cl.S_T)
    r = res.upper_rad_s * 1.005
    out, Ps, s = prob.solve(r, "CLARABEL")
    assert out.status == "optimal"
    assert s < 1e-8
    assert polished_rate(As, cl.S_T, Ps) < r
    # and below the certified value, a margin exists
    out, Ps, s = prob.solve(0.99 * res.rmax_rad_s, "CLARABEL")
    assert s > 0 and polished_rate(As, cl.S_T, Ps) >= 0.99 * res.rmax_rad_s


def test_frozen_rate_bound_is_an_upper_bound():
    """Any rho with A +- rho S_T not Hurwitz bounds r_max from above."""
    A = np.array([[-0.1, 1.0, 0.0], [-1.0, -0.1, 0.0], [0.0, 0.0, -1.0]])
    A = np.block([[A, np.eye(3)], [np.zeros((3, 3)), -2 * np.eye(3)]])
    S = make_S_T(6, 1)
    res = RmaxSolver().solve(A, S)
    assert res.rmax_rad_s <= res.frozen_bound_rad_s
    lam_p, lp, lm = independent_check(A, S, res.P, res.rmax_rad_s)
    assert lam_p > 0 and lp < 0 and lm < 0


def test_skew_coupling_only_gives_unbounded_rate():
    """A + A^T < 0 and S_T skew: P = I proves every r, so the search runs to its cap."""
    A = -np.eye(6) + 0.1 * make_S_T(6, 2)
    res = RmaxSolver().solve(A, make_S_T(6, 2))
    assert res.rmax_rad_s > 1e6


def test_not_hurwitz_is_infeasible():
    A = np.diag([-1.0, -1.0, 0.0, -2.0, -2.0, -2.0])
    with pytest.raises(InfeasibleError, match="not Hurwitz"):
        RmaxSolver().solve(A, make_S_T(6, 2))


def test_direct_solver_failure_falls_back(monkeypatch, cs2_results):
    """A primary solver that always fails is retried (rescaled, cvxpy-Clarabel, SCS), never read
    as infeasible: the result is a real certificate, never above the reference r_max.  How close
    the fall-backs get depends on their accuracy, which depends on the BLAS kernel (here 15.874
    vs 15.871 rad/s with OpenBLAS's AVX512 kernel, 15.11 with its AVX2 kernel, where the bracket
    ends on numerical trouble): at least 0.9 of the reference on every kernel seen."""
    cl = cs2_results["cs2-pid"].design.closed_loop
    ref = cs2_results["cs2-pid"].analysis.rmax.rmax_rad_s
    monkeypatch.setattr(rmax_mod.DirectMarginProblem, "solve", lambda self, r: ("solver_error", None, None))
    res = RmaxSolver().solve(cl.A, cl.S_T)
    assert any(a["status"] == "solver_error" for s in res.steps for a in s.attempts)
    assert any(a["interface"] == "cvxpy" and a["status"] == "optimal" for s in res.steps for a in s.attempts)
    assert res.solver in ("CLARABEL", "SCS")
    lam_p, lp, lm = independent_check(cl.A, cl.S_T, res.P, res.rmax_rad_s)   # a real certificate
    assert lam_p > 0 and lp < 0 and lm < 0
    assert 0.9 * ref <= res.rmax_rad_s <= ref * (1 + 3e-3)


def test_one_failed_solve_is_retried_rescaled(monkeypatch, cs2_results):
    """The first direct solve fails, the rest succeed: the step is retried in the rescaled
    coordinates (same solver, deterministic), and the bisection ends where the unperturbed one
    does (the reference's bracket, 1e-3 relative)."""
    cl = cs2_results["cs2-pid"].design.closed_loop
    ref = cs2_results["cs2-pid"].analysis.rmax
    original, calls = rmax_mod.DirectMarginProblem.solve, []

    def fail_once(self, r):
        calls.append(r)
        return ("solver_error", None, None) if len(calls) == 1 else original(self, r)

    monkeypatch.setattr(rmax_mod.DirectMarginProblem, "solve", fail_once)
    res = RmaxSolver().solve(cl.A, cl.S_T)
    first = res.steps[0].attempts
    assert [a["status"] for a in first[:2]] == ["solver_error", "optimal"] and first[1]["scaling"] == 1
    assert res.converged and not res.numerical_trouble
    assert res.rmax_rad_s == pytest.approx(ref.rmax_rad_s, rel=ref.rtol)
    lam_p, lp, lm = independent_check(cl.A, cl.S_T, res.P, res.rmax_rad_s)
    assert lam_p > 0 and lp < 0 and lm < 0


def test_total_solver_failure_is_reported_not_hidden(monkeypatch, cs2_results):
    cl = cs2_results["cs2-pid"].design.closed_loop
    monkeypatch.setattr(rmax_mod.DirectMarginProblem, "solve", lambda self, r: ("solver_error", None, None))
    monkeypatch.setattr(rmax_mod.CvxpyMarginProblem, "solve",
                        lambda self, r, solver: (SolveOutcome(solver, "solver_error", None, "boom"), None, None))
    res = RmaxSolver().solve(cl.A, cl.S_T)
    # only the Lyapunov certificate remains: still a verified lower bound, flagged as numerical trouble
    assert res.solver == "lyapunov"
    assert res.numerical_trouble and not res.converged
    assert "numerical" in res.upper_reason
    lam_p, lp, lm = independent_check(cl.A, cl.S_T, res.P, res.rmax_rad_s)
    assert lam_p > 0 and lp < 0 and lm < 0


def test_bad_rtol():
    with pytest.raises(ValueError):
        RmaxSolver(rtol=0.0)


def test_mirror_reduction_matches_full_problem(cs2_results):
    """Port-starboard symmetry (J A J = A, J S_T J = -S_T) halves the SDP without changing r_max."""
    cl = cs2_results["cs2-afb-high"].design.closed_loop
    J = cl.mirror
    assert np.array_equal(J[:, None] * cl.A * J[None, :], cl.A)
    full = RmaxSolver().solve(cl.A, cl.S_T)
    red = RmaxSolver().solve(cl.A, cl.S_T, J)
    assert red.rmax_rad_s == pytest.approx(full.rmax_rad_s, rel=2.5e-3)
    lam_p, lp, lm = independent_check(cl.A, cl.S_T, red.P, red.rmax_rad_s)
    assert lam_p > 0 and lp < 0 and lm < 0  # both signs hold for the symmetric certificate


def test_mirror_is_ignored_when_the_symmetry_does_not_hold(cs2_results):
    cl = cs2_results["cs2-pid"].design.closed_loop
    A = cl.A.copy()
    A[6, 4] = 0.05  # surge force from sway position: breaks J A J = A
    res = RmaxSolver().solve(A, cl.S_T, cl.mirror)
    lam_p, lp, lm = independent_check(A, cl.S_T, res.P, res.rmax_rad_s)
    assert lam_p > 0 and lp < 0 and lm < 0


def test_direct_formulation_agrees_with_cvxpy(cs2_results):
    """The hand-built Clarabel conic data equal cvxpy's formulation: same optimal margin."""
    from dpdesign.certify.margin_sdp import DirectMarginProblem

    cl = cs2_results["cs2-afb-low"].design.closed_loop
    d = commuting_balance(cl.A, cl.S_T)
    As = similarity(cl.A, d)
    for r in (2.0, 9.0):
        st, P1, s1 = DirectMarginProblem(As, cl.S_T).solve(r)
        out, P2, s2 = CvxpyMarginProblem(As, cl.S_T).solve(r, "CLARABEL")
        assert st == "optimal" and out.status == "optimal"
        assert s1 == pytest.approx(s2, rel=2e-4, abs=1e-8)  # solver tolerance 1e-8
        st3, P3, s3 = DirectMarginProblem(As, cl.S_T, cl.mirror).solve(r)
        assert s3 == pytest.approx(s2, rel=2e-4, abs=1e-8)


@pytest.mark.parametrize("name", ["cs2-pid", "cs2-afb-high"])
def test_certify_rate_agrees_with_the_bisection(cs2_results, name):
    """One SCS margin SDP at a prescribed rate (RmaxSolver.certify_rate, the 40-80-state path) against the
    bisection's bracket: certified (independent eigenvalue check) at 0.9 of the bisection's r_max, refused
    above its upper end; the given P of a certificate is accepted without a solve."""
    cl = cs2_results[name].design.closed_loop
    full = RmaxSolver().solve(cl.A, cl.S_T)
    got = RmaxSolver().certify_rate(cl.A, cl.S_T, 0.9 * full.rmax_rad_s)
    assert got is not None and got.solver == "CLARABEL" and got.check.ok and not got.converged
    assert 0.9 * full.rmax_rad_s <= got.rmax_rad_s <= full.upper_rad_s
    lam_p, lam_plus, lam_minus = independent_check(cl.A, cl.S_T, got.P, got.rmax_rad_s)
    assert lam_p > 0 and lam_plus < 0 and lam_minus < 0
    # above the frozen-rate bound (a frozen matrix is not Hurwitz there) no P can exist
    assert np.isfinite(full.frozen_bound_rad_s)
    assert RmaxSolver().certify_rate(cl.A, cl.S_T, 1.01 * full.frozen_bound_rad_s) is None
    hinted = RmaxSolver().certify_rate(cl.A, cl.S_T, 0.9 * full.rmax_rad_s, hint=full.P)
    assert hinted.solver == "hint" and hinted.rmax_rad_s >= 0.9 * full.rmax_rad_s


@pytest.mark.parametrize("clarabel_states,tries", [(0, [("SCS", 1e-4), ("SCS", 1e-7)]),
                                                     (100, [("SCS", 1e-4), ("CLARABEL", None)])])
def test_certify_rate_at_scale_retries_after_scs(monkeypatch, cs2_results, clarabel_states, tries):
    """The 40-80-state solver order (SCS first) on Cybership II's PID loop, whose margin at trace P = n is
    ~1e-5: SCS at 1e-4 returns a P that proves nothing; from 60 states (RATE_CLARABEL_STATES) the retry is
    SCS at 1e-7, below it Clarabel; either certifies (checked here)."""
    monkeypatch.setattr(rmax_mod, "RATE_SCS_STATES", 0)
    monkeypatch.setattr(rmax_mod, "RATE_CLARABEL_STATES", clarabel_states)
    cl = cs2_results["cs2-pid"].design.closed_loop
    full = RmaxSolver().solve(cl.A, cl.S_T)
    got = RmaxSolver().certify_rate(cl.A, cl.S_T, 0.9 * full.rmax_rad_s)
    assert got is not None and got.solver == tries[-1][0]
    assert [(a["solver"], a.get("eps")) for a in got.steps[-1].attempts] == tries
    lam_p, lam_plus, lam_minus = independent_check(cl.A, cl.S_T, got.P, got.rmax_rad_s)
    assert lam_p > 0 and lam_plus < 0 and lam_minus < 0 and got.rmax_rad_s >= 0.9 * full.rmax_rad_s
