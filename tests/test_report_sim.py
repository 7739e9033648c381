"""Closed-loop sections of the report (dpdesign/report/simulation.py) and the simulate -> report hand-over."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core.errors import InputError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.sim_results import load_simulation
from dpdesign.report.simulation import in_loop_norms, render_simulation_section

ROOT = Path(__file__).resolve().parents[1]
SCN = ROOT / "specs" / "scenarios"
GOLDEN = ROOT / "tests" / "golden"


@pytest.fixture(scope="module")
def sway_sim(tmp_path_factory):
    d = tmp_path_factory.mktemp("sim")
    doc = yaml.safe_load((SCN / "cs2-sway-step.yaml").read_text())
    doc["duration_s"] = 8.0
    doc["allocation"]["alpha_max_deg"] = [0.0, 32.0]
    doc["vessel"] = str(SCN.parent / "vessels" / "cybership2-truth.yaml")
    scn = d / "short.yaml"
    scn.write_text(yaml.safe_dump(doc))
    out = d / "out"
    res = CliRunner().invoke(app, ["-q", "simulate", str(scn),
                                   "--design", str(SCN / "gains" / "cs2-sway-step-pd.gains.yaml"),
                                   "-o", str(out), "--no-csv", "--workers", "1"])
    assert res.exit_code == 0, res.output
    return out


def test_simulate_writes_a_readable_metrics_document(sway_sim):
    sim = load_simulation(sway_sim)
    assert sim.scenario == "cs2-sway-step"
    assert sim.info["alpha_max_deg"] == [0.0, 32.0]
    assert sim.info["estimator"] == "perfect"
    assert not (sway_sim / "runs").exists()          # --no-csv
    raw = json.loads((sway_sim / "metrics.json").read_text())["info"]["figures"]
    assert raw and sim.figures == raw            # every figure the document names was written
    assert {p.name for p in sway_sim.glob("*.png")} == set(raw)
    # the power table relative to 0 deg agrees with the runs' own peak powers in the document
    runs = {r["label"]: r for r in json.loads((sway_sim / "metrics.json").read_text())["runs"]}
    a0 = next(k for k in runs if k.endswith("-a0-s0"))
    a32 = next(k for k in runs if k.endswith("-a32-s0"))
    for n, v in sim.power[a32].items():
        assert v["peak_power"] == pytest.approx(runs[a32]["peak_power"][n] / runs[a0]["peak_power"][n], rel=1e-12)


def test_report_includes_the_simulation_beside_the_thesis(sway_sim, tmp_path, cs2_gainfiles):
    out = tmp_path / "rep"      # the PID without a loading set: no robust section to recompute
    res = CliRunner().invoke(app, ["-q", "report", str(cs2_gainfiles["cs2-pid"]), "--no-sweep",
                                   "--simulation", str(sway_sim), "-o", str(out)])
    assert res.exit_code == 0, res.output
    md = (out / "report.md").read_text()
    assert "## Closed-loop simulation" in md and "thesis at 32 deg: main propellers about 15 %" in md
    sim = load_simulation(sway_sim)
    label32 = [k for k in sim.power if k.endswith("-a32-s0")][0]
    bow = sim.power[label32]["bow"]["peak_power"]
    assert f"| {label32} |" in md and f"{100 * bow:.0f} %" in md
    for f in sim.figures:
        assert (out / f"sim_cs2-sway-step_{f}").read_bytes() == (sway_sim / f).read_bytes()
    assert md.index("## Closed-loop simulation") < md.index("## Data files")


def _fake_63(tmp_path, info: dict):
    fake = {"schema": "dpdesign.sim-metrics/1", "scenario": "hs", "baseline": "cs2-pid",
            "info": {"alpha_max_deg": [None], "seeds": 2, **info},
            "table_6_3": [{"design": "cs2-afb-high", "n_seeds": 2,
                           "ratios": {"s_x": {"mean": 0.9061, "std": 0.0042}}}],
            "runs": [], "power_relative_to_alpha0": {}}
    (tmp_path / "metrics.json").write_text(json.dumps(fake))
    return render_simulation_section([load_simulation(tmp_path)], lambda s, f: f)


def test_no_thesis_numbers_unless_the_scenario_and_the_design_reproduce_the_thesis(tmp_path):
    """A scenario without ``reproduces`` (any sea state), or a design not recognised as the thesis's,
    gets no thesis column: Table 6.3's numbers belong to the thesis's experiment only."""
    for info in ({}, {"reproduces": "thesis-table-6.3", "thesis_designs": {}},
                 {"thesis_designs": {"cs2-afb-high": "high-afb"}}):
        md = _fake_63(tmp_path, info)
        assert "thesis" not in md.lower() and "0.83" not in md, info
        row = [line for line in md.splitlines() if line.startswith("| cs2-afb-high")][0]
        assert [c.strip() for c in row.strip("|").split("|")][1:3] == ["0.906 ± 0.004", "—"]


def test_table_63_rows_sit_beside_the_thesis_values(tmp_path):
    fake = {"schema": "dpdesign.sim-metrics/1", "scenario": "hs", "baseline": "cs2-pid",
            "info": {"alpha_max_deg": [None], "seeds": 2, "reproduces": "thesis-table-6.3",
                     "thesis_designs": {"cs2-afb-high": "high-afb"}},
            "table_6_3": [{"design": "cs2-afb-high", "n_seeds": 2,
                           "ratios": {"s_x": {"mean": 0.9061, "std": 0.0042}}}],
            "runs": [], "power_relative_to_alpha0": {}}
    (tmp_path / "metrics.json").write_text(json.dumps(fake))
    md = render_simulation_section([load_simulation(tmp_path)], lambda s, f: f)
    row = [line for line in md.splitlines() if line.startswith("| cs2-afb-high")][0]
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[1] == "0.906 ± 0.004" and cells[2] == "0.83"     # thesis Table 6.3, high AFB s_x
    assert cells[9] == "—" and cells[10] == "1.02"      # mean tau1 not in this document; thesis 1.02


def _metrics(sway_sim, tmp_path, mutate):
    doc = json.loads((sway_sim / "metrics.json").read_text())
    mutate(doc)
    d = tmp_path / "bad"
    d.mkdir()
    for f in doc["info"].get("figures", []) if isinstance(doc.get("info"), dict) else []:
        if isinstance(f, str) and "/" not in f and (sway_sim / f).is_file():
            (d / f).write_bytes((sway_sim / f).read_bytes())
    (d / "metrics.json").write_text(json.dumps(doc))
    return d


@pytest.mark.parametrize("mutate, key", [
    (lambda d: d.pop("scenario"), "scenario"),
    (lambda d: d["runs"][0].pop("indicators"), "runs[0].indicators"),
    (lambda d: d.__setitem__("info", "hello"), "info"),
    (lambda d: d["table_6_3"][0].pop("ratios"), "table_6_3[0].ratios"),
    (lambda d: d.__setitem__("scenario", "../escaped"), "scenario"),
    (lambda d: d["info"]["figures"].append("/etc/hostname"), "info.figures"),
    (lambda d: d["info"]["figures"].append("missing.png"), "info.figures"),
])
def test_malformed_metrics_are_refused_naming_the_key(sway_sim, tmp_path, mutate, key):
    d = _metrics(sway_sim, tmp_path, mutate)
    with pytest.raises(InputError) as exc:
        load_simulation(d)
    assert exc.value.key is not None and exc.value.key.startswith(key)
    out = tmp_path / "rep"
    res = CliRunner().invoke(app, ["report", str(GOLDEN / "cs2-pid.gains.yaml"), str(GOLDEN / "cs2-imu.gains.yaml"),
                                   "--no-sweep", "--simulation", str(d), "-o", str(out)])
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output and not out.exists()


def test_two_folders_of_one_scenario_are_refused(sway_sim, tmp_path):
    res = CliRunner().invoke(app, ["report", str(GOLDEN / "cs2-pid.gains.yaml"), "--no-sweep",
                                   "--simulation", str(sway_sim), "--simulation", str(sway_sim),
                                   "-o", str(tmp_path / "rep")])
    assert res.exit_code == 2 and "distinct scenarios" in res.output and not (tmp_path / "rep").exists()


def test_rerun_into_the_same_folder_removes_its_own_stale_outputs_and_nothing_else(sway_sim, tmp_path):
    """A rerun removes what the previous run of simulate wrote there and this one does not
    (its manifest), and never a file it did not write (a user's PNG and CSV stay)."""
    d = tmp_path / "sim"
    (d / "runs").mkdir(parents=True)
    (d / "runs" / "mine.csv").write_text("t\n0\n")
    (d / "my-figure.png").write_bytes(b"png")
    scn = tmp_path / "short.yaml"
    doc = yaml.safe_load((SCN / "cs2-sway-step.yaml").read_text())
    doc.update(duration_s=2.0, vessel=str(SCN.parent / "vessels" / "cybership2-truth.yaml"))
    gains = str(SCN / "gains" / "cs2-sway-step-pd.gains.yaml")
    for alphas in ([0.0, 10.0], [0.0]):
        doc["allocation"]["alpha_max_deg"] = alphas
        scn.write_text(yaml.safe_dump(doc))
        res = CliRunner().invoke(app, ["-q", "simulate", str(scn), "--design", gains, "-o", str(d), "--workers", "1"])
        assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (d / "runs").glob("*.csv")) == ["cs2-sway-step-pd-a0-s0.csv", "mine.csv"]
    assert (d / "my-figure.png").read_bytes() == b"png"
    assert not list(d.glob("*a10*.png")) and list(d.glob("*a0*.png"))
    assert not [p for p in d.rglob("*") if p.name.startswith(".dpdesign-tmp-")]


