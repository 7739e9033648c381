"""Reproducible numbers across BLAS kernels (issue 25, item 2): the LMI synthesis' second stage
(dpdesign/control/lmi/unique.py: a strictly convex objective has one minimiser, so the gain does not
depend on which near-optimal point the first stage returned) and r_max on a decimal grid
(dpdesign/certify/grid.py: fixed-rate tests whose answers do not depend on the bisection's path)."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dpdesign.certify.bracket import BracketEnd
from dpdesign.certify.grid import grid_bound, grid_exponent, resolution_limited_floor
from dpdesign.certify.rmax import RmaxSolver, check_certificate
from dpdesign.control.lmi.unique import GAIN_BITS, LEVEL_RTOL, Uniqueness, level_cap, quantise_gain

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------------------- closed forms
def test_level_cap_is_the_decimal_ceiling():
    # 1.001 * 0.05593356 = 0.05598949..., up to 5 significant digits: 0.05599
    assert level_cap(0.05593356) == 0.05599
    # 1.001 * 0.2360527 = 0.23628875..., up: 0.23629
    assert level_cap(0.2360527) == 0.23629
    # two levels that differ in their last bits give the same cap
    assert level_cap(0.05593356633270595) == level_cap(0.05593356529889953)
    for x in (1e-9, 3.3, 7.77e5, 0.099999999):
        c = level_cap(x)
        assert (1 + LEVEL_RTOL) * x <= c <= (1 + LEVEL_RTOL) * x * (1 + 1e-4)
        assert float(f"{c:.5g}") == c


def test_quantised_gain_is_on_its_power_of_two_grid():
    rng = np.random.default_rng(3)
    K = rng.normal(size=(3, 11)) * 10.0 ** rng.integers(-3, 3, size=(3, 11))
    K[0, 4] = 0.0
    Kq = quantise_gain(K)
    u = 2.0 ** (math.ceil(math.log2(np.abs(K).max())) - GAIN_BITS)
    assert np.all(Kq / u == np.round(Kq / u))              # integers times the step, exactly
    assert np.max(np.abs(Kq - K)) <= 0.5 * u
    assert Kq[0, 4] == 0.0
    assert np.array_equal(quantise_gain(Kq), Kq)           # idempotent


def test_grid_bound_does_not_depend_on_the_bracket_it_starts_from():
    """A certification that holds exactly below 701.4637 deg/s (closed form): from any bracket that
    contains the boundary, the grid bound is [701.4, 701.5], the step 0.1 = 10^floor(log10(1e-3 * 701))."""
    boundary = 701.4637

    def test(x):
        return BracketEnd.CERTIFIED if x <= boundary else BracketEnd.NOT_CERTIFIABLE

    # brackets below, around and above the boundary (a bisection whose certificate the test does not reach)
    for lo, hi in ((700.96, 701.59), (701.12, 701.70), (701.46, 701.47), (650.0, 760.0), (701.83, 702.1)):
        gb = grid_bound(lo, hi, 1e-3, test)
        assert (gb.lower, gb.upper, gb.step) == (701.4, 701.5, 0.1)
        assert gb.upper_end is BracketEnd.NOT_CERTIFIABLE
    # an upper end that cannot be decided costs one digit: 701.4 -> 701
    gb = grid_bound(700.96, 701.59, 1e-3, lambda x: BracketEnd.CERTIFIED if x <= boundary
                    else BracketEnd.BELOW_RESOLUTION)
    assert (gb.lower, gb.upper, gb.proof_point) == (701.0, 702.0, 701.4)
    assert grid_exponent(909.35, 1e-3) == -1 and resolution_limited_floor(26681.2) == 20000.0


def test_rmax_on_grid_is_the_same_from_two_bisections():
    """cs2-pid's closed loop bisected to two tolerances (different certified ends, inside each other's
    bracket): on the grid of rtol 1e-3 both give the same certified grid value, re-verified in float64 at
    that value, within one grid step of the bisection's bracket."""
    from dpdesign.files.gainfile import load_gain_file

    g = load_gain_file(ROOT / "tests" / "golden" / "cs2-pid.gains.yaml")
    cl = g.closed_loop()
    s = RmaxSolver(rtol=1e-3)
    a = s.solve(cl.A, cl.S_T, cl.mirror)
    b = RmaxSolver(rtol=2e-4).solve(cl.A, cl.S_T, cl.mirror)
    assert a.rmax_rad_s != b.rmax_rad_s
    ga, gb = s.on_grid(a, cl.A, cl.S_T, cl.mirror), s.on_grid(b, cl.A, cl.S_T, cl.mirror)
    assert ga.rmax_rad_s == gb.rmax_rad_s and ga.upper_rad_s == gb.upper_rad_s
    assert ga.check.ok and check_certificate(cl.A, cl.S_T, ga.P, ga.rmax_rad_s).ok
    step = 0.1
    assert round(ga.rmax_deg_s / step, 6) == round(ga.rmax_deg_s / step)       # on the decimal grid
    assert ga.upper_deg_s - ga.rmax_deg_s == pytest.approx(step, rel=1e-9) or ga.upper_end.undecided
    assert ga.rmax_deg_s <= max(a.upper_deg_s, b.upper_deg_s) + step
    assert ga.rmax_rad_s <= a.frozen_bound_rad_s


