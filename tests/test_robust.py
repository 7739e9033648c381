"""Certified over every loading condition: the robust r_max of one Lyapunov matrix at every vertex
(dpdesign/certify/robust.py), the loading set (dpdesign/modelling/loading.py) and its gain-file
section, rmax check and regress."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
import yaml
from shipped import GOLDEN, ROOT, SPECS
from typer.testing import CliRunner

from dpdesign.certify.rmax import RmaxSolver, check_certificate
from dpdesign.certify.robust import robust_rmax
from dpdesign.cli import app
from dpdesign.control.robust import loop_at, robust_rmax_of
from dpdesign.core.errors import InfeasibleError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.modelling.loading import LoadingVertex, scaled_model

run = CliRunner().invoke
VESSEL = SPECS / "vessels" / "cybership2.yaml"


@pytest.fixture(scope="module")
def afb():
    """The thesis's low-AFB gains (golden file) over the shipped Cybership II loading set."""
    return load_gain_file(GOLDEN / "cs2-afb-low.gains.yaml"), load_vessel(VESSEL).loading


def test_the_shipped_set_is_the_box_of_the_issue(afb):
    """+-25 % mass and yaw inertia, +-50 % damping: the 8 corners of that box."""
    _, ls = afb
    M0, D0 = ls.M0, ls.D0
    assert len(ls.vertices) == 8
    got = {(round(v.M[0, 0] / M0[0, 0], 12), round(v.M[2, 2] / M0[2, 2], 12), round(v.D[1, 1] / D0[1, 1], 12))
           for v in ls.vertices}
    assert got == set(itertools.product((0.75, 1.25), (0.75, 1.25), (0.5, 1.5)))


def test_one_vertex_gives_the_nominal_r_max(afb):
    """The same SDP with one vertex: the robust and the nominal bracket agree to the tolerance."""
    g, _ = afb
    cl = g.closed_loop()
    nominal = RmaxSolver(rtol=1e-3).solve(cl.A, cl.S_T, cl.mirror)
    robust = robust_rmax([cl.A], ["nominal"], cl.S_T, 1e-3, cl.mirror)
    assert robust.rmax_rad_s == pytest.approx(nominal.rmax_rad_s, rel=1.5e-3)
    assert robust.ok


def test_closed_loop_is_multilinear_in_the_factors_so_the_corners_enclose_the_box(afb):
    """The claim of dpdesign/modelling/loading.py, checked: A_c at a random point of the box of
    (1/f_m, 1/f_i, f_d) equals the product-weight combination of the corner matrices."""
    g, ls = afb
    corners = {}
    for cm, ci, cd in itertools.product((0, 1), repeat=3):
        f = [(0.75, 1.25)[cm], (0.75, 1.25)[ci], (0.5, 1.5)[cd]]
        corners[(cm, ci, cd)] = loop_at(LoadingVertex("c", *scaled_model(ls.M0, ls.D0, *f)),
                                        g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).A
    rng = np.random.default_rng(7)
    for _ in range(5):
        um, ui, fd = rng.uniform(1 / 1.25, 1 / 0.75), rng.uniform(1 / 1.25, 1 / 0.75), rng.uniform(0.5, 1.5)
        A = loop_at(LoadingVertex("p", *scaled_model(ls.M0, ls.D0, 1 / um, 1 / ui, fd)),
                    g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).A
        # weights along each coordinate: 1/f for the masses, f for the damping
        wm = (um - 1 / 1.25) / (1 / 0.75 - 1 / 1.25)     # weight of the light (0.75) corner
        wi = (ui - 1 / 1.25) / (1 / 0.75 - 1 / 1.25)
        wd = (fd - 0.5) / 1.0
        comb = sum((wm if cm == 0 else 1 - wm) * (wi if ci == 0 else 1 - wi) * (1 - wd if cd == 0 else wd) * Ak
                   for (cm, ci, cd), Ak in corners.items())
        assert np.allclose(A, comb, rtol=1e-12, atol=1e-12 * np.max(np.abs(A)))