def test_in_loop_section_states_what_its_rows_show(tmp_path, cs2_gainfiles):
    out = tmp_path / "rep"      # the designs without a loading set: no robust section to recompute
    res = CliRunner().invoke(app, ["-q", "report", str(cs2_gainfiles["cs2-pid"]),
                                   str(cs2_gainfiles["cs2-afb-high"]),
                                   str(GOLDEN / "cs2-imu.gains.yaml"), str(GOLDEN / "cs2-imu-dp.gains.yaml"),
                                   "--no-sweep", "-o", str(out)])
    assert res.exit_code == 0, res.output
    md = (out / "report.md").read_text()
    assert "## Output feedback" in md
    facts = {line.split(":")[0][2:]: line for line in md.splitlines() if line.startswith("- cs2-imu")}
    assert "the same for every design within 5 %" in facts["cs2-imu"]          # ~1.0 m/N for both designs
    assert "keep their state-feedback order" in facts["cs2-imu-dp"]
    rows = [line for line in md.splitlines() if line.startswith("| cs2-imu-dp | cs2-afb-high")]
    assert rows and float(rows[0].split("|")[4]) < 1.0                       # ratio to PID in the loop
    assert "`in_loop_norms.csv`" in md and "`tf_sweep.csv`" not in md        # --no-sweep writes none