# ---------------------------------------------------------------------------- the second stage
def test_second_stage_gain_is_the_same_from_two_first_stages():
    """cs2-lmi-hinf-rmax solved by Clarabel on the direct conic data and through cvxpy (another
    formulation, no symmetry reduction): the first stages return different near-optimal gains (the flat
    optimum), the second stages the same gain to the last bit (one minimiser of a strictly convex
    function, rounded to its grid), every LMI re-checked at it."""

    from dpdesign.control.lmi.objectives import check_lmis
    from dpdesign.control.lmi.plant import dp_plant
    from dpdesign.control.lmi.synthesis import LmiSynthesiser
    from dpdesign.files.specs import read_spec

    spec = read_spec(ROOT / "specs" / "controllers" / "cs2-lmi-hinf-rmax.yaml")
    v = spec.vessel
    plant = dp_plant(v.M, v.D, spec.filter, v.G, spec.disturbances, spec.hinf_weights, None).plant
    out = []
    for direct in (True, False):
        syn = LmiSynthesiser(plant, spec.goals, direct=direct, independent=False, riccati=False)
        res = syn.solve()
        assert res.second_stage is not None and res.second_stage.uniqueness is Uniqueness.UNIQUE
        first = next(a for a in res.attempts if "second stage" not in a.note)
        assert first.status == "optimal"
        out.append((syn, res))
    (s1, r1), (s2, r2) = out
    assert np.array_equal(r1.K, r2.K)
    assert r1.hinf_bound == r2.hinf_bound == r1.second_stage.level_cap
    # the two first stages differ (else this test could not fail): decode them without the second stage
    firsts = []
    for syn in (s1, s2):
        syn.second_stage = lambda res, k, groups: res     # the first stage's point stands
        firsts.append(syn.solve().K)
    assert np.max(np.abs(firsts[0] - firsts[1])) > 1e-6 * np.max(np.abs(firsts[0]))
    sc = s1.scalings[0]
    Xs = (sc.T[:, None] * r1.X) * sc.T[None, :]
    Ys = (r1.Y / sc.S_u[:, None]) * sc.T[None, :]
    chk = check_lmis(s1.scaled[0], spec.goals, spec.goals.groups(), Xs, Ys, r1.hinf_bound / sc.g_inf, None,
                     r1.rmax_design_rad_s)
    assert all(c.ok for c in chk["checks"].values())


def _avx2() -> bool:
    try:
        return " avx2 " in f" {Path('/proc/cpuinfo').read_text()} ".replace("\n", " ")
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not _avx2(), reason="OpenBLAS's Haswell kernel needs AVX2")
def test_gain_is_the_same_with_two_openblas_kernels():
    """The shipped LMI design synthesised in two processes, one with OpenBLAS's Haswell (AVX2) kernel and
    one with its Sandybridge (AVX) kernel: the same gain to the last bit (before the second stage they
    differed at 1e-3)."""
    code = ("import sys, hashlib, numpy as np\n"
            "from dpdesign.pipeline.synth import synthesise_file\n"
            "r = synthesise_file(sys.argv[1])\n"
            "g = r.document['gains']\n"
            "print(hashlib.sha256(np.array([g['Ki'], g['Kp'], g['Kd']], dtype=float).tobytes()"
            " + np.array(g['Ka'], dtype=float).tobytes()).hexdigest())\n")
    spec = str(ROOT / "specs" / "controllers" / "cs2-lmi-hinf-rmax.yaml")
    digests = []
    for core in ("Haswell", "Sandybridge"):
        env = {**os.environ, "OPENBLAS_CORETYPE": core, "PYTHONPATH": str(ROOT)}
        p = subprocess.run([sys.executable, "-c", code, spec], capture_output=True, text=True, env=env, timeout=300)
        assert p.returncode == 0, p.stderr
        digests.append(p.stdout.strip().splitlines()[-1])
    assert digests[0] == digests[1]


def test_loading_bracket_numbers_on_their_certified_digits():
    """The report's SDP-derived loading numbers (reports/cybership2/loading.csv: cs2-pid's P(lambda) r_max
    690.7376527, frozen upper 691.1480758, hull H-inf bound 0.0269766279 as the gain file states them)
    do not depend on digits that differ between BLAS kernels (~1e-6 relative): the lower end rounded
    down and the upper end up on the 0.1 deg/s grid, the H-inf upper bound up to 4 digits."""
    import math

    from dpdesign.report.robustness import certified_digits

    assert certified_digits(690.7376527, 691.1480758, 0.0269766279) == (690.7, 691.2, 0.02698)
    for f in (1 - 1e-6, 1 + 1e-6):        # a kernel's last digits
        assert certified_digits(690.7376527 * f, 691.1480758 * f, 0.0269766279 * f) == (690.7, 691.2, 0.02698)
    lo, up, h = certified_digits(690.7376527, 691.1480758, 0.0269766279)
    assert lo <= 690.7376527 and up >= 691.1480758 and h >= 0.0269766279        # the bounds stay bounds
    assert certified_digits(691.2, 691.2, 0.02698) == (691.2, 691.2, 0.02698)     # values on the grid stay
    assert certified_digits(None, None, None) == (None, None, None)
    assert math.isclose(certified_digits(5321.14, 5321.14, 1.0)[0], 5321.0)      # grid step 1 deg/s above 1000
