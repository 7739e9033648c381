"""An engineer's own vessel end to end (issue: from thesis reproduction to workbench): a vessel that
is not in specs/, written with `dpdesign new` alone, through synth, rmax check, report, simulate,
regress and build; its report states nothing about the thesis."""

from __future__ import annotations

import csv
import json
import re

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.files.gainfile import load_gain_file
from dpdesign.modelling.froude import REF_D, REF_M, REF_OMEGA_RAD_S, Froude

run = CliRunner().invoke

#: statements that belong to the thesis's experiments, never to another vessel's report
THESIS_PHRASES = ("Table 6.1", "Table 6.2", "Table 6.3", "Fig. 6.1", "Fig. 7.14", "thesis [deg/s]", "ours / thesis",
                  "agrees with the thesis", "Why ours differ", "4.83", "Standard PID", "Low AFB", "High AFB",
                  "1.33 Hz", "naive raw solve")


def ok(res, code: int = 0) -> None:
    assert res.exit_code == code, res.output


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    """A blank folder filled by `dpdesign new` only: a 90 m, 5.6e6 kg vessel, a PID and an AFB
    design, an observer, a step scenario, and the gain files."""
    d = tmp_path_factory.mktemp("own-vessel")
    v = d / "specs" / "vessels" / "my-ship.yaml"
    ok(run(app, ["-q", "new", "vessel", "my-ship", "--length-m", "90", "--mass-kg", "5.6e6", "-o", str(v.parent)]))
    ok(run(app, ["-q", "new", "controller", "my-pid", "--vessel", str(v), "-o", str(d / "specs" / "controllers")]))
    ok(run(app, ["-q", "new", "controller", "my-afb", "--afb", "0.78", "--vessel", str(v),
                 "-o", str(d / "specs" / "controllers")]))
    ok(run(app, ["-q", "new", "observer", "my-obs", "--vessel", str(v), "-o", str(d / "specs" / "observers")]))
    ok(run(app, ["-q", "new", "scenario", "my-step", "--vessel", str(v), "-o", str(d / "specs" / "scenarios")]))
    ok(run(app, ["-q", "synth", *map(str, sorted((d / "specs" / "controllers").glob("*.yaml"))),
                 str(d / "specs" / "observers" / "my-obs.yaml"), "-o", str(d / "out" / "gains")]))
    return d


def test_templates_are_froude_scaled_from_the_thesis(project):
    """The vessel template is Table E.1 scaled by lambda = 90 / 1.255, mu = 5.6e6 / 23.8 (Bis
    system: kg m^a s^c by mu lambda^(a + c/2)); the controller's Omega is the thesis's / sqrt(lambda)."""
    doc = yaml.safe_load((project / "specs" / "vessels" / "my-ship.yaml").read_text())
    lam, mu = 90 / 1.255, 5.6e6 / 23.8
    assert np.allclose(doc["M"], REF_M * mu * lam ** np.array([[0, 0, 1], [0, 0, 1], [1, 1, 2]]), rtol=1e-3)
    assert doc["D"][0][0] == pytest.approx(REF_D[0, 0] * mu / np.sqrt(lam), rel=1e-3)
    assert doc["D"][2][2] == pytest.approx(REF_D[2, 2] * mu * lam ** 1.5, rel=1e-3)
    ctrl = yaml.safe_load((project / "specs" / "controllers" / "my-pid.yaml").read_text())
    fr = Froude.from_inertia(np.array(doc["M"]), 90.0)
    assert np.allclose(ctrl["tuning"]["Omega_rad_s"], REF_OMEGA_RAD_S / np.sqrt(lam), rtol=5e-3)
    assert fr.lam == pytest.approx(lam)
    afb = yaml.safe_load((project / "specs" / "controllers" / "my-afb.yaml").read_text())
    tc = min(doc["M"][0][0] / doc["D"][0][0], doc["M"][1][1] / doc["D"][1][1])
    assert afb["acceleration_feedback"]["filter"]["T_f_s"] == pytest.approx(0.1 * tc, rel=0.03)   # (5.54)


