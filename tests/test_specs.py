"""Spec validation: every kind of bad input exits 2 with a clear message and writes nothing."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.control.pole_placement import design_pole_placement
from dpdesign.core.errors import SpecError
from dpdesign.files.specs import read_spec
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]
VESSEL = ROOT / "specs" / "vessels" / "cybership2.yaml"
CTRL = ROOT / "specs" / "controllers" / "cs2-afb-low.yaml"
runner = CliRunner()


def write_pair(tmp_path, vessel_edit=None, ctrl_edit=None, vessel_text=None, ctrl_text=None):
    v = yaml.safe_load(VESSEL.read_text())
    c = yaml.safe_load(CTRL.read_text())
    if vessel_edit:
        vessel_edit(v)
    if ctrl_edit:
        ctrl_edit(c)
    (tmp_path / "vessels").mkdir(exist_ok=True)
    (tmp_path / "controllers").mkdir(exist_ok=True)
    vp = tmp_path / "vessels" / "cybership2.yaml"
    cp = tmp_path / "controllers" / "design.yaml"
    vp.write_text(vessel_text if vessel_text is not None else yaml.safe_dump(v))
    cp.write_text(ctrl_text if ctrl_text is not None else yaml.safe_dump(c))
    return vp, cp


def synth_fails(tmp_path, cp, *fragments):
    out = tmp_path / "out"
    res = runner.invoke(app, ["synth", str(cp), "-o", str(out)])
    assert res.exit_code == 2, res.output
    msg = res.output
    assert "Traceback" not in msg
    for f in fragments:
        assert f in msg, msg
    assert not out.exists() or not any(out.iterdir())
    return msg


def setkey(d, path, value):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d[k]
    d[keys[-1]] = value


def delkey(d, path):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d[k]
    del d[keys[-1]]


BAD_VESSELS = [
    ("non-symmetric M", lambda v: setkey(v, "M", [[25.8, 1.0, 0], [0, 33.8, 0], [0, 0, 2.76]]),
     ["at 'M'", "symmetric", "[0][1]"]),
    ("indefinite M", lambda v: setkey(v, "M", [[25.8, 0, 0], [0, -33.8, 0], [0, 0, 2.76]]),
     ["at 'M'", "positive definite", "smallest eigenvalue"]),
    ("wrong shape M", lambda v: setkey(v, "M", [[25.8, 0], [0, 33.8]]),
     ["at 'M'", "3 x 3", "2 rows instead of 3"]),
    ("flat list M", lambda v: setkey(v, "M", [25.8, 33.8, 2.76]),
     ["at 'M'", "flat list of length 3"]),
    ("NaN in D", lambda v: setkey(v, "D", [[2.0, 0, 0], [0, float("nan"), 0.1], [0, 0.1, 0.5]]),
     ["at 'D[1][1]'", "finite"]),
    ("missing M", lambda v: delkey(v, "M"), ["at 'M'", "required"]),
    ("unknown key", lambda v: setkey(v, "yaw_rate_limt_deg_s", 5.0),
     ["yaw_rate_limt_deg_s", "did you mean 'yaw_rate_limit_deg_s'"]),
    ("thruster key typo", lambda v: setkey(v["thrusters"][0], "k_Tpp", 1.0),
     ["thrusters[0].k_Tpp", "did you mean"]),
    ("string for number", lambda v: setkey(v, "yaw_rate_limit_deg_s", "fast"),
     ["yaw_rate_limit_deg_s", "expected a number in deg/s", "string 'fast'"]),
    ("negative limit", lambda v: setkey(v, "yaw_rate_limit_deg_s", -1.0),
     ["yaw_rate_limit_deg_s", "positive"]),
    ("wrong schema", lambda v: setkey(v, "schema", "dpdesign.vessel/9"),
     ["at 'schema'", "dpdesign.vessel/1"]),
]


@pytest.mark.parametrize("label,edit,fragments", BAD_VESSELS, ids=[b[0] for b in BAD_VESSELS])
def test_bad_vessel_specs(tmp_path, label, edit, fragments):
    vp, cp = write_pair(tmp_path, vessel_edit=edit)
    msg = synth_fails(tmp_path, cp, *fragments)
    assert "cybership2.yaml" in msg  # names the file


BAD_CONTROLLERS = [
    ("missing tuning", lambda c: delkey(c, "tuning"), ["at 'tuning'", "required"]),
    ("unknown key", lambda c: setkey(c, "tunning", {}), ["tunning", "did you mean 'tuning'"]),
    ("Omega wrong length", lambda c: setkey(c, "tuning.Omega_rad_s", [1.2, 0.7]),
     ["tuning.Omega_rad_s", "3 numbers", "2 numbers"]),
    ("negative damping", lambda c: setkey(c, "tuning.Lambda", [1, -1, 1]), ["tuning.Lambda", "positive"]),
    ("both Ki and Ki_bar", lambda c: setkey(c, "tuning.Ki_bar", [0.001] * 3), ["exactly one", "Ki_bar"]),
    ("unknown method", lambda c: setkey(c, "method", "pole-placment"),
     ["at 'method'", "did you mean 'pole-placement'"]),
    ("unknown DOF", lambda c: setkey(c, "acceleration_feedback.measured", ["surge", "heave"]),
     ["acceleration_feedback.measured[1]", "heave"]),
    ("T_f zero", lambda c: setkey(c, "acceleration_feedback.filter.T_f_s", 0.0),
     ["filter.T_f_s", "positive"]),
    ("missing vessel file", lambda c: setkey(c, "vessel", "../vessels/nope.yaml"),
     ["at 'vessel'", "does not exist"]),
    ("inf in Ki", lambda c: setkey(c, "tuning.Ki", [0.02, float("inf"), 0.02]), ["tuning.Ki[1]", "finite"]),
]


@pytest.mark.parametrize("label,edit,fragments", BAD_CONTROLLERS, ids=[b[0] for b in BAD_CONTROLLERS])
def test_bad_controller_specs(tmp_path, label, edit, fragments):
    vp, cp = write_pair(tmp_path, ctrl_edit=edit)
    msg = synth_fails(tmp_path, cp, *fragments)
    assert "design.yaml" in msg


@pytest.mark.parametrize("text,fragment", [
    ("", "empty file"),
    ("   \n# only a comment\n", "empty"),
    ("schema: [unclosed\n", "syntax error at line"),
    ("- just\n- a list\n", "a YAML mapping"),
    ("\x00\x01binary", "expected valid YAML; found a syntax error"),
])
def test_non_yaml_and_empty_files(tmp_path, text, fragment):
    vp, cp = write_pair(tmp_path, ctrl_text=text)
    synth_fails(tmp_path, cp, fragment, "design.yaml")


def test_no_partial_output_when_one_of_several_specs_is_bad(tmp_path):
    vp, good = write_pair(tmp_path)
    bad = tmp_path / "controllers" / "bad.yaml"
    bad.write_text("schema: dpdesign.controller/1\n")
    out = tmp_path / "out"
    res = runner.invoke(app, ["synth", str(good), str(bad), "-o", str(out)])
    assert res.exit_code == 2
    assert not out.exists() or not any(out.iterdir())


def test_a_file_read_in_two_roles_is_refused_in_each(tmp_path):
    """One command reads each file once, but a vessel spec given as a design spec is refused by
    the controller reader (exit 2 naming its first foreign key), and a controller spec named as
    a vessel by the vessel reader (naming the vessel's keys), whichever role read it first."""
    vp, cp = write_pair(tmp_path)
    res = runner.invoke(app, ["synth", str(cp), str(vp), "-o", str(tmp_path / "o")])
    assert res.exit_code == 2 and "unknown key" in res.output and str(vp) in res.output
    other = tmp_path / "controllers" / "other.yaml"
    c = yaml.safe_load(cp.read_text())
    c.update(name="other", vessel="design.yaml")
    other.write_text(yaml.safe_dump(c))
    res = runner.invoke(app, ["synth", str(cp), str(other), "-o", str(tmp_path / "o")])
    assert res.exit_code == 2 and "internal error" not in res.output
    assert "yaw_rate_limit_deg_s" in res.output and "unknown key 'acceleration_feedback'" in res.output


def test_traceback_flag_shows_it(tmp_path):
    vp, cp = write_pair(tmp_path, vessel_edit=lambda v: delkey(v, "M"))
    res = runner.invoke(app, ["--traceback", "synth", str(cp), "-o", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "Traceback" in res.output


def test_shipped_vessel_matches_table_e1():
    v = load_vessel(VESSEL)
    m, Iz = 23.8, 1.76
    assert np.allclose(np.diag(v.M), [m + 2.0, m + 10.0, Iz + 1.0])
    assert np.allclose(v.D, [[2, 0, 0], [0, 7, 0.1], [0, 0.1, 0.5]])
    port, stbd, bow = v.thrusters
    assert port.k_Tp == 3.74e-3 and bow.k_Tn == 1.88e-4
    assert np.allclose(port.position_m, [-0.54, -0.075]) and np.allclose(bow.position_m, [1.14, 0.0])
    # (E.5): T = k w^2 for w >= 0 and k_n |w| w below
    assert port.thrust(10.0) == pytest.approx(3.74e-3 * 100)
    assert port.thrust(-10.0) == pytest.approx(-5.05e-3 * 100)


def test_pole_placement_gains_follow_eq_5_59_to_5_61():
    d = design_pole_placement(read_spec(CTRL))
    M, D = d.vessel.M, d.vessel.D
    Om, Lam = np.diag([1.2, 0.7, 0.8]), np.eye(3)
    Ma = M + np.diag([0.78 * M[0, 0], 0.0, 0.0])
    assert np.allclose(d.Kp, Ma @ Om @ Om)
    assert np.allclose(d.Kd, 2 * Ma @ Lam @ Om - D)
    assert np.allclose(d.Ki, 0.02 * np.eye(3))
    assert np.allclose(d.Ka, [[0.78 * 25.8, 0], [0, 0], [0, 0]])


def test_api_raises_spec_error_with_key_path(tmp_path):
    vp, cp = write_pair(tmp_path, ctrl_edit=lambda c: setkey(c, "tuning.Omega_rad_s", "fast"))
    with pytest.raises(SpecError) as ei:
        design_pole_placement(read_spec(cp))
    assert ei.value.key == "tuning.Omega_rad_s"
    assert ei.value.exit_code == 2
