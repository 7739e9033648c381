"""Issue 25 item 4: the LMI controller template, the metrics table's title, the observer advice."""

from __future__ import annotations

from pathlib import Path

import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.files.specs import read_spec
from dpdesign.report.observers import ObserverNumbers, lf_amplification_note

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()


def test_new_controller_method_lmi_validates_and_synthesises_without_warnings(tmp_path):
    v = ROOT / "specs" / "vessels" / "supply-vessel.yaml"
    res = runner.invoke(app, ["-q", "new", "controller", "sv-lmi", "--method", "lmi", "--vessel", str(v),
                              "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load((tmp_path / "sv-lmi.yaml").read_text())
    assert doc["method"] == "lmi" and doc["design"]["rmax_deg_s"] == 30
    assert read_spec(tmp_path / "sv-lmi.yaml").warnings == ()
    res = runner.invoke(app, ["-q", "--strict", "synth", str(tmp_path / "sv-lmi.yaml"), "-o", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output           # certified, practical gains (no warning under --strict)
    res = runner.invoke(app, ["new", "controller", "x", "--method", "lmi", "--afb", "0.78", "--vessel", str(v),
                              "-o", str(tmp_path)])
    assert res.exit_code == 2 and "no --afb with --method lmi" in res.stderr
    res = runner.invoke(app, ["new", "controller", "x", "--method", "mpc", "--vessel", str(v), "-o", str(tmp_path)])
    assert res.exit_code == 2 and "pole-placement or lmi" in res.stderr


def _obs(acc: bool) -> ObserverNumbers:
    return ObserverNumbers(name="o", description="", n_states=15, omega0_rad_s=8.0, rmax_deg_s=100.0,
                           rmax_upper_deg_s=101.0, structured=None, notch_depths={}, passband_gain=1.0, fig44=None,
                           sensitivity=None, lf_peak_gain=1.6, lf_peak_hz=0.18, lf_peak_damping=0.6,
                           has_acceleration_gain=acc)


def test_observer_advice_names_only_gains_the_observer_has():
    text = lf_amplification_note(_obs(False))        # a position-only observer has no K_f
    assert "a lower w_b trades it" in text and "K_f" not in text
    assert "a lower K_f or w_b trades it" in lf_amplification_note(_obs(True))


def test_metrics_table_is_titled_table_6_3_only_for_thesis_scenarios():
    report = (ROOT / "reports" / "cybership2" / "report.md").read_text()
    sv = report[report.index("### sv-head-seas"):report.index("### sv-failure")]
    assert "Performance indicators normalised to `sv-lmi-hinf-rmax`" in sv and "Thesis Table 6.3" not in sv
    cs2 = report[report.index("### cs2-head-seas"):report.index("### cs2-sway-step")]
    assert "Thesis Table 6.3 beside ours" in cs2
