"""Failures explained in the engineer's terms (issue 11 item 4): an empty pole region refused
before any solve, an impossible bound reported with its best achievable value, numerical
trouble reported with what to change in the spec, and a filter time constant that breaks
(5.54) warned about; each through the CLI on a small full-scale vessel.  Plus the geometry of
region emptiness against closed forms."""

import json
import re

import cvxpy as cp
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import dpdesign.control.lmi.second_stage as second_stage
import dpdesign.control.lmi.synthesis as synthesis
from dpdesign.cli import app
from dpdesign.control.lmi.conic import DirectLmiProblem
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.regions import (
    STABILITY,
    disk,
    half_plane,
    horizontal_strip,
    min_damping,
    real_section,
    region_intersection,
    sector,
    vertical_strip,
)
from dpdesign.control.lmi.synthesis import LmiSynthesiser, Verdict
from dpdesign.core.solvers import SolveOutcome, failure_text

from lmi_reference import rotation_plant

runner = CliRunner()

#: solver-library advice and uncertified claims no user-facing message may carry
FORBIDDEN = ("verbose=True", "another solver", "about 0 deg/s", "Try other")

#: a full-scale vessel like the user's (M ~ 5.6e6 kg, Iz ~ 2e9 kg m^2)
VESSEL = {
    "schema": "dpdesign.vessel/1",
    "name": "user vessel",
    "length_m": 80.0,
    "M": [[5.6e6, 0.0, 0.0], [0.0, 8.0e6, -2.0e7], [0.0, -2.0e7, 2.0e9]],
    "D": [[6.0e4, 0.0, 0.0], [0.0, 2.0e5, -1.5e6], [0.0, -1.5e6, 2.0e8]],
    "yaw_rate_limit_deg_s": 3.0,
}

SPEC = {
    "schema": "dpdesign.controller/1",
    "name": "user-lmi",
    "vessel": "vessel.yaml",
    "method": "lmi",
    "disturbances": {"w_surge": 1.0e5, "w_sway": 1.0e5, "w_yaw": 1.0e7},
    "performance": {"hinf": {"xi_x": 0.001, "xi_y": 0.001, "xi_psi": 0.1, "x": 1.0, "y": 1.0, "psi": 100.0,
                             "tau_surge": 5.0e-7, "tau_sway": 5.0e-7, "tau_yaw": 5.0e-9}},
    "design": {"objective": "hinf",
               "region": [{"type": "half-plane", "decay_rate_rad_s": 0.002},
                          {"type": "sector", "min_damping": 0.5},
                          {"type": "disk", "radius_rad_s": 1.0}]},
}


def _spec(tmp_path, **changes):
    """The spec with its ``design`` (and other top-level keys) changed, written beside the vessel."""
    (tmp_path / "vessel.yaml").write_text(yaml.safe_dump(VESSEL))
    doc = json.loads(json.dumps(SPEC))
    design = changes.pop("design", None)
    if design is not None:
        doc["design"] = {**doc["design"], **design}
    doc.update(changes)
    p = tmp_path / "spec.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


def _synth(spec, tmp_path, *extra):
    return runner.invoke(app, ["synth", str(spec), "-o", str(tmp_path / "out"), *extra])


def _no_forbidden(text):
    for phrase in FORBIDDEN:
        assert phrase not in text, (phrase, text)


# -- 1. an empty region, refused before any solve ------------------------------------------
def test_empty_region_refused_before_any_solve(tmp_path, monkeypatch):
    def no_solve(*a, **k):  # the refusal needs no solver
        raise AssertionError("a solver was called for an empty region")

    monkeypatch.setattr(synthesis, "solve", no_solve)          # the synthesiser's solver calls
    monkeypatch.setattr(second_stage, "solve", no_solve)       # and the second stage's
    spec = _spec(tmp_path, design={"region": [{"type": "disk", "radius_rad_s": 0.001},
                                              {"type": "half-plane", "decay_rate_rad_s": 0.005}]})
    res = _synth(spec, tmp_path)
    assert res.exit_code == 4, res.output
    msg = res.stderr
    assert "design.region" in msg and "spec.yaml" in msg
    assert ("region piece 1 (disk radius 0.001 rad/s centred at 0) and piece 2 (half-plane Re s < -0.005) "
            "have no point in common") in msg
    assert "numerical trouble" not in msg
    _no_forbidden(res.output)
    assert not (tmp_path / "out").exists()


