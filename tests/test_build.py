"""dpdesign build: a project file's outputs brought up to date by content hash, and build --check as
the CI gate (dpdesign/pipeline/build.py)."""

from __future__ import annotations

import json

import pytest
import yaml
from shipped import ROOT, SWAY
from typer.testing import CliRunner

from dpdesign.cli import app

run = CliRunner().invoke
PD = ROOT / "specs" / "scenarios" / "gains" / "cs2-sway-step-pd.gains.yaml"


def ok(res, code: int = 0) -> None:
    assert res.exit_code == code, res.output


def _steps(res) -> dict[str, str]:
    return {s["step"]: s["outcome"] for s in json.loads(res.output)["steps"]}


def _project(tmp_path):
    """`dpdesign new` for a vessel, a PID and a project; then a simulation (the sway step of the
    thesis with its fixed PD gains, shortened) and a report added to the project file."""
    ok(run(app, ["-q", "new", "project", "demo", "-o", str(tmp_path)]))
    v = tmp_path / "specs" / "vessels" / "boat.yaml"
    ok(run(app, ["-q", "new", "vessel", "boat", "--length-m", "40", "-o", str(v.parent)]))
    ok(run(app, ["-q", "new", "controller", "boat-pid", "--vessel", str(v), "-o", str(tmp_path / "specs" /
                                                                                     "controllers")]))
    ok(run(app, ["-q", "new", "observer", "boat-obs", "--vessel", str(v), "-o", str(tmp_path / "specs" / "observers")]))
    ok(run(app, ["-q", "new", "scenario", "boat-step", "--vessel", str(v),
                 "-o", str(tmp_path / "specs" / "scenarios")]))
    doc = yaml.safe_load((tmp_path / "dpdesign.yaml").read_text())
    doc["simulations"] = [{"scenario": "specs/scenarios/boat-step.yaml", "designs": ["boat-pid"],
                           "output": "out/sim/boat-step"}]
    doc["reports"] = [{"output": "reports/main", "designs": "all", "simulations": ["boat-step"]}]
    (tmp_path / "dpdesign.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return tmp_path


@pytest.mark.slow
def test_build_runs_what_changed_and_skips_what_is_current(tmp_path):
    p = _project(tmp_path)
    res = run(app, ["-q", "build", str(p), "--json", "--workers", "1"])
    ok(res)
    assert set(_steps(res).values()) == {"built"}
    assert set(_steps(res)) == {"synth:boat-pid", "synth:boat-obs", "simulate:out/sim/boat-step",
                                "report:reports/main"}
    assert (p / "out" / "gains" / "boat-pid.gains.yaml").is_file() and (p / "reports" / "main" / "report.md").is_file()
    report = (p / "reports" / "main" / "report.md").read_bytes()
    # nothing changed: every step current, nothing rewritten
    res = run(app, ["-q", "build", str(p), "--json"])
    ok(res)
    assert set(_steps(res).values()) == {"up to date"}
    # the vessel changes (one damping entry): every step that read it, and what depends on them
    v = p / "specs" / "vessels" / "boat.yaml"
    v.write_text(v.read_text().replace("yaw_rate_limit_deg_s:", "# edited\nyaw_rate_limit_deg_s:"))
    res = run(app, ["-q", "build", str(p), "--json", "--workers", "1"])
    ok(res)
    assert set(_steps(res).values()) == {"built"}       # same gains, but the inputs changed: rebuilt
    assert (p / "reports" / "main" / "report.md").read_bytes() == report    # and deterministic
    # an output edited by hand is rebuilt, and only that step: it writes the same bytes again, so the
    # report that read them is still current (content hashes, not time stamps)
    g = p / "out" / "gains" / "boat-obs.gains.yaml"
    before = g.read_bytes()
    g.write_text(g.read_text() + "\n# edited\n")
    res = run(app, ["-q", "build", str(p), "--json"])
    ok(res)
    assert _steps(res) == {"synth:boat-pid": "up to date", "synth:boat-obs": "built",
                           "simulate:out/sim/boat-step": "up to date", "report:reports/main": "up to date"}
    assert g.read_bytes() == before
    # --force rebuilds every step
    res = run(app, ["-q", "build", str(p), "--json", "--force", "--workers", "1"])
    assert set(_steps(res).values()) == {"built"}


def test_build_check_is_the_ci_gate(tmp_path):
    p = _project(tmp_path)
    res = run(app, ["-q", "build", str(p), "--check"])
    ok(res, 1)
    assert "MISSING golden file" in res.output and "--update-golden" in res.output
    ok(run(app, ["-q", "build", str(p), "--update-golden"]))
    assert sorted(f.name for f in (p / "tests" / "golden").iterdir()) == ["boat-obs.gains.yaml",
                                                                          "boat-pid.gains.yaml"]
    res = run(app, ["-q", "build", str(p), "--check", "--json"])
    ok(res)
    doc = json.loads(res.output)
    assert doc["ok"] and {c["design"] for c in doc["limits"]} == {"boat-pid", "boat-obs"}
    assert all(c["rmax_deg_s"] >= c["limit_deg_s"] for c in doc["limits"])
    assert not (p / "out").exists()                   # --check writes nothing
    # a certified r_max below the vessel's limit fails the gate, naming the design
    v = p / "specs" / "vessels" / "boat.yaml"
    d = yaml.safe_load(v.read_text())
    d["yaw_rate_limit_deg_s"] = 1e5
    v.write_text(yaml.safe_dump(d))
    res = run(app, ["-q", "build", str(p), "--check"])
    ok(res, 1)
    assert "FAIL boat-pid" in res.output


def test_project_file_errors_name_the_key(tmp_path):
    p = _project(tmp_path)
    doc = yaml.safe_load((p / "dpdesign.yaml").read_text())
    doc["reports"][0]["simulations"] = ["no-such-scenario"]
    (p / "dpdesign.yaml").write_text(yaml.safe_dump(doc))
    res = run(app, ["-q", "build", str(p)])
    ok(res, 2)
    assert "reports[0].simulations" in res.output and "no-such-scenario" in res.output
    doc["designs"] = ["specs/vessels/*.yaml"]
    (p / "dpdesign.yaml").write_text(yaml.safe_dump(doc))
    res = run(app, ["-q", "build", str(p)])
    ok(res, 2)
    assert "none a design spec" in res.output
    res = run(app, ["-q", "build", str(tmp_path / "nowhere")])
    ok(res, 2)
    assert "dpdesign new project" in res.output


def test_this_repository_builds_from_its_project_file():
    """The README's main job is `dpdesign build` on ./dpdesign.yaml: the shipped designs, the two
    thesis scenarios and the committed report."""
    from dpdesign.files.project import load_project
    from dpdesign.files.reader import SpecReader
    from dpdesign.pipeline.build import project_designs

    proj = load_project(ROOT)
    specs, skipped = project_designs(proj, SpecReader())
    # every shipped design but the loop_design observers, whose gain files are committed
    # (tests/test_observer_loop.py checks them against their specs)
    loop = {p.stem for p in (ROOT / "specs" / "observers").glob("*.yaml") if "loop_design:" in p.read_text()}
    assert loop == {"cs2-imu-loop", "cs2-imu-loop-afb", "sv-imu-loop"}
    assert {s.stem for s in specs} == {p.stem for p in (ROOT / "specs" / "controllers").glob("*.yaml")} | \
        {p.stem for p in (ROOT / "specs" / "observers").glob("*.yaml")} - loop
    assert [s.scenario for s in proj.simulations] == [ROOT / "specs" / "scenarios" / "cs2-head-seas.yaml", SWAY,
                                                      ROOT / "specs" / "scenarios" / "sv-head-seas.yaml",
                                                      ROOT / "specs" / "scenarios" / "sv-failure.yaml"]
    # the full-scale vessel's quasi-static capability, intact and after each redundancy group's loss
    assert [(c.vessel, c.output, c.failures, c.campaigns) for c in proj.capabilities] == [
        (ROOT / "specs" / "vessels" / "supply-vessel-truth.yaml", ROOT / "reports" / "supply-vessel-capability", None,
         (ROOT / "reports" / "sv-capability",)),
        (ROOT / "specs" / "vessels" / "cybership2-capability.yaml", ROOT / "reports" / "cybership2-capability",
         ("bow", "port"), ())]
    assert proj.simulations[1].designs[0].gain_file == PD
    assert proj.reports[0].output == ROOT / "reports" / "cybership2" and proj.golden == ROOT / "tests" / "golden"
    # the committed capability campaign's summary goes into the report (the campaign is not re-run)
    assert proj.reports[0].campaigns == (ROOT / "reports" / "cs2-capability", ROOT / "reports" / "sv-capability")
