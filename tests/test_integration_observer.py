"""Observer specs through the CLI: synth dispatch, regress against golden files, report section."""

import shutil
from pathlib import Path

import numpy as np
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.files.observer_gains import load_observer_gain_file
from dpdesign.report.observers import StateSpaceView

ROOT = Path(__file__).resolve().parents[1]
OBS = ROOT / "specs" / "observers"
GOLDEN = ROOT / "tests" / "golden"
runner = CliRunner()


def _hand_tuned(tmp_path: Path) -> Path:
    """A folder with the shipped observer specs that have no loop_design (the loop_design ones run
    a search of about a minute and are checked against their committed gain files by
    tests/test_observer_loop.py), beside a link to the vessels their paths name."""
    (tmp_path / "vessels").symlink_to(ROOT / "specs" / "vessels")
    folder = tmp_path / "observers"
    folder.mkdir()
    for p in OBS.glob("*.yaml"):
        if "loop_design:" not in p.read_text():
            shutil.copy(p, folder / p.name)
    return folder


def test_regress_observers_pass_and_perturbed_fail(tmp_path, shipped_gains):
    obs = _hand_tuned(tmp_path)
    res = runner.invoke(app, ["-q", "regress", str(obs), "--golden", str(GOLDEN), "--gains", str(shipped_gains)])
    assert res.exit_code == 0, res.output
    gold = tmp_path / "golden"
    shutil.copytree(GOLDEN, gold)
    p = gold / "cs2-position.gains.yaml"
    doc = yaml.safe_load(p.read_text())
    doc["gains"]["K21"][0][0] *= 1 + 1e-6
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["-q", "regress", str(obs), "--golden", str(gold), "--gains", str(shipped_gains)])
    assert res.exit_code == 1 and "gain K21" in res.output and "DRIFT" in res.output


def test_synth_and_report_observer(tmp_path):
    out = tmp_path / "gains"
    res = runner.invoke(app, ["-q", "synth", str(OBS / "cs2-position.yaml"), "-o", str(out)])
    assert res.exit_code == 0, res.output
    gf = out / "cs2-position.gains.yaml"
    doc = yaml.safe_load(gf.read_text())
    assert doc["schema"] == "dpdesign.observer-gains/1"
    # the stored linear observer notches the wave peak w0 and passes low frequencies (Fig. 4.4)
    view = StateSpaceView(load_observer_gain_file(gf).state_space)
    w0 = doc["sea_state"]["omega0_rad_s"]
    assert abs(view.response("y_x", "x_hat", np.array([w0]))[0]) < 1e-6
    assert abs(abs(view.response("y_x", "x_hat", np.array([1e-3]))[0]) - 1) < 1e-3
    rep = tmp_path / "rep"
    res = runner.invoke(app, ["-q", "report", str(gf), "-o", str(rep)])
    assert res.exit_code == 0, res.output
    md = (rep / "report.md").read_text()
    assert "Wave-filtering observers" in md and "cs2-position" in md
    assert (rep / "observer_cs2-position_fig44.png").read_bytes()[:4] == b"\x89PNG"


def test_report_refuses_tampered_observer_certificate(tmp_path):
    src = GOLDEN / "cs2-imu.gains.yaml"
    doc = yaml.safe_load(src.read_text())
    doc["rmax"]["rad_s"] *= 10  # claims ten times the certified rate
    p = tmp_path / "t.gains.yaml"
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["report", str(p), "-o", str(tmp_path / "rep")])
    assert res.exit_code == 2 and "certificate" in res.output
    assert not (tmp_path / "rep").exists()


def test_rmax_check_observer_gain_file():
    """Theorem 4.2 re-certified from the stored linear observer; the recomputed bound agrees
    with the stored one to the bracket tolerance, and a limit above it fails."""
    import json

    res = runner.invoke(app, ["rmax", "check", str(GOLDEN / "cs2-imu.gains.yaml"), "--json"])
    assert res.exit_code == 0, res.output
    rec = json.loads(res.stdout)[0]
    assert abs(rec["rmax_deg_s"] - rec["stored_rmax_deg_s"]) <= 3e-3 * rec["stored_rmax_deg_s"]
    assert rec["certificate"]["ok"] is True
    res = runner.invoke(app, ["rmax", "check", str(GOLDEN / "cs2-imu.gains.yaml"), "--limit",
                              str(1.01 * rec["rmax_deg_s"] * (1 + 3e-3))])
    assert res.exit_code == 1