def test_region_empty_alone_is_refused(tmp_path):
    spec = _spec(tmp_path, design={"region": [{"type": "vertical-strip", "min_decay_rate_rad_s": -2.0,
                                               "max_decay_rate_rad_s": -1.0}]})
    res = _synth(spec, tmp_path)
    assert res.exit_code == 4, res.output
    assert "region piece 1 (vertical strip 1 < Re s < 2) has no point in the open left half-plane" in res.stderr


# -- 2. an impossible bound: the best achievable value, certified ---------------------------
def test_impossible_hinf_bound_reports_the_best_achievable(tmp_path):
    spec = _spec(tmp_path, design={"hinf_bound": 0.001, "rmax_deg_s": 30.0})
    res = _synth(spec, tmp_path)
    assert res.exit_code == 4, res.output
    msg = res.stderr
    m = re.search(r"the H-inf bound 0.001 is not achievable with the other constraints \(the pole region, the "
                  r"prescribed r_max \(5.41\)\); the best achievable is ([0-9.e+-]+) \(certified\)", msg)
    assert m, msg
    _no_forbidden(res.output)
    best = float(m.group(1))
    assert best > 0.001
    # the value is achievable: a bound just above it gives a certified design
    ok = _synth(_spec(tmp_path, design={"hinf_bound": best * 1.001, "rmax_deg_s": 30.0}), tmp_path, "--json")
    assert ok.exit_code == 0, ok.output
    assert json.loads(ok.stdout)[0]["bound"] <= best * 1.001


def test_rmax_advice_never_states_an_uncertified_rate(monkeypatch):
    """The r_max of a conflict with nothing certified below it is said plainly, not 'about 0'."""
    syn = LmiSynthesiser(rotation_plant(), DesignGoals("hinf", region=(half_plane(0.05),), rmax_rad_s=25.0))
    monkeypatch.setattr(syn, "certified_at", lambda *a, **k: Verdict.UNDECIDED)
    text = syn.rmax_advice(("region", "rmax"))
    assert "no prescribed r_max was certified with the pole region" in text and "no achievable r_max is known" in text
    _no_forbidden(text)


def test_rmax_advice_states_a_certified_rate():
    p = rotation_plant()
    region = (half_plane(0.05), min_damping(0.7), disk(5.0))
    syn = LmiSynthesiser(p, DesignGoals("hinf", region=region, rmax_rad_s=25.0))
    text = syn.rmax_advice(("region", "rmax"))
    m = re.search(r"the largest certified with the pole region is ([0-9.e+-]+) rad/s", text)
    assert m, text
    found = float(m.group(1))
    r = LmiSynthesiser(p, DesignGoals("hinf", region=region, rmax_rad_s=found)).solve()
    assert r.certificate.ok


# -- 3. numerical trouble: what to change in the spec ---------------------------------------
def _inaccurate(monkeypatch):
    """Every solver attempt (after every fall-back) ends inaccurate, without solving."""
    def inaccurate(prob, solver):
        return SolveOutcome(solver, "optimal_inaccurate", None)

    monkeypatch.setattr(synthesis, "solve", inaccurate)        # the synthesiser's solver calls
    monkeypatch.setattr(second_stage, "solve", inaccurate)     # and the second stage's


def test_numerical_trouble_says_what_to_change(tmp_path, monkeypatch):
    _inaccurate(monkeypatch)
    spec = _spec(tmp_path, design={"hinf_bound": 5.0,
                                   "region": [{"type": "half-plane", "decay_rate_rad_s": 0.002},
                                              {"type": "sector", "min_damping": 0.5}]})
    res = _synth(spec, tmp_path)
    assert res.exit_code == 3, res.output
    msg = res.stderr
    assert "numerical trouble" in msg and "What to change in the spec" in msg
    assert "rescale the disturbances and weights: give 'disturbances'" in msg
    assert "loosen the H-inf bound design.hinf_bound = 5" in msg
    assert "add a disk {type: disk, radius_rad_s: R} to design.region" in msg
    assert "piece 1 (half-plane Re s < -0.002), piece 2 (sector damping >= 0.5" in msg
    assert "r_max" not in msg.split("Solver attempts")[0]      # no r_max in the spec, none in the advice
    _no_forbidden(res.output)