def test_robust_certificate_holds_at_every_vertex_and_inside(afb):
    g, ls = afb
    rr = robust_rmax_of(g, ls, 1e-3)
    assert rr.ok and len(rr.checks) == 8
    nominal = RmaxSolver(rtol=1e-3).solve(g.closed_loop().A, g.closed_loop().S_T, g.closed_loop().mirror)
    assert 10 * 60 > rr.rmax_deg_s > 5 * 60                 # above 5x the physical limit, below nominal
    assert rr.rmax_rad_s <= nominal.rmax_rad_s * (1 + 1e-3)
    S_T = g.closed_loop().S_T
    rng = np.random.default_rng(3)
    for _ in range(10):                     # random loadings inside the box: the one P proves each
        f = (rng.uniform(0.75, 1.25), rng.uniform(0.75, 1.25), rng.uniform(0.5, 1.5))
        A = loop_at(LoadingVertex("p", *scaled_model(ls.M0, ls.D0, *f)), g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G).A
        assert check_certificate(A, S_T, rr.P, rr.rmax_rad_s).ok, f
    # no common P beyond the bracket's upper end: the stacked SDP was decided there
    assert rr.upper_end in ("not-certifiable", "frozen-rate-bound")


def test_a_vertex_where_the_design_is_unstable_is_named(tmp_path):
    """The PID's surge loop m s^3 + (d + kd) s^2 + kp s + ki loses stability (Routh) when
    m > (d + kd) kp / ki: a condition with m11 beyond that must fail the certificate, naming it."""
    g = load_gain_file(GOLDEN / "cs2-pid.gains.yaml")
    d, kd, kp, ki = g.D[0, 0], g.Kd[0, 0], g.Kp[0, 0], g.Ki[0, 0]
    m_crit = (d + kd) * kp / ki
    doc = yaml.safe_load(VESSEL.read_text())
    heavy = np.array(doc["M"], dtype=float)
    heavy[0, 0] = 1.5 * m_crit
    doc["loading"] = {"conditions": [{"name": "nominal", "M": doc["M"], "D": doc["D"]},
                                     {"name": "absurdly-heavy", "M": heavy.tolist(), "D": doc["D"]}]}
    v = tmp_path / "v.yaml"
    v.write_text(yaml.safe_dump(doc))
    spec = yaml.safe_load((SPECS / "controllers" / "cs2-pid.yaml").read_text())
    spec["vessel"] = str(v)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(spec))
    res = run(app, ["-q", "synth", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "out")])
    assert res.exit_code == 4, res.output
    assert "absurdly-heavy" in res.output and "not Hurwitz" in res.output
    assert not (tmp_path / "out").exists()
    with pytest.raises(InfeasibleError, match="absurdly-heavy"):
        ls = load_vessel(v).loading
        robust_rmax_of(g, ls, 1e-3)
    # a heavy but stable condition (twice the surge mass) is certified with the nominal one
    heavy[0, 0] = 2.0 * doc["M"][0][0]
    doc["loading"]["conditions"][1]["M"] = heavy.tolist()
    v.write_text(yaml.safe_dump(doc))
    assert robust_rmax_of(g, load_vessel(v).loading, 1e-2).ok