def test_new_refuses_what_it_cannot_write(project, tmp_path):
    v = project / "specs" / "vessels" / "my-ship.yaml"
    res = run(app, ["new", "vessel", "my-ship", "-o", str(v.parent)])
    ok(res, 2)
    assert "an existing file" in res.output and "--force" in res.output
    res = run(app, ["new", "controller", "c", "-o", str(tmp_path)])
    ok(res, 2)
    assert "--vessel" in res.output
    res = run(app, ["new", "hull", "c", "-o", str(tmp_path)])
    ok(res, 2)
    assert "one of ['vessel', 'controller', 'observer', 'scenario', 'project']" in res.output
    res = run(app, ["new", "vessel", "../x", "-o", str(tmp_path)])
    ok(res, 2)
    assert not list(tmp_path.iterdir())


def test_rmax_check_of_the_new_designs(project):
    res = run(app, ["-q", "rmax", "check", *map(str, sorted((project / "out" / "gains").glob("*.gains.yaml"))),
                    "--json"])
    ok(res)
    recs = json.loads(res.output)
    assert {r["name"] for r in recs} == {"my-pid", "my-afb", "my-obs"}
    for r in recs:
        assert r["ok"] and r["certificate"]["ok"] and r["rmax_deg_s"] >= 10 * r["limit_deg_s"]
        # the recomputation is synth's computation (for the observer too: its port-starboard symmetry is
        # taken from the state names), so it certifies the value the gain file states
        assert r["rmax_deg_s"] == pytest.approx(r["stored_rmax_deg_s"], rel=1e-6), r["name"]


def test_report_of_the_new_vessel_states_nothing_about_the_thesis(project):
    out = project / "report"
    gains = sorted((project / "out" / "gains").glob("*.gains.yaml"))
    ok(run(app, ["-q", "report", *map(str, gains), "-o", str(out)]))
    md = (out / "report.md").read_text()
    for phrase in THESIS_PHRASES:
        assert phrase not in md, phrase
    assert md.startswith("# dpdesign design report: my-ship\n")
    # the T_f rule from this vessel's own time constants (min(m11/d11, m22/d22) of the template)
    g = load_gain_file(project / "out" / "gains" / "my-afb.gains.yaml")
    tc = min(g.M[0, 0] / g.D[0, 0], g.M[1, 1] / g.D[1, 1])
    assert f"min(m11/d11, m22/d22) = {tc:.3g} s of my-ship" in md
    sweep = [float(m) for m in re.findall(r"^\| my-afb \| ([0-9.e+-]+) \|", md, flags=re.M)]
    assert min(sweep) == pytest.approx(0.01 * tc, rel=0.01) and max(sweep) == pytest.approx(tc, rel=0.01)
    assert g.filter.T_f_s in sweep
    assert not (out / "table61.csv").exists() and (out / "rmax.csv").is_file()


def test_report_of_the_supply_vessel_alone(tmp_path):
    """The shipped full-scale vessel's LMI design alone: one design, nothing to compare, no thesis."""
    from shipped import GOLDEN

    ok(run(app, ["-q", "report", str(GOLDEN / "sv-lmi-hinf-rmax.gains.yaml"), "-o", str(tmp_path)]))
    md = (tmp_path / "report.md").read_text()
    for phrase in THESIS_PHRASES:
        assert phrase not in md, phrase
    assert "normalised to" not in md and "ordering" not in md     # nothing to compare with
    assert "sv-lmi-hinf-rmax | custom | 528.40 | 528.50 |" in md    # the grid r_max of its golden file