def test_bad_simulation_folders_are_refused(tmp_path):
    with pytest.raises(InputError, match="metrics.json"):
        load_simulation(tmp_path)
    (tmp_path / "metrics.json").write_text(json.dumps({"schema": "something/1"}))
    with pytest.raises(InputError, match="dpdesign.sim-metrics/1"):
        load_simulation(tmp_path)
    res = CliRunner().invoke(app, ["report", str(GOLDEN / "cs2-pid.gains.yaml"), "--simulation", str(tmp_path),
                                   "-o", str(tmp_path / "rep")])
    assert res.exit_code == 2 and not (tmp_path / "rep").exists()


def test_in_loop_rows_put_the_baseline_first_and_skip_backstepping():
    gfs = [load_gain_file(GOLDEN / f"{n}.gains.yaml") for n in ("cs2-afb-high", "cs2-backstepping", "cs2-pid")]
    from dpdesign.pipeline.inputs import load_observer_gains

    path = GOLDEN / "cs2-imu-dp.gains.yaml"
    obs = load_observer_gains(path)
    rows = in_loop_norms(gfs, [obs], baseline="cs2-pid")
    assert [r.design for r in rows] == ["cs2-pid", "cs2-afb-high"]
    # the state-feedback column is Table 6.2's w1 -> x H-inf of the same design
    assert rows[0].state_hinf_x == pytest.approx(0.02692, rel=1e-3)
    assert np.isfinite(rows[1].hinf_x) and rows[1].hinf_x < rows[0].hinf_x
    # an observer of another design model (D changed) is not paired with these controllers
    other = replace(obs, D=obs.D * 1.1)
    assert in_loop_norms(gfs, [other], baseline="cs2-pid") == []


def test_aborted_writer_removes_the_folders_it_created(tmp_path):
    from dpdesign.core.atomic import AtomicDirWriter

    target = tmp_path / "new" / "deeper"
    with pytest.raises(RuntimeError), AtomicDirWriter() as w:
        w.stage_text(target / "a.txt", "x")
        raise RuntimeError("rendering failed")
    assert not (tmp_path / "new").exists() and list(tmp_path.iterdir()) == []
