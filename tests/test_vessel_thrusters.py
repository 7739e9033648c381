"""Thrust-level thrusters, redundancy groups and environment tables in vessel specs
(dpdesign/files/vessel_spec.py): what they parse into, and every kind of bad input refused with
file, key path, expected and found (exit code 2 through the CLI, nothing written)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core.errors import SpecError
from dpdesign.files.vessel_spec import allowed_from_forbidden, load_vessel

ROOT = Path(__file__).resolve().parents[1]
TRUTH = ROOT / "specs" / "vessels" / "supply-vessel-truth.yaml"
DESIGN = ROOT / "specs" / "vessels" / "supply-vessel.yaml"
BASE = yaml.safe_load(TRUTH.read_text())


def test_supply_vessel_truth_parses_into_the_dataclasses():
    v = load_vessel(TRUTH)
    d = load_vessel(DESIGN)
    assert np.array_equal(v.M, d.M) and np.array_equal(v.D, d.D)   # designs for supply-vessel.yaml apply
    t = {x.name: x for x in v.thrusters}
    assert [x.type for x in v.thrusters] == ["azimuth", "azimuth", "tunnel", "tunnel", "azimuth"]
    assert all(x.thrust_level for x in v.thrusters)
    # Fossen's supply.py: bow tunnels at x = 30 and 22 m, 3.2 * 250^2 = 200 kN
    assert np.allclose(t["bow-tunnel-1"].position_m, [30.0, 0.0]) and t["bow-tunnel-1"].max_thrust_N == 3.2 * 250 ** 2
    assert t["bow-tunnel-2"].direction_deg == 90.0 and t["bow-tunnel-2"].reverse_cap_N == 200e3
    # forbidden [255, 285] -> allowed (285, 615): the pod reaches every angle but those
    assert t["stern-port"].allowed_sectors_deg == ((285.0, 615.0),) and not t["stern-port"].fully_rotatable
    assert t["stern-port"].angle_factor(270.0) == pytest.approx(0.95 * 0.6)
    assert t["bow-azimuth"].retractable and t["bow-azimuth"].fully_rotatable
    assert t["bow-tunnel-1"].speed_efficiency(2.0) == 0.5
    # P = P_rated (T / T_rated)^1.5: half the rated thrust needs 2^-1.5 of the rated power
    assert t["stern-port"].power_kW(131.5e3) == pytest.approx(2000.0 / 2 ** 1.5)
    assert [g.thrusters for g in v.redundancy_groups] == [("stern-port", "bow-tunnel-1"),
                                                          ("stern-starboard", "bow-tunnel-2", "bow-azimuth")]
    # the truth model differs from the design model: +3 % surge mass, 0.9 D(0)
    assert v.truth_model.M[0, 0] == pytest.approx(1.03 * d.M[0, 0])
    assert v.truth_model.D_L[2, 2] == pytest.approx(0.9 * d.D[2, 2])
    # Blendermann (1994) OSV: head wind C_X = -CD_l,AF(0) = -0.55
    env = v.environment
    assert env.wind.coefficients(0.0)[0] == pytest.approx(-0.55)
    assert env.wave_drift(0.0, 4.0)[0] == -85500.0


def test_forbidden_sectors_become_their_complement():
    assert allowed_from_forbidden([(255.0, 285.0)]) == ((285.0, 615.0),)
    assert allowed_from_forbidden([(80.0, 100.0), (260.0, 280.0)]) == ((100.0, 260.0), (280.0, 440.0))
    assert allowed_from_forbidden([(-10.0, 10.0)]) == ((10.0, 350.0),)
    assert allowed_from_forbidden([(0.0, 360.0)]) == ()


def _thr(doc, name):
    return next(t for t in doc["thrusters"] if t["name"] == name)


def _set(name, **kw):
    def edit(doc):
        _thr(doc, name).update(kw)
    return edit


def _drop(name, key):
    def edit(doc):
        del _thr(doc, name)[key]
    return edit


def _env(section, **kw):
    def edit(doc):
        doc["environment"][section].update(kw)
    return edit


BAD = [
    ("outside the hull box", _set("bow-tunnel-1", position_m=[80.0, 0.0]),
     ["thrusters[2].position_m", "plausible box", "|x| <= 1 L = 76.2 m", "|y| <= 0.3 L = 22.86 m", "[80, 0] m"]),
    ("beyond the side", _set("stern-port", position_m=[-33.0, -25.0]),
     ["thrusters[0].position_m", "plausible box", "[-33, -25] m"]),
    ("empty allowed sector", lambda d: (_thr(d, "bow-azimuth").update(allowed_sectors_deg=[[90.0, 90.0]])),
     ["thrusters[4].allowed_sectors_deg[0]", "from < to", "empty sector [90, 90] deg"]),
    ("sectors overlapping", _set("bow-azimuth", allowed_sectors_deg=[[0.0, 100.0], [90.0, 180.0]]),
     ["allowed_sectors_deg", "do not overlap"]),
    ("all forbidden", _set("stern-port", forbidden_sectors_deg=[[0.0, 360.0]]),
     ["thrusters[0].forbidden_sectors_deg", "leave some angle allowed"]),
    ("allowed and forbidden", _set("stern-port", allowed_sectors_deg=[[0.0, 200.0]]),
     ["thrusters[0].forbidden_sectors_deg", "at most one of allowed_sectors_deg and forbidden_sectors_deg"]),
    ("group names an unknown thruster", lambda d: d["redundancy_groups"][0]["thrusters"].append("bow-tunel-3"),
     ["redundancy_groups[0].thrusters[2]", "a thruster of this vessel", "'bow-tunel-3'", "did you mean"]),
    ("thruster in two groups", lambda d: d["redundancy_groups"][1]["thrusters"].append("stern-port"),
     ["redundancy_groups[1].thrusters[3]", "at most one redundancy group", "already in group 'port-switchboard'"]),
    ("angle table not increasing",
     _set("stern-port", angle_loss={"angles_deg": [0, 200, 100], "efficiency": [1, 1, 1]}),
     ["thrusters[0].angle_loss.angles_deg", "[0, 360)", "strictly increasing", "200 deg followed by 100 deg"]),
    ("angle table beyond 360", _set("stern-port", angle_loss={"angles_deg": [0, 180, 360], "efficiency": [1, 1, 1]}),
     ["thrusters[0].angle_loss.angles_deg[2]", "[0, 360)", "found 360 deg"]),
    ("angle table negative", _set("stern-port", angle_loss={"angles_deg": [-10, 180], "efficiency": [1, 1]}),
     ["thrusters[0].angle_loss.angles_deg[0]", "found -10 deg"]),
    ("angle table efficiency above 1", _set("stern-port", angle_loss={"angles_deg": [0, 180], "efficiency": [1, 1.2]}),
     ["thrusters[0].angle_loss.efficiency[1]", "in [0, 1]", "1.2"]),
    ("efficiency above 1", _set("bow-azimuth", efficiency=1.05),
     ["thrusters[4].efficiency", "<= 1.0", "1.05"]),
    ("efficiency negative", _set("bow-azimuth", efficiency=-0.1),
     ["thrusters[4].efficiency", ">= 0.0", "-0.1"]),
    ("speed table efficiency negative",
     _set("bow-tunnel-1", speed_loss={"speeds_m_s": [0, 1], "efficiency": [1, -0.5]}),
     ["thrusters[2].speed_loss.efficiency[1]", "in [0, 1]"]),
    ("speed table not increasing", _set("bow-tunnel-1", speed_loss={"speeds_m_s": [0, 1, 1], "efficiency": [1, 1, 1]}),
     ["thrusters[2].speed_loss.speeds_m_s", "strictly increasing", "m/s"]),
    ("shaft-speed key on an azimuth", _set("bow-azimuth", k_Tp=1.0),
     ["thrusters[4].k_Tp", "the keys of an azimuth", "Appendix E shaft-speed model"]),
    ("rudder key on a thrust tunnel", _set("bow-tunnel-1", k_Lw=0.02),
     ["thrusters[2].k_Lw", "the keys of a tunnel in thrust", "Appendix E"]),
    ("tunnel in both models", _set("bow-tunnel-1", k_Tp=3.2, k_Tn=3.2),
     ["thrusters[2]", "either by its shaft-speed coefficients", "or in thrust", "not both"]),
    ("azimuth without max thrust", _drop("bow-azimuth", "max_thrust_N"),
     ["thrusters[4].max_thrust_N", "required"]),
    ("thrust tunnel without reverse", _drop("bow-tunnel-1", "max_thrust_reverse_N"),
     ["thrusters[2].max_thrust_reverse_N", "required"]),
    ("reverse thrust on a fully rotatable azimuth", _set("bow-azimuth", max_thrust_reverse_N=5.0e4),
     ["thrusters[4].max_thrust_reverse_N", "no reverse thrust for a fully rotatable azimuth", "50000 N"]),
    ("tunnel key on an azimuth", _set("bow-azimuth", speed_loss={"speeds_m_s": [0, 1], "efficiency": [1, 1]}),
     ["thrusters[4].speed_loss", "the keys of an azimuth"]),
    ("rated thrust without rated power", _drop("bow-azimuth", "rated_power_kW"),
     ["thrusters[4].rated_power_kW", "together", "only one of them"]),
    ("time constant and rate", _set("bow-azimuth", thrust_time_constant_s=1.0),
     ["thrusters[4].thrust_rate_N_s", "at most one of thrust_time_constant_s"]),
    ("unit-less power", _set("bow-azimuth", max_power_kW="lots"),
     ["thrusters[4].max_power_kW", "a number in kW", "'lots'"]),
    ("unknown thruster key", _set("bow-azimuth", azimuth_rate_deg=9.0),
     ["thrusters[4].azimuth_rate_deg", "did you mean 'azimuth_rate_deg_s'"]),
    ("wind table not covering 0-360", _env("wind", angles_deg=[0, 90, 180, 270, 360] + list(range(375, 660, 15))),
     ["environment.wind.angles_deg[4]", "[0, 360)", "found 360 deg"]),
    ("wind coefficients of the wrong length", _env("wind", C_X=[0.0, 1.0]),
     ["environment.wind.C_X", "a list of 24 numbers", "2 numbers"]),
    ("drift matrix of the wrong shape", _env("wave_drift", periods_s=[4, 6]),
     ["environment.wave_drift.surge_N_per_m2", "12 x 2 matrix", "N/m^2", "8 columns instead of 2"]),
    ("drift periods not increasing", _env("wave_drift", periods_s=[4, 6, 8, 10, 12, 14, 20, 16]),
     ["environment.wave_drift.periods_s", "strictly increasing"]),
    ("negative wind area", _env("wind", frontal_area_m2=-1.0),
     ["environment.wind.frontal_area_m2", "positive number m^2"]),
]


def _write(tmp_path, edit) -> Path:
    doc = copy.deepcopy(BASE)
    edit(doc)
    p = tmp_path / "supply-vessel-truth.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


@pytest.mark.parametrize("label,edit,fragments", BAD, ids=[b[0] for b in BAD])
def test_bad_thruster_and_environment_input(tmp_path, label, edit, fragments):
    p = _write(tmp_path, edit)
    with pytest.raises(SpecError) as exc:
        load_vessel(p)
    msg = str(exc.value)
    assert msg.startswith(str(p)), msg                # names the file
    for f in fragments:
        assert f in msg, msg


def test_a_box_without_length_is_not_checked(tmp_path):
    def edit(doc):
        del doc["length_m"]
        del doc["environment"]          # its tables take the length from the vessel
        _thr(doc, "bow-tunnel-1")["position_m"] = [500.0, 0.0]
    assert load_vessel(_write(tmp_path, edit)).thrusters[2].position_m[0] == 500.0


def test_environment_length_is_required_without_the_vessels(tmp_path):
    def edit(doc):
        del doc["length_m"]
        del doc["environment"]["wind"]["length_m"]
    with pytest.raises(SpecError, match=r"environment\.wind\.length_m.*reference length"):
        load_vessel(_write(tmp_path, edit))


def test_bad_thruster_exits_2_through_the_cli_and_writes_nothing(tmp_path):
    """A controller spec naming a vessel with a thruster outside the hull box: synth exits 2
    naming the vessel file and key, and writes no gain file."""
    vp = _write(tmp_path, _set("bow-tunnel-1", position_m=[300.0, 0.0]))
    ctrl = yaml.safe_load((ROOT / "specs" / "controllers" / "sv-lmi-hinf-rmax.yaml").read_text())
    ctrl["vessel"] = vp.name
    cp = tmp_path / "ctrl.yaml"
    cp.write_text(yaml.safe_dump(ctrl))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["synth", str(cp), "-o", str(out)])
    assert res.exit_code == 2, res.output
    assert "supply-vessel-truth.yaml" in res.output and "thrusters[2].position_m" in res.output
    assert "plausible box" in res.output and "Traceback" not in res.output
    assert not out.exists() or not any(out.iterdir())


def test_bad_template_style_vessel_via_new_is_not_written(tmp_path):
    """`dpdesign new vessel` validates before writing: an impossible length is refused (exit 2)."""
    res = CliRunner().invoke(app, ["new", "vessel", "x", "--length-m", "-5", "-o", str(tmp_path)])
    assert res.exit_code == 2 and not list(tmp_path.iterdir())


@pytest.mark.parametrize("length_m", [1.255, 76.2, 150.0])
def test_template_thruster_block_validates_uncommented(tmp_path, length_m):
    """`dpdesign new vessel` writes a commented block with one thruster of each type; with the
    comment marks removed it validates, and at L = 76.2 m, m = 6.0e6 kg it is the thrusters of
    supply-vessel-truth.yaml (lambda = mu = 1)."""
    from dpdesign.files.templates import vessel_template

    text = vessel_template("t", length_m, 6.0e6 if length_m == 76.2 else None)
    lines = text.splitlines()
    start = lines.index("# thrusters:")
    body = [ln[2:] for ln in lines[start:] if ln.startswith("# ")]
    p = tmp_path / "t.yaml"
    p.write_text("\n".join(lines[:start] + body) + "\n")
    v = load_vessel(p)
    assert sorted({t.type for t in v.thrusters}) == ["azimuth", "propeller", "tunnel"]
    assert len(v.redundancy_groups) == 2
    if length_m == 76.2:
        t = {x.name: x for x in v.thrusters}
        assert t["stern-port"].max_thrust_N == 263e3 and t["bow-tunnel"].max_thrust_N == 200e3
        assert np.allclose(t["stern-port"].position_m, [-33.0, -5.5])
        assert t["stern-port"].allowed_sectors_deg == ((285.0, 615.0),)