@pytest.mark.slow     # 12 s alone, 30 s in the parallel fast tier: synth now adds the robust bracket and the hull norms
def test_synth_writes_the_robust_section_and_rmax_check_recomputes_it(tmp_path):
    res = run(app, ["-q", "synth", str(SPECS / "controllers" / "cs2-afb-low.yaml"), "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load((tmp_path / "cs2-afb-low.gains.yaml").read_text())
    rb = doc["robust"]
    assert rb["loading"] == {"kind": "ranges", "ranges": {"mass": 0.25, "yaw_inertia": 0.25, "damping": 0.5}}
    assert len(rb["vertices"]) == 8 and all(c["ok"] for c in rb["rmax"]["certificate"]["checks"])
    assert rb["grid_check"]["ok"] and rb["grid_check"]["points"] == 27
    assert rb["grid_check"]["max_real_part_at_rmax"] < 0
    for w in rb["worst_case_norms"].values():
        assert w["hinf"] >= w["nominal_hinf"] * (1 - 1e-9)       # the nominal model is a grid point
    out = run(app, ["-q", "rmax", "check", str(tmp_path / "cs2-afb-low.gains.yaml"), "--json"])
    assert out.exit_code == 0, out.output
    rec = json.loads(out.output)[0]
    assert rec["robust"]["rmax_deg_s"] == pytest.approx(rb["rmax"]["deg_s"], rel=1e-6)
    # a limit between the certified robust and the nominal bound: nominal ok, robust not, the check fails
    certified = rb["rmax_bracket"]["certified_deg_s"]
    lim = 0.5 * (certified + doc["rmax"]["deg_s"])
    out = run(app, ["-q", "rmax", "check", str(tmp_path / "cs2-afb-low.gains.yaml"), "--limit", str(lim)])
    assert out.exit_code == 1 and "robust over 8 loading vertices" in out.output and "< limit" in out.output
    # between the one-P value and the parameter-dependent one: the stored P_i, re-verified, carry it
    lim = 0.5 * (rb["rmax"]["deg_s"] + certified)
    out = run(app, ["-q", "rmax", "check", str(tmp_path / "cs2-afb-low.gains.yaml"), "--limit", str(lim)])
    assert out.exit_code == 0 and "parameter-dependent certificate (one P_i per vertex) re-verified" in out.output


def test_regress_gates_the_robust_numbers(tmp_path, shipped_gains, quick_controllers):
    import shutil

    gold = tmp_path / "golden"
    shutil.copytree(GOLDEN, gold)
    p = gold / "cs2-afb-high.gains.yaml"
    doc = yaml.safe_load(p.read_text())
    doc["robust"]["rmax"]["deg_s"] *= 1.05
    p.write_text(yaml.safe_dump(doc))
    res = run(app, ["-q", "regress", str(quick_controllers), "--golden", str(gold), "--json",
                    "--gains", str(shipped_gains)])
    assert res.exit_code == 1
    bad = {(c["design"], c["quantity"]) for c in json.loads(res.stdout)["comparisons"] if not c["ok"]}
    assert bad == {("cs2-afb-high", "robust rmax_deg_s")}


def test_supply_vessel_between_ballast_and_loaded():
    """The shipped full-scale LMI design over its two conditions: certified at both, the grid along
    the segment stable, and the bound at least 10x the vessel's 3 deg/s limit."""
    doc = yaml.safe_load((GOLDEN / "sv-lmi-hinf-rmax.gains.yaml").read_text())
    rb = doc["robust"]
    assert [v["name"] for v in rb["vertices"]] == ["ballast", "loaded"]
    assert rb["rmax"]["deg_s"] >= 10 * doc["vessel"]["yaw_rate_limit_deg_s"]
    assert rb["grid_check"]["ok"] and all(c["ok"] for c in rb["rmax"]["certificate"]["checks"])
    assert ROOT.is_dir()


@pytest.mark.slow
def test_robust_lmi_design_holds_over_the_set(tmp_path):
    """design.robust: true (specs/controllers/cs2-lmi-robust.yaml): one K with a common X at the
    nominal model and the 8 vertices.  The certified level bounds the Hamiltonian H-inf norm of the
    weighted channel at every vertex AND at random loadings inside the box (quadratic performance),
    every vertex's closed loop is certified independently, and one P proves r_max >= 600 deg/s (ten
    times the physical limit) over the whole set."""
    from dpdesign.certify.norms import hinf_hamiltonian
    from dpdesign.control.lmi.plant import dp_plant
    from dpdesign.files.specs import read_spec

    res = run(app, ["-q", "synth", str(SPECS / "controllers" / "cs2-lmi-robust.yaml"), "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load((tmp_path / "cs2-lmi-robust.gains.yaml").read_text())
    rs = doc["lmi"]["robust_synthesis"]
    assert rs["ok"] and len(rs["vertices"]) == 9 and rs["vertices"][0] == "nominal"
    assert all(c["ok"] for c in rs["vertex_certificates"])
    assert rs["robust_rmax_deg_s"] >= 600.0 and doc["robust"]["rmax"]["deg_s"] >= 600.0
    bound = rs["hinf_bound"]
    assert rs["worst_hinf_achieved"] <= bound
    spec = read_spec(SPECS / "controllers" / "cs2-lmi-robust.yaml")
    g = load_gain_file(tmp_path / "cs2-lmi-robust.gains.yaml")
    import numpy as _np

    K = _np.hstack([g.Ki, g.Kp, g.Kd, g.Ka])
    ls = spec.vessel.loading
    rng = np.random.default_rng(11)
    for _ in range(4):
        M, D = scaled_model(ls.M0, ls.D0, rng.uniform(0.75, 1.25), rng.uniform(0.75, 1.25), rng.uniform(0.5, 1.5))
        cl = dp_plant(M, D, spec.filter, spec.vessel.G, spec.disturbances, spec.hinf_weights, None).plant.closed_loop(K)
        assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= bound
