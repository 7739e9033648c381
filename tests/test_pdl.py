"""The parameter-dependent robust r_max over a loading set (dpdesign/certify/pdl.py): one P_i per
vertex, P(lambda) affine over the hull, proven by the vertex and pair LMIs; the frozen-loading
upper bound of the bracket (dpdesign/control/robust.py); the stored certificate re-verified by
``rmax check`` without solving."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import yaml
from shipped import GOLDEN, VESSEL
from typer.testing import CliRunner

from dpdesign.certify.pdl import PdlMarginProblem, check_pdl, cvxpy_pdl_margin, interior_check, pair_weight, pdl_rmax
from dpdesign.certify.rmax import RmaxSolver, check_certificate
from dpdesign.certify.robust import robust_rmax
from dpdesign.certify.scaling import commuting_balance, similarity
from dpdesign.cli import app
from dpdesign.control.robust import frozen_loading_bound, loop_at
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.modelling.loading import box_weights, hull_point, interior_points

run = CliRunner().invoke


def _loops(g, vertices):
    return [loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G) for v in vertices]


@pytest.fixture(scope="module")
def pid():
    """The thesis PID (golden gains) over the shipped Cybership II box: vertex loops, the common-P
    result, the frozen-loading bound over the vertices (an independent RmaxSolver bisection at each)
    and the parameter-dependent result started from them."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    ls = load_vessel(VESSEL).loading
    loops = _loops(g, ls.vertices)
    names = [v.name for v in ls.vertices]
    S_T, mirror = loops[0].S_T, loops[0].mirror
    rr = robust_rmax([c.A for c in loops], names, S_T, 1e-3, mirror)
    frozen = frozen_loading_bound(loops, names, 1e-3)
    pr = pdl_rmax([c.A for c in loops], names, S_T, 1e-3, mirror, start=(rr.rmax_rad_s, rr.P),
                  upper=frozen.upper_rad_s)
    return g, ls, loops, rr, frozen, pr


def test_the_pdl_bracket_meets_the_issue_target_on_the_thesis_pid(pid):
    """Issue 27: one P certifies 382.4 deg/s while the worst vertex alone certifies ~690; the
    parameter-dependent certificate reaches at least 0.9 of the frozen-loading bound (the smallest
    per-vertex Corollary 5.1 r_max, each from its own bisection) and does not exceed it."""
    _, _, _, rr, frozen, pr = pid
    assert rr.rmax_deg_s == pytest.approx(382.4, abs=0.5)
    assert frozen.decided and 680 < frozen.upper_deg_s < 700
    assert pr.ok
    assert 0.9 * frozen.upper_rad_s <= pr.rmax_rad_s <= frozen.upper_rad_s


def test_the_pdl_rate_is_below_every_independent_frozen_bound(pid):
    """An independent necessary condition: at the certified rate every vertex's A_i +/- r S_T is
    Hurwitz, and the worst vertex's nominal r_max bracket (RmaxSolver, a different SDP) ends above it."""
    _, _, loops, _, frozen, pr = pid
    r = pr.rmax_rad_s
    for c in loops:
        for sgn in (1, -1):
            assert np.max(np.linalg.eigvals(c.A + sgn * r * c.S_T).real) < 0
    worst = loops[[p.name for p in frozen.points].index(frozen.limiting.name)]
    own = RmaxSolver(rtol=1e-4).solve(worst.A, worst.S_T, worst.mirror)
    assert r <= own.upper_rad_s


def test_the_certificate_holds_at_random_interior_loadings(pid):
    """Evidence beyond the proof: at 20 random loadings in the box (f_m, f_i in [0.75, 1.25], f_d in
    [0.5, 1.5]) P(lambda) with the box weights satisfies both inequalities of Corollary 5.1 at the
    certified rate in float64, and the weights reproduce the loading's closed loop."""
    g, ls, loops, _, _, pr = pid
    pts = interior_points(ls, 20, seed=5)
    for v, w in pts:
        A = loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).A
        assert np.allclose(A, sum(wi * c.A for wi, c in zip(w, loops)), rtol=1e-12, atol=1e-12 * np.abs(A).max())
        assert check_certificate(A, loops[0].S_T, pr.certificate.at(w), pr.rmax_rad_s).ok, v.name
    ic = interior_check([loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).A for v, _ in pts], [w for _, w in pts],
                        [v.name for v, _ in pts], loops[0].S_T, pr.certificate, pr.rmax_rad_s)
    assert ic.ok and ic.points == 20 and ic.worst_lambda < 0
    # the common P of one loading does not do it: P_i of the lightest vertex alone fails somewhere
    assert not check_pdl([c.A for c in loops], loops[0].S_T, [pr.certificate.P[0]] * len(loops), pr.rmax_rad_s).ok


def test_no_certificate_passes_the_check_above_the_frozen_bound(pid):
    """The float64 check can fail: 5 % above the frozen-loading bound (where Corollary 5.1 at the
    worst vertex has no certificate at all) the stored P_i are refused, and so is a tampered P_i."""
    _, _, loops, _, frozen, pr = pid
    As, S_T = [c.A for c in loops], loops[0].S_T
    assert check_pdl(As, S_T, pr.certificate.P, pr.rmax_rad_s).ok
    assert not check_pdl(As, S_T, pr.certificate.P, 1.05 * frozen.upper_rad_s).ok
    bad = list(pr.certificate.P)
    bad[3] = bad[3] * np.where(np.eye(len(bad[3])) > 0, 1.0, -1.0)     # off-diagonal signs flipped
    assert not check_pdl(As, S_T, bad, pr.rmax_rad_s).ok


