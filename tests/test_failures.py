"""Failure events of a scenario (dpdesign/sim/failures.py, files/scenario_spec._events): parsing,
the errors for bad events, and the transient metrics against hand-computed values."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.core.errors import SpecError
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.failures import FailureEvent, FailureMode, FailureSchedule, failure_transient

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "data" / "spec-coverage" / "scenario-events.yaml"


def _doc():
    d = yaml.safe_load(CORPUS.read_text())
    d["vessel"] = str(ROOT / "specs" / "vessels" / "supply-vessel-truth.yaml")
    return d


def _write(tmp_path, doc):
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    return f


def test_events_parse_in_time_order_with_defaults():
    s = load_scenario(CORPUS)
    assert [e.target for e in s.events] == ["port-switchboard", "bow-azimuth"]
    grp, az = s.events
    assert grp.mode is FailureMode.ZERO and grp.detected_s == 22.0 and grp.thrusters == ("stern-port", "bow-tunnel-1")
    assert az.mode is FailureMode.STUCK and az.return_radius_m == 1.0 and az.thrusters == ("bow-azimuth",)
    # the default radius: 2 % of the vessel's length 76.2 m
    assert grp.return_radius_m == pytest.approx(0.02 * 76.2)


@pytest.mark.parametrize("mutate, key, found", [
    (lambda d: d["events"][0].update(fail="bwo-azimuth"), "events[0].fail", "bwo-azimuth"),
    (lambda d: d["events"][0].update(time_s=60.0), "events[0].time_s", "60 s"),
    (lambda d: d.update(vessel=str(ROOT / "specs" / "vessels" / "cybership2.yaml")), "events",
     "port (propeller-rudder)"),
    (lambda d: d["events"][1].update(mode="jammed"), "events[1].mode", "jammed"),
    (lambda d: d["events"][0].update(detection_delay_s=-1.0), "events[0].detection_delay_s", "-1"),
    (lambda d: d.update(allocation={"type": "ideal"}), "events", "2 event(s)"),
])
def test_bad_events_name_key_and_found(tmp_path, mutate, key, found):
    d = _doc()
    mutate(d)
    with pytest.raises(SpecError) as e:
        load_scenario(_write(tmp_path, d))
    msg = str(e.value)
    assert key in msg and found in msg, msg


def test_unknown_thruster_gets_a_did_you_mean(tmp_path):
    d = _doc()
    d["events"][0]["fail"] = "bow-azimuht"
    with pytest.raises(SpecError, match="did you mean 'bow-azimuth'"):
        load_scenario(_write(tmp_path, d))


def test_schedule_acts_and_knows_on_the_first_grid_point_at_or_after_the_time():
    ev = (FailureEvent(2.0, "bow", ("bow",), FailureMode.ZERO, 0.12), FailureEvent(0.03, "g", ("a", "b")))
    sch = FailureSchedule(("a", "b", "bow"), ev, 0.05)
    assert sch.acts == (40, 1) and sch.known == (43, 1)      # 2.12 / 0.05 = 42.4 -> 43; 0.03 -> step 1


def test_transient_metrics_by_hand():
    # a drift out to 3 m and back in: d(t) = 3 sin(pi t / 10) on [0, 10] after the event at t = 5,
    # then inside; return radius 1.5 m: back inside at t - 5 = 10 - 10 asin(0.5) / pi = 8.333 s
    t = np.linspace(0.0, 30.0, 30001)
    tau = np.clip(t - 5.0, 0.0, None)
    d = np.where(tau <= 10.0, 3.0 * np.sin(np.pi * tau / 10.0), 0.0)
    psi = np.deg2rad(np.where(tau <= 10.0, 4.0 * np.sin(np.pi * tau / 10.0), 0.0))
    eta_d = np.zeros((t.size, 3))
    ev = FailureEvent(5.0, "port", ("port",), return_radius_m=1.5)
    pw = {"port": np.full(t.size, 9.0), "bow": 100.0 + 50.0 * np.sin(np.pi * tau / 10.0) ** 2}
    tr = failure_transient(ev, t, d * math.cos(0.3), d * math.sin(0.3), psi, eta_d, pw)
    assert tr.max_offset_m == pytest.approx(3.0, rel=1e-6)
    assert tr.max_heading_err_deg == pytest.approx(4.0, rel=1e-6)
    assert tr.return_s == pytest.approx(10.0 - 10.0 * math.asin(0.5) / math.pi, abs=2e-3)
    assert tr.peak_power_kW == pytest.approx({"bow": 150.0})           # the failed one is not listed
    # never back inside: None
    tr2 = failure_transient(FailureEvent(5.0, "port", ("port",), return_radius_m=0.5), t, d + 1.0, 0 * t, psi,
                            eta_d, pw)
    assert tr2.return_s is None
