"""Plausibility warnings (issue 25 item 3; dpdesign.modelling.plausibility): each triggered by a
named bad value, none by a shipped spec or design, listed in --json, an error with --strict."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app, hoist_global_options
from dpdesign.core.diagnostics import WarningCode
from dpdesign.files.campaign_spec import load_campaign
from dpdesign.files.gainfile import GainFile, read_gain_file
from dpdesign.files.reader import SpecReader
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.files.specs import FileKind, file_kind, read_spec
from dpdesign.files.vessel_spec import load_vessel
from dpdesign.modelling import plausibility as pl

ROOT = Path(__file__).resolve().parents[1]
VESSELS = ROOT / "specs" / "vessels"
runner = CliRunner()


def _run(args: list[str]):
    """The CLI as the console script runs it (global flags such as --strict accepted after the command)."""
    return runner.invoke(app, hoist_global_options(args))


def _write(path: Path, doc: dict) -> Path:
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _vessel(tmp_path: Path, name: str = "cybership2.yaml", **changes) -> Path:
    doc = yaml.safe_load((VESSELS / name).read_text())
    doc.update(changes)
    return _write(tmp_path / f"v-{name}", doc)


def _pid(tmp_path: Path, vessel: Path, omega) -> Path:
    doc = yaml.safe_load((ROOT / "specs" / "controllers" / "cs2-pid.yaml").read_text())
    doc["vessel"] = str(vessel)
    doc["tuning"]["Omega_rad_s"] = list(omega)
    return _write(tmp_path / "pid.yaml", doc)


def test_no_shipped_spec_warns():
    reader = SpecReader()
    for f in sorted((ROOT / "specs").rglob("*.yaml")):
        kind = file_kind(reader.load(f).data)
        if kind is FileKind.DESIGN:
            assert read_spec(f, reader).warnings == (), f
        elif kind is FileKind.VESSEL:
            assert reader.vessel(f).warnings == (), f
        elif kind is FileKind.SCENARIO:
            load_scenario(f, reader)
        elif kind is FileKind.CAMPAIGN:
            load_campaign(f, reader)
    assert reader.warnings == ()


@pytest.mark.parametrize("gains", sorted((ROOT / "tests" / "golden").glob("*.gains.yaml")), ids=lambda p: p.name)
def test_no_shipped_design_has_impractical_gains(gains):
    gf = read_gain_file(gains)
    if not isinstance(gf, GainFile):
        pytest.skip("observer gain file")
    name = "supply-vessel.yaml" if "Supply" in gf.vessel_name else "cybership2.yaml"
    vessel = load_vessel(VESSELS / name)
    ng = pl.normalised_gain(vessel, gf.Ki, gf.Kp, gf.Kd, gf.Ka)
    assert max(ng.values()) < pl.GAIN_RATIO_MAX / 10     # a decade of margin (at most 93 today)


def test_yaw_rate_limit_in_rad_s_warns(tmp_path):
    v = load_vessel(_vessel(tmp_path, yaw_rate_limit_deg_s=0.05))
    (w,) = v.warnings
    assert w.code is WarningCode.YAW_RATE_LIMIT and w.key == "yaw_rate_limit_deg_s" and w.value == "0.05 deg/s"
    assert "probably the limit in rad/s: 0.05 rad/s = 2.865 deg/s" in w.suggestion
    assert w.file == str(tmp_path / "v-cybership2.yaml")
    assert load_vessel(_vessel(tmp_path, yaw_rate_limit_deg_s=1.0)).warnings == ()


def test_mass_in_tonnes_warns_by_length_and_by_block_coefficient(tmp_path):
    doc = yaml.safe_load((VESSELS / "supply-vessel.yaml").read_text())
    M = np.array(doc["M"], float)
    M[0, 0] /= 1000.0                                   # 6764.4: tonnes written as kg
    (w,) = load_vessel(_vessel(tmp_path, "supply-vessel.yaml", M=M.tolist())).warnings
    assert w.code is WarningCode.MASS and w.key == "M[0][0]" and w.value == "6764.4 kg"
    assert "m11 / (rho L^3) = 1.49e-05" in w.message and "probably the mass in tonnes" in w.suggestion
    # with a current table the beam x draught is known: the block coefficient is checked
    (w,) = load_vessel(_vessel(tmp_path, "supply-vessel-truth.yaml", M=M.tolist())).warnings
    assert "m11 / (rho L B T)" in w.message and "environment.current.frontal_area_m2 = 102" in w.message
    # 30 % heavier than the shipped supply vessel: still a ship
    M[0, 0] *= 1300.0
    assert load_vessel(_vessel(tmp_path, "supply-vessel.yaml", M=M.tolist())).warnings == ()


def test_new_vessel_mass_kg_6400_for_82_m_warns_in_json_and_strict_exits_2(tmp_path):
    res = _run(["-q", "new", "vessel", "big", "--length-m", "82", "--mass-kg", "6400",
                              "-o", str(tmp_path), "--json"])
    assert res.exit_code == 0, res.output
    (w,) = json.loads(res.stdout)["warnings"]
    assert w["code"] == "implausible-mass" and w["key"] == "--mass-kg" and w["value"] == "6400 kg"
    assert "--mass-kg 6.4e+06" in w["suggestion"]
    assert "warning: " in res.stderr and "--mass-kg 6400 with --length-m 82" in res.stderr   # also with -q
    res = _run(["new", "vessel", "big2", "--length-m", "82", "--mass-kg", "6400", "-o",
                              str(tmp_path), "--strict"])
    assert res.exit_code == 2 and "made an error by --strict" in res.stderr
    assert not (tmp_path / "big2.yaml").exists()
    res = _run(["new", "vessel", "ok", "--length-m", "82", "-o", str(tmp_path), "--json", "--strict"])
    assert res.exit_code == 0 and json.loads(res.stdout)["warnings"] == []


def test_omega_in_deg_s_for_a_76_m_vessel_warns(tmp_path):
    spec = _pid(tmp_path, VESSELS / "supply-vessel.yaml", [0.14, 3.0, 0.09])
    (w,) = read_spec(spec).warnings
    assert w.code is WarningCode.NATURAL_FREQUENCY and w.key == "tuning.Omega_rad_s"
    assert w.value == "[0.14, 3, 0.09] rad/s" and "exceeds 2 rad/s for a vessel of L = 76.2 m" in w.message
    assert "probably Omega in deg/s: [0.00244, 0.0524, 0.00157] rad/s" in w.suggestion
    assert read_spec(_pid(tmp_path, VESSELS / "supply-vessel.yaml", [0.14, 0.09, 0.1])).warnings == ()
    # a model of 1.255 m may have 3 rad/s (normalised 1.1), not 1e8
    assert read_spec(_pid(tmp_path, VESSELS / "cybership2.yaml", [3.0, 0.7, 0.8])).warnings == ()


def test_omega_1e8_warns_before_and_blames_the_input(tmp_path):
    spec = _pid(tmp_path, VESSELS / "cybership2.yaml", [1e8, 1e8, 1e8])
    res = _run(["-q", "synth", str(spec), "-o", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output               # was exit 4 "A_c is not Hurwitz"
    warn, err = res.stderr.index("warning: "), res.stderr.index("error: ")
    assert warn < err and "Omega sqrt(L/g) = 3.58e+07 exceeds 10" in res.stderr
    assert "an implausible input with which the computation failed: the closed-loop matrix A_c is not Hurwitz" \
        in res.stderr and "numerical artefact of the input, not a property of the design" in res.stderr
    res = _run(["synth", str(spec), "-o", str(tmp_path / "out"), "--strict"])
    assert res.exit_code == 2 and "made an error by --strict" in res.stderr and "Hurwitz" not in res.stderr


@pytest.mark.slow
def test_pure_hinf_design_with_huge_gain_warns_and_points_to_max_gain(tmp_path):
    doc = yaml.safe_load((ROOT / "specs" / "controllers" / "sv-lmi-hinf-rmax.yaml").read_text())
    doc["vessel"] = str(VESSELS / "supply-vessel.yaml")
    doc["name"] = "sv-pure-hinf"
    doc["design"] = {"objective": "hinf"}              # no region, no r_max: the Riccati optimum, ||K|| ~ 3e13
    spec = _write(tmp_path / "pure.yaml", doc)
    res = _run(["-q", "synth", str(spec), "-o", str(tmp_path / "out"), "--json"])
    assert res.exit_code == 0, res.output
    (w,) = json.loads(res.stdout)[0]["warnings"]
    assert w["code"] == "impractical-gain" and w["value"].startswith("||K||_2 = ")
    assert float(w["value"].split("= ")[1]) > 1e12
    assert "thrust per m/s of error" in w["message"] and "design.max_gain" in w["suggestion"]
    assert "warning: " in res.stderr
    res = _run(["synth", str(spec), "-o", str(tmp_path / "strict"), "--strict"])
    assert res.exit_code == 2 and "impractical-gain made an error by --strict" in res.stderr
    assert not (tmp_path / "strict").exists()


def test_thresholds_are_documented():
    ref = (ROOT / "docs" / "spec-reference.md").read_text()
    for name in ("YAW_RATE_LIMIT_MIN_DEG_S", "OMEGA_MAX_RAD_S", "OMEGA_NORMALISED_MAX", "BLOCK_COEFFICIENT_RANGE",
                 "GAIN_RATIO_MAX", "THRUST_FRACTION_OF_WEIGHT"):
        assert name in ref, name