def test_numerical_trouble_advice_follows_the_spec(tmp_path, monkeypatch):
    _inaccurate(monkeypatch)
    (tmp_path / "vessel.yaml").write_text(yaml.safe_dump(VESSEL))
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump({**SPEC, "design": {"objective": "hinf", "rmax_deg_s": 30.0}}))
    res = _synth(spec, tmp_path)
    assert res.exit_code == 3, res.output
    msg = res.stderr
    assert "add a bounded pole region, e.g. design.region: [{type: disk" in msg
    assert "lower the prescribed r_max (design.rmax_deg_s / rmax_rad_s, now 30 deg/s)" in msg
    assert "design.hinf_bound" not in msg
    _no_forbidden(res.output)


def test_cvxpy_failure_texts_are_replaced(tmp_path, monkeypatch):
    """cvxpy's SolverError ("Try another solver, or solve with verbose=True ...") and a failing
    direct call reach the user in dpdesign's own words."""
    text = "Solver 'CLARABEL' failed. Try another solver, or solve with verbose=True for more information."

    def fail(self, *a, **k):
        raise cp.error.SolverError(text.replace("CLARABEL", k.get("solver") or "CLARABEL"))

    monkeypatch.setattr(cp.Problem, "solve", fail)
    monkeypatch.setattr(DirectLmiProblem, "solve", fail)
    res = _synth(_spec(tmp_path), tmp_path)
    assert res.exit_code == 3, res.output
    assert "CLARABEL stopped without a solution" in res.stderr and "SCS stopped without a solution" in res.stderr
    _no_forbidden(res.output)
    assert failure_text(cp.error.SolverError(text), "CLARABEL") == "CLARABEL stopped without a solution"


# -- 4. T_f against (5.54) --------------------------------------------------------------------
def test_slow_filter_warns_naming_5_54(tmp_path):
    spec = _spec(tmp_path, acceleration_feedback={"measured": ["surge", "sway"],
                                                  "filter": {"type": "lowpass", "T_f_s": 300.0}})
    res = runner.invoke(app, ["-q", "synth", str(spec), "-o", str(tmp_path / "out"), "--json"])
    assert res.exit_code == 0, res.output
    tau = min(5.6e6 / 6.0e4, 8.0e6 / 2.0e5)   # 40 s
    assert (f"warning: {spec}: acceleration_feedback.filter.T_f_s = 300 s breaks (5.54)" in res.stderr)
    assert f"vessel's min(m11/d11, m22/d22) = {tau:.4g} s" in res.stderr and "r_max bracket may be wide" in res.stderr
    (w,) = json.loads(res.stdout)[0]["warnings"]
    assert w["code"] == "filter-time-constant" and w["equation"] == "(5.54)"
    assert w["key"] == "acceleration_feedback.filter.T_f_s" and w["file"] == str(spec)
    # a fast filter: no warning
    ok = _spec(tmp_path, acceleration_feedback={"measured": ["surge", "sway"],
                                                "filter": {"type": "lowpass", "T_f_s": 4.0}})
    res = runner.invoke(app, ["-q", "synth", str(ok), "-o", str(tmp_path / "out2"), "--json"])
    assert res.exit_code == 0 and "warning" not in res.stderr and json.loads(res.stdout)[0]["warnings"] == []


# -- geometry of region emptiness against closed forms ---------------------------------------
@pytest.mark.parametrize("r, c, a", [(1.0, 1.0, 2.0), (1.0, 1.0, 1.999), (0.001, 0.0, 0.005), (0.5, 3.0, 3.4),
                                     (0.5, 3.0, 3.6), (2.0, -1.0, 0.5), (2.0, -1.0, 1.0), (1e-6, 10.0, 10.0)])