def test_one_vertex_gives_the_nominal_r_max():
    """With N = 1 the conditions are Corollary 5.1 itself: the same value as RmaxSolver to the tolerance."""
    g = load_gain_file(GOLDEN / "cs2-afb-low.gains.yaml")
    cl = g.closed_loop()
    nominal = RmaxSolver(rtol=1e-3).solve(cl.A, cl.S_T, cl.mirror)
    pr = pdl_rmax([cl.A], ["nominal"], cl.S_T, 1e-3, cl.mirror)
    assert pr.ok and pr.rmax_rad_s == pytest.approx(nominal.rmax_rad_s, rel=2e-3)
    assert pr.rmax_rad_s <= nominal.upper_rad_s


def test_direct_formulation_equals_the_cvxpy_one():
    """The Clarabel data of PdlMarginProblem (mirror-reduced) against the plain cvxpy statement of the
    same SDP (both signs, no reduction): the same optimal margin at a rate inside the bracket."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    ls = load_vessel(VESSEL).loading
    loops = _loops(g, ls.vertices[:3])
    S_T = loops[0].S_T
    d = commuting_balance(loops[0].A, S_T)
    As = [similarity(c.A, d) for c in loops]
    r = np.deg2rad(500.0)
    st, Ps, s = PdlMarginProblem(As, S_T, loops[0].mirror).solve(r)
    st2, Ps2, s2 = cvxpy_pdl_margin(As, S_T, r, "CLARABEL")
    assert s > 0 and s2 > 0
    # Clarabel stops at an absolute gap of 1e-8 on a margin of ~1e-4: agreement to ~1e-4 relative
    assert s == pytest.approx(s2, rel=1e-3)
    assert pair_weight(3) == 1.0


def test_hull_and_box_weights():
    """hull_point is the (M^-1, M^-1 D) combination; box_weights sums to 1, is a vertex's unit vector
    at that vertex and refuses a loading outside the box."""
    ls = load_vessel(VESSEL).loading
    for k, v in enumerate(ls.vertices):
        f = (v.M[0, 0] / ls.M0[0, 0], v.M[2, 2] / ls.M0[2, 2], v.D[0, 0] / ls.D0[0, 0])
        assert np.allclose(box_weights(ls, *f), np.eye(8)[k], atol=1e-12)
    w = np.full(8, 1 / 8)
    p = hull_point(ls, w, "centroid")
    assert np.allclose(np.linalg.inv(p.M), sum(np.linalg.inv(v.M) for v in ls.vertices) / 8, rtol=1e-12)
    with pytest.raises(ValueError):
        box_weights(ls, 1.3, 1.0, 1.0)


def test_rmax_check_re_verifies_the_stored_certificate(tmp_path):
    """The golden PID's robust section stores one P_i per vertex: rmax check re-verifies them at the
    stored rate without solving; a tampered P_i fails the check (exit 1, named)."""
    src = GOLDEN / "cs2-pid.gains.yaml"
    doc = yaml.safe_load(src.read_text())
    pdl = doc["robust"]["rmax_parameter_dependent"]
    assert doc["robust"]["rmax_bracket"]["ratio"] >= 0.9
    assert doc["robust"]["rmax_bracket"]["certified_by"] == "parameter-dependent"
    assert pdl["interior_check"]["ok"] and pdl["certificate"]["check"]["ok"]
    p = tmp_path / "cs2-pid.gains.yaml"
    shutil.copy(src, p)
    out = run(app, ["-q", "rmax", "check", str(p), "--json"])
    assert out.exit_code == 0, out.output
    rec = json.loads(out.output)[0]["robust"]["parameter_dependent"]
    assert rec["certificate_ok"] and rec["rmax_deg_s"] == pytest.approx(pdl["deg_s"], rel=1e-12)
    P = np.array(pdl["certificate"]["P"][2]["P"])
    pdl["certificate"]["P"][2]["P"] = (P * np.where(np.eye(len(P)) > 0, 1.0, -1.0)).tolist()
    p.write_text(yaml.safe_dump(doc))
    out = run(app, ["-q", "rmax", "check", str(p)])
    assert out.exit_code == 1 and "parameter-dependent certificate does not satisfy" in out.output


def test_hinf_bound_over_the_hull_bounds_every_loading(pid):
    """Item 3 of issue 27: the bounded-real lemma with P(lambda) certifies an H-inf bound over the whole
    hull.  Checked independently: the Hamiltonian norm (dpdesign/certify/norms.py) at every vertex and
    at 10 random loadings of the box is below it; it is within 1 % of the largest vertex norm (the
    bracket is narrow); and the float64 check refuses the same P_i 1 % below the largest vertex norm
    (where no certificate can exist)."""
    from dpdesign.certify.norms import hinf_hamiltonian
    from dpdesign.certify.pdl_brl import check_hull_bound, hull_hinf_bound

    g, ls, loops, _, _, _ = pid
    chs = [c.channel("w_surge", "x") for c in loops]
    lower = max(hinf_hamiltonian(c.A, c.B, c.C, c.D).value for c in chs)
    b = hull_hinf_bound([c.A for c in chs], [c.B for c in chs], [c.C for c in chs], [c.D for c in chs], lower,
                        loops[0].mirror)
    assert b.ok and lower <= b.level <= 1.01 * lower
    for v, _ in interior_points(ls, 10, seed=9):
        ch = loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).channel("w_surge", "x")
        assert hinf_hamiltonian(ch.A, ch.B, ch.C, ch.D).value < b.level, v.name
    be, ka = b.io_scale          # the P_i are those of the channel scaled by these powers of two
    args = ([c.A for c in chs], [c.B / be for c in chs], [c.C / ka for c in chs], [c.D / (be * ka) for c in chs], b.P)
    assert check_hull_bound(*args, b.level / (be * ka)).ok
    assert not check_hull_bound(*args, 0.99 * lower / (be * ka)).ok
