"""``dpdesign allocate`` end to end, and its bad-input handling (exit 2, no output file)."""

import csv
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core.errors import InputError
from dpdesign.files.allocation_csv import DemandFileError, read_demands

VESSEL = str(Path(__file__).resolve().parents[1] / "specs" / "vessels" / "cybership2.yaml")
runner = CliRunner()


def _run(tmp_path, text, *extra):
    inp = tmp_path / "demands.csv"
    inp.write_text(text)
    out = tmp_path / "setpoints.csv"
    res = runner.invoke(app, ["-q", "allocate", "--vessel", VESSEL, "--input", str(inp), "--output", str(out), *extra])
    return res, out


def test_allocate_writes_setpoints(tmp_path):
    res, out = _run(tmp_path, "tau_yaw,t,tau_surge,tau_sway\n0.01,0,0.1,0.05\n-0.05,0.1,0.5,0.2\n0.5,0.2,3,1\n")
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 3
    assert {"omega_port_hz", "omega_bow_hz", "delta_starboard_deg", "saturated", "rudder"} <= set(rows[0])
    for r in rows[:2]:
        for c in ("surge", "sway", "yaw"):
            assert float(r[f"tau_{c}_produced"]) == pytest.approx(float(r[f"tau_{c}"]), rel=1e-9)
    assert [r["saturated"] for r in rows] == ["0", "0", "1"]
    assert max(abs(float(r[k])) for r in rows for k in ("omega_port_hz", "omega_starboard_hz")) <= 20.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["demands.csv", "setpoints.csv"]


@pytest.mark.parametrize("text, where", [
    ("t,tau_surge,tau_sway,tau_yaw\n0,0.1,nan,0\n", "line 2, column 'tau_sway'"),
    ("t,tau_surge,tau_sway,tau_yaw,extra\n0,0,0,0,1\n", "column 'extra'"),
    ("", "empty file"),
    ("t,tau_surge,tau_sway,tau_yaw\n", "at least one data row"),
    ("t,tau_surge,tau_sway\n0,0,0\n", "'tau_yaw' exactly once"),
    ("t,tau_surge,tau_sway,tau_yaw\n0,0,0,0\n0,1,x,0\n", "line 3, column 'tau_sway'"),
    ("t,tau_surge,tau_sway,tau_yaw\n0,0,0,0\n0,1,0,0\n", "strictly increasing"),
    ("t,tau_surge,tau_sway,tau_yaw\n0,0,0\n", "line 2"),
])
def test_bad_input_exit_2_no_output(tmp_path, text, where):
    res, out = _run(tmp_path, text)
    assert res.exit_code == 2, res.output
    assert where in res.output and "demands.csv" in res.output and "expected" in res.output
    assert "Traceback" not in res.output
    assert not out.exists()
    with pytest.raises(DemandFileError) as ei:
        read_demands(tmp_path / "demands.csv")
    assert isinstance(ei.value, InputError)


@pytest.mark.parametrize("opt", [["--layout", "outward"], ["--weighting", "cubic"], ["--gamma-r", "1.5"],
                                 ["--alpha-max-deg", "95"], ["--rudder", "bow"], ["--r-o-mN", "-1"]])
def test_bad_options_exit_2(tmp_path, opt):
    res, out = _run(tmp_path, "t,tau_surge,tau_sway,tau_yaw\n0,0.1,0,0\n", *opt)
    assert res.exit_code == 2, res.output
    assert opt[0] in res.output and not out.exists()


def test_read_demands_values(tmp_path):
    p = tmp_path / "d.csv"
    p.write_text("t,tau_surge,tau_sway,tau_yaw\n0,1,2,3\n0.5,-1,-2,-3\n")
    d = read_demands(p)
    np.testing.assert_array_equal(d.t, [0, 0.5])
    np.testing.assert_array_equal(d.tau_c, [[1, 2, 3], [-1, -2, -3]])