def test_disk_and_half_plane_empty_iff_c_plus_r_at_most_a(r, c, a):
    geo = region_intersection((disk(r, c), half_plane(a)))
    assert geo.empty == (c + r <= a)


@pytest.mark.parametrize("r, c, h1, h2", [(1.0, 5.0, 0.5, 3.9), (1.0, 5.0, 0.5, 4.0), (1.0, 5.0, 0.5, 4.1),
                                          (1.0, 5.0, 6.0, 7.0), (1.0, 5.0, 5.9, 7.0), (1.0, 1.0, 0.1, 0.2)])
def test_disk_and_vertical_strip(r, c, h1, h2):
    """Disk (-c-r, -c+r) on the real axis, strip (-h2, -h1): empty iff c + r <= h1 or c - r >= h2."""
    geo = region_intersection((disk(r, c), vertical_strip(h1, h2)))
    assert geo.empty == (c + r <= h1 or c - r >= h2)


def test_two_disks_and_the_pieces_that_never_empty_a_region():
    assert region_intersection((disk(1.0, 5.0), disk(1.0, 1.0))).empty          # (-6, -4) and (-2, 0)
    assert not region_intersection((disk(1.0, 5.0), disk(2.5, 2.0))).empty      # (-6, -4) and (-4.5, 0.5)
    # a sector and a horizontal strip hold a real interval up to 0: never the cause
    assert not region_intersection((half_plane(100.0), min_damping(0.99), horizontal_strip(1e-9))).empty
    assert not region_intersection((disk(1.0, -0.5), sector(0.1))).empty         # the disk reaches Re s < 0
    assert region_intersection(()).empty is False
    # right of the axis only: empty alone against stability
    geo = region_intersection((vertical_strip(-2.0, -1.0),))
    assert geo.empty and geo.left == 0 and geo.right is None
    assert STABILITY in geo.message((vertical_strip(-2.0, -1.0),))


def test_the_message_names_the_two_pieces_without_a_common_point():
    pieces = (min_damping(0.5), disk(0.001), horizontal_strip(1.0), half_plane(0.005))
    geo = region_intersection(pieces)
    assert geo.empty and {geo.left, geo.right} == {1, 3}
    assert geo.message(pieces).startswith("region piece 2 (disk radius 0.001 rad/s centred at 0) and piece 4 "
                                          "(half-plane Re s < -0.005) have no point in common")


def test_a_non_empty_intersection_holds_a_point_of_every_piece():
    """Random pieces: when the geometry says non-empty, the middle of the real section lies in every
    piece and in Re s < 0; when it says empty, no point of a dense sample lies in all of them."""
    rng = np.random.default_rng(7)
    makers = [lambda: half_plane(rng.uniform(0, 3)), lambda: disk(rng.uniform(0.1, 3), rng.uniform(-1, 4)),
              lambda: min_damping(rng.uniform(0.05, 0.95)), lambda: horizontal_strip(rng.uniform(0.1, 3)),
              lambda: vertical_strip(*sorted(rng.uniform(-1, 4, 2)))]
    grid = [complex(x, y) for x in np.linspace(-8, 0, 161)[:-1] for y in np.linspace(-4, 4, 41)]
    for _ in range(60):
        pieces = tuple(makers[i]() for i in rng.integers(0, len(makers), rng.integers(1, 4)))
        geo = region_intersection(pieces)
        if geo.empty:
            assert not any(all(pc.margin(z) < 0 for pc in pieces) for z in grid)
        else:
            x = 0.5 * (geo.lo + geo.hi) if np.isfinite(geo.lo) else geo.hi - 1.0
            assert x < 0 and all(pc.margin(complex(x)) < 0 for pc in pieces), [p.label for p in pieces]
        for pc in pieces:   # the real section agrees with the characteristic function
            lo, hi = real_section(pc)
            for x in np.linspace(-8, 5, 27):
                inside = pc.margin(complex(x)) < 0
                if inside:
                    assert lo <= x <= hi
                elif lo < x < hi and min(x - lo, hi - x) > 1e-9:
                    raise AssertionError((pc.label, x, lo, hi))
