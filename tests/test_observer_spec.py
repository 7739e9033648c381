"""Observer spec validation (dpdesign.observer/1): errors name file, key, expected, found."""

from pathlib import Path

import pytest
import yaml

from dpdesign.core.errors import SpecError
from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.observer.assumptions import AssumptionError

SPECS = Path(__file__).resolve().parents[1] / "specs"
BASE = yaml.safe_load((SPECS / "observers" / "cs2-imu.yaml").read_text())


def _write(tmp_path, doc):
    p = tmp_path / "obs" / "spec.yaml"
    p.parent.mkdir(exist_ok=True)
    doc = dict(doc)
    doc["vessel"] = str(SPECS / "vessels" / "cybership2.yaml")
    p.write_text(yaml.safe_dump(doc))
    return p


def test_shipped_spec_values():
    s = load_observer_spec(SPECS / "observers" / "cs2-imu.yaml")
    assert s.sea_state.omega0_rad_s == pytest.approx(8.37758, rel=1e-5)   # 2 pi / 0.75
    assert s.sensors.acceleration == (0, 1) and s.sensors.velocity == ()
    assert list(s.Tb_inv) == [0.0, 0.0, 0.0]
    assert s.acceleration.weight.tolist() == [0.5, 0.5]


def test_unknown_key_did_you_mean(tmp_path):
    doc = dict(BASE)
    doc["sensor"] = doc.pop("sensors")
    with pytest.raises(SpecError, match=r"did you mean 'sensors'") as exc:
        load_observer_spec(_write(tmp_path, doc))
    assert "spec.yaml" in str(exc.value)


def test_bad_order_names_key(tmp_path):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    doc["wave_models"]["position"]["order"] = 3
    with pytest.raises(SpecError, match=r"wave_models\.position\.order.*expected 2 or 4"):
        load_observer_spec(_write(tmp_path, doc))


def test_missing_acceleration_wave_model(tmp_path):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    del doc["wave_models"]["acceleration"]
    with pytest.raises(SpecError, match=r"wave_models\.acceleration"):
        load_observer_spec(_write(tmp_path, doc))


def test_a2b_north_east_wave_frequency(tmp_path):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    doc["wave_models"]["position"]["omega0_rad_s"] = [8.38, 9.0, 8.38]
    with pytest.raises(AssumptionError, match="A2b"):
        load_observer_spec(_write(tmp_path, doc))


def test_a3b_north_east_notch(tmp_path):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    doc["wave_models"]["position"]["delta"] = [1000.0, 900.0, 1000.0]
    with pytest.raises(AssumptionError, match="A3b"):
        load_observer_spec(_write(tmp_path, doc))


def test_missing_vessel_file(tmp_path):
    p = tmp_path / "spec.yaml"
    doc = dict(BASE)
    doc["vessel"] = "../nowhere.yaml"
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(SpecError, match=r"at 'vessel'.*does not exist"):
        load_observer_spec(p)


def test_weight_out_of_range(tmp_path):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    doc["wave_models"]["acceleration"]["weight"] = 1.5
    with pytest.raises(SpecError, match=r"weight.*<= 1"):
        load_observer_spec(_write(tmp_path, doc))
