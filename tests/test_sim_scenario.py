"""Scenario validation and the ``dpdesign simulate`` command's refusals (exit 2)."""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core.errors import GainFileError, SpecError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.loop import check_gains_match

ROOT = Path(__file__).resolve().parents[1]
SWAY = ROOT / "specs/scenarios/cs2-sway-step.yaml"
HEAD = ROOT / "specs/scenarios/cs2-head-seas.yaml"
PD = ROOT / "specs/scenarios/gains/cs2-sway-step-pd.gains.yaml"


def _write(tmp_path, doc, name="s.yaml"):
    doc = dict(doc)
    doc["vessel"] = str(ROOT / "specs/vessels/cybership2-truth.yaml")
    f = tmp_path / name
    f.write_text(yaml.safe_dump(doc))
    return f


def _base():
    return yaml.safe_load(SWAY.read_text())


def test_shipped_scenarios_load_with_thesis_values():
    h = load_scenario(HEAD)
    assert (h.waves.sea.Hs_m, h.waves.sea.Tp_s, h.waves.sea.gamma, h.duration_s, h.duration_s - h.analysis_start_s) == \
        (0.02, 0.75, 3.3, 1800.0, 1200.0)   # thesis 6.3.1
    s = load_scenario(SWAY)
    assert s.allocation.alpha_max_deg == (0.0, 10.0, 20.0, 32.0) and s.allocation.r_o_mN == 1.5   # (7.55)-(7.56)
    assert s.reference.setpoints[-1].eta[1] == 0.30
    gf = load_gain_file(PD)   # (7.53)-(7.54)
    assert gf.Kp.diagonal().tolist() == [0.5, 0.8, 0.5] and gf.Kd.diagonal().tolist() == [8, 6, 1]
    assert not gf.Ki.any()


@pytest.mark.parametrize("mutate, key, found", [
    (lambda d: d.update(schema="dpdesign.scenario/9"), "schema", "'dpdesign.scenario/9'"),
    (lambda d: d.update(durration_s=3.0), "durration_s", "did you mean 'duration_s'"),
    (lambda d: d["timing"].update(control_rate_hz=7.0), "timing.control_rate_hz", "7 Hz"),
    (lambda d: d["allocation"].update(alpha_max_deg=[0, 95]), "allocation.alpha_max_deg", "95"),
    (lambda d: d.update(drift={"coefficient_N_per_m2": [-1, 0, 0]}), "drift", None),
    (lambda d: d.update(estimator={"type": "kalman"}), "estimator.type", "'kalman'"),
    (lambda d: d.update(estimator={"type": "perfect", "thrust_input": "produced"}), "estimator.thrust_input",
     "type 'perfect'"),
    (lambda d: d["sensors"]["position"].update(noise_std=[0.1, 0.1]), "sensors.position.noise_std", "2 numbers"),
])
def test_bad_scenarios_are_refused_with_key_and_found(tmp_path, mutate, key, found):
    d = _base()
    mutate(d)
    with pytest.raises(SpecError) as e:
        load_scenario(_write(tmp_path, d))
    assert e.value.key == key
    if found:
        assert found in e.value.found


def test_missing_vessel_file_is_refused(tmp_path):
    d = _base()
    f = tmp_path / "s.yaml"
    d["vessel"] = "nowhere.yaml"
    f.write_text(yaml.safe_dump(d))
    with pytest.raises(SpecError) as e:
        load_scenario(f)
    assert e.value.key == "vessel" and "nowhere.yaml" in e.value.found


def test_gain_file_of_another_vessel_is_refused(tmp_path):
    doc = yaml.safe_load(PD.read_text())
    doc["vessel"]["M"][1][1] = 40.0
    f = tmp_path / "other.gains.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(GainFileError) as e:
        check_gains_match(load_scenario(SWAY), load_gain_file(f))
    assert e.value.key == "vessel.M" and "40.0" in e.value.found and "33.8" in e.value.expected