def test_simulate_the_new_scenario(project):
    out = project / "sim"
    res = run(app, ["-q", "simulate", str(project / "specs" / "scenarios" / "my-step.yaml"),
                    "--design", str(project / "out" / "gains" / "my-pid.gains.yaml"),
                    "--design", str(project / "out" / "gains" / "my-afb.gains.yaml"),
                    "-o", str(out), "--workers", "1", "--json"])
    ok(res)
    doc = json.loads((out / "metrics.json").read_text())
    assert doc["info"]["reproduces"] is None and doc["info"]["thesis_designs"] == {}
    assert "thesis_table_6_3" not in doc
    scn = yaml.safe_load((project / "specs" / "scenarios" / "my-step.yaml").read_text())
    step = scn["reference"]["setpoints"][1]["eta"][1]
    csvs = sorted((out / "runs").glob("*.csv"))
    assert len(csvs) == 2
    for f in csvs:
        rows = list(csv.DictReader(f.read_text().splitlines()))
        # the step is reached: the final East position within 5 % of the set-point, heading held
        assert float(rows[-1]["y"]) == pytest.approx(step, rel=0.05), f.name
        assert abs(float(rows[-1]["psi"])) < 1e-3


def test_regress_skips_what_is_not_a_design_and_gates_drift(project):
    golden = project / "golden"
    specs = project / "specs"
    # gain files written next to the specs must be skipped, like the vessel and scenario specs
    (specs / "controllers" / "my-pid.gains.yaml").write_bytes((project / "out" / "gains" / "my-pid.gains.yaml")
                                                              .read_bytes())
    ok(run(app, ["-q", "regress", str(specs), "--golden", str(golden), "--update"]))
    res = run(app, ["-q", "regress", str(specs), "--golden", str(golden)])
    ok(res)
    assert "skipped 3 file(s) that are not design specs" in res.output
    for f in ("my-ship.yaml (vessel spec)", "my-step.yaml (scenario spec)", "my-pid.gains.yaml (gain file)"):
        assert f in res.output
    # a drift: the golden Kp entry changed in its 8th digit must show at the digits that reveal it
    doc = yaml.safe_load((golden / "my-pid.gains.yaml").read_text())
    kp = doc["gains"]["Kp"][0][0]
    doc["gains"]["Kp"][0][0] = kp * (1 + 3e-8)
    (golden / "my-pid.gains.yaml").write_text(yaml.safe_dump(doc))
    res = run(app, ["-q", "regress", str(specs), "--golden", str(golden)])
    ok(res, 1)
    line = next(ln for ln in res.output.splitlines() if "DRIFT" in ln)
    golden_s, current_s = re.split(r"\s{2,}", line.strip())[2:4]
    assert golden_s != current_s and float(golden_s) == pytest.approx(kp * (1 + 3e-8), rel=1e-9)
    assert f"dpdesign regress {specs} --golden {golden} --update" in res.output


def test_froude_scaled_thesis_design_keeps_the_thesis_ratios(project):
    """Bis/Froude similarity: the normalised ratios of Table 6.2 do not depend on the vessel's size.
    The templates (the thesis's tuning scaled to 90 m, rounded to 3 digits) give the H-inf and
    energy-to-peak ratios of the Cybership II designs (golden files) to 1e-3, and the thesis's
    published 0.56 within its 0.02."""
    from shipped import GOLDEN

    from dpdesign.report.thesis import THESIS

    def ratios(afb, pid):
        a, p = (yaml.safe_load(f.read_text())["norms"] for f in (afb, pid))
        return {k: a[ch][k] / p[ch][k] for ch in ("w_surge->x",) for k in ("hinf", "energy_to_peak")}

    ours = ratios(project / "out" / "gains" / "my-afb.gains.yaml", project / "out" / "gains" / "my-pid.gains.yaml")
    cs2 = ratios(GOLDEN / "cs2-afb-low.gains.yaml", GOLDEN / "cs2-pid.gains.yaml")
    for k in ours:
        assert ours[k] == pytest.approx(cs2[k], abs=1e-3), k
    assert abs(ours["hinf"] - THESIS["low-afb"]["hinf_x"]) <= 0.02