def test_cli_refuses_bad_inputs_with_exit_2(tmp_path):
    runner = CliRunner()
    doc = yaml.safe_load(PD.read_text())
    doc["vessel"]["D"][0][0] = 9.0
    bad = tmp_path / "bad.gains.yaml"
    bad.write_text(yaml.safe_dump(doc))
    r = runner.invoke(app, ["simulate", str(SWAY), "--design", str(bad), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2 and "vessel.D" in r.output
    notgain = tmp_path / "x.gains.yaml"
    notgain.write_text("a: 1\n")
    r = runner.invoke(app, ["simulate", str(SWAY), "--design", str(notgain), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2 and "schema" in r.output
    d = _base()
    d["waves"] = {"Hs_m": -1.0, "Tp_s": 0.75}
    r = runner.invoke(app, ["simulate", str(_write(tmp_path, d)), "--design", str(PD), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2 and "waves.Hs_m" in r.output
    r = runner.invoke(app, ["simulate", str(SWAY), "--design", str(PD), "--seeds", "0", "-o", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert not (tmp_path / "o").exists()   # nothing written on refusal


def test_an_invalid_observer_spec_is_refused_before_any_worker_starts(tmp_path):
    """The scenario's observer is designed when the scenario is read, so an observer spec that
    fails validation ends ``simulate --workers 2`` with exit 2 naming its key, and nothing is
    written (before the layered restructure the error was raised inside a worker process and
    the parent waited for ever)."""
    obs = yaml.safe_load((ROOT / "specs/observers/cs2-imu-dp.yaml").read_text())
    obs["wave_models"]["position"]["order"] = 3
    obs["vessel"] = str(ROOT / "specs/vessels/cybership2.yaml")
    (tmp_path / "bad_obs.yaml").write_text(yaml.safe_dump(obs))
    scn = yaml.safe_load(HEAD.read_text())
    scn.update(vessel=str(ROOT / "specs/vessels/cybership2-truth.yaml"), duration_s=20.0, analysis_start_s=0.0)
    scn["estimator"].pop("observer_gains", None)   # the shipped head-seas scenario names a gain file
    scn["estimator"]["observer_spec"] = "bad_obs.yaml"
    (tmp_path / "scn.yaml").write_text(yaml.safe_dump(scn))
    golden = ROOT / "tests/golden"
    res = CliRunner().invoke(app, ["simulate", str(tmp_path / "scn.yaml"),
                                   "--design", str(golden / "cs2-pid.gains.yaml"),
                                   "--design", str(golden / "cs2-afb-low.gains.yaml"),
                                   "--workers", "2", "-o", str(tmp_path / "out")])
    assert res.exit_code == 2 and "wave_models.position.order" in res.output
    assert not (tmp_path / "out").exists()


def test_the_scenario_reader_parses_the_observer_spec_and_the_pipeline_designs_it(tmp_path):
    """Parsing parses: files' load_scenario keeps the estimator's observer spec parsed, not designed;
    pipeline.inputs.read_scenario designs it, the same state space as designing that spec alone
    (observer_matrices_from_spec), and simulating an undesigned one is refused by name."""
    import numpy as np

    from dpdesign.pipeline.inputs import observer_matrices_from_spec, read_scenario
    from dpdesign.sim.kernel import make_estimator

    obs = yaml.safe_load((ROOT / "specs/observers/cs2-imu-dp.yaml").read_text())
    obs["vessel"] = str(ROOT / "specs/vessels/cybership2.yaml")
    (tmp_path / "obs.yaml").write_text(yaml.safe_dump(obs))
    scn = yaml.safe_load(HEAD.read_text())
    scn.update(vessel=str(ROOT / "specs/vessels/cybership2-truth.yaml"))
    scn["estimator"].pop("observer_gains", None)
    scn["estimator"]["observer_spec"] = "obs.yaml"
    (tmp_path / "scn.yaml").write_text(yaml.safe_dump(scn))
    parsed = load_scenario(tmp_path / "scn.yaml")
    assert parsed.estimator.observer is None and parsed.estimator.observer_design.name == "cs2-imu-dp"
    with pytest.raises(ValueError, match="not designed"):
        make_estimator(parsed)
    designed = read_scenario(tmp_path / "scn.yaml").estimator
    ref = observer_matrices_from_spec(tmp_path / "obs.yaml")
    assert designed.observer_design is None and np.array_equal(designed.observer.A, ref.A)
    assert np.array_equal(designed.observer.B, ref.B) and np.array_equal(designed.observer.C, ref.C)
