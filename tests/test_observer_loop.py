"""The observer designed for the loop (dpdesign/control/observer_loop.py, ``loop_design``).

Independent sources: the coefficient match of the free-gain rule with damping (the closed
form of dpdesign/observer/tuning.py), a dense frequency sweep of the observer's and the loop's
state space against the norms and bounds the method computed, the float64 re-check of the
Theorem 4.2 certificate.  The full search of the shipped spec takes about a minute (``dpdesign
synth``); here a reduced search (two parameters, a 2-point grid, a few compass moves) runs the
whole method, and the shipped gain file is checked as a fixed point of its spec: its gains are
the design at its stored chosen parameters, and they meet every target.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.certify.norms import hinf_sweep
from dpdesign.certify.rmax import check_certificate
from dpdesign.control.observer_loop import (
    LoopObserverSpec,
    LoopOutcome,
    PointStatus,
    acceleration_error_gain,
    acceleration_gains,
    design_loop_observer,
    evaluate,
    loop_search,
    measurement_error_column,
    observer_spec_at,
)
from dpdesign.control.outputfeedback import output_feedback_loop
from dpdesign.core.errors import SpecError
from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.observer.linear import observer_matrices_from_system
from dpdesign.observer.synth import design_observer
from dpdesign.observer.tuning import free_gains
from dpdesign.pipeline.inputs import load_observer_gains, observer_matrices_from_spec

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
LOOP_SPEC = SPECS / "observers" / "cs2-imu-loop.yaml"


def _write(tmp_path: Path, doc: dict, name: str = "loop.yaml") -> Path:
    doc = yaml.safe_load(yaml.safe_dump(doc))
    doc["vessel"] = str(SPECS / "vessels" / "cybership2.yaml")
    doc["loop_design"]["controllers"] = [str(SPECS / "controllers" / Path(c).name)
                                         for c in doc["loop_design"]["controllers"]]
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc))
    return p


def _base() -> dict:
    return yaml.safe_load(LOOP_SPEC.read_text())


# ---------------------------------------------------------------------------- free-gain rule
@pytest.mark.parametrize("zeta_b", [0.7, 1.0, 2.0])
def test_free_gains_with_damping_place_the_polynomial(zeta_b):
    """(s + w_c)(s + d)(s + t) + k_v (s + t) + k_b / m == (s + c)(s^2 + 2 zeta_b w_b s + w_b^2)."""
    wc, d, t, m, wb = 4.0, 0.3, 0.05, 25.0, 0.4
    f = free_gains(wc, d, t, m, wb, zeta_b)
    lhs = np.polyadd(np.polymul(np.polymul([1, wc], [1, d]), [1, t]), np.polyadd(f.k_v * np.array([1, t]), [f.k_b / m]))
    rhs = np.polymul([1, f.c], [1, 2 * zeta_b * wb, wb ** 2])
    assert np.allclose(lhs, rhs, rtol=1e-12, atol=1e-12)
    assert f.zeta_b == zeta_b


def test_damping_one_is_the_critical_rule():
    a, b = free_gains(4.0, 0.3, 0.0, 25.0, 0.4), free_gains(4.0, 0.3, 0.0, 25.0, 0.4, 1.0)
    assert (a.k_v, a.k_b, a.c) == (b.k_v, b.k_b, b.c)


# ---------------------------------------------------------------------------- a reduced search
@pytest.fixture(scope="module")
def small(tmp_path_factory):
    doc = _base()
    ld = doc["loop_design"]
    ld["controllers"] = ld["controllers"][:1]
    doc["analysis"] = {"rmax_rtol": 0.05}
    ld["lf_gain_max"] = 1.3
    ld.pop("acceleration_error_gain_max", None)
    # two searched parameters; the others fixed in the spec
    ld["box"] = {"omega_b_rad_s": [0.1, 0.4], "acceleration_weight": [0.5, 0.8]}
    doc["wave_models"]["position"]["omega_c_rad_s"] = 4.0
    doc["wave_models"]["acceleration"].update({"omega_c_rad_s": 0.5, "delta": 2000.0})
    doc["free_gains"] = {"rule": "critical-lf", "zeta_b": 1.0}
    ld["search"] = {"grid_points": 2, "local_iterations": 2, "step_min": 0.25, "tradeoff_points": 1,
                    "tradeoff_rtol": 0.2, "screen_rtol": 0.2}
    path = _write(tmp_path_factory.mktemp("loop"), doc)
    spec = load_observer_spec(path)
    return spec, design_loop_observer(spec)


def test_reduced_search_is_deterministic_and_certified(small):
    spec, res = small
    assert isinstance(spec, LoopObserverSpec)
    assert res.outcome is LoopOutcome.CERTIFIED
    again, _ = loop_search(spec)
    assert [p.params for p in again] == [p.params for p in res.points]
    assert [p.cost for p in again] == [p.cost for p in res.points]
    # the chosen point is the cheapest feasible point explored
    feasible = [p for p in res.points if p.feasible]
    assert res.chosen.cost == min(p.cost for p in feasible)
    # the certificate re-checked in float64 (Theorem 4.2, (4.92)) at the certified rate
    chk = check_certificate(res.design.system.A, res.design.system.S_z, res.rmax.P, res.rmax.rmax_rad_s)
    assert chk.ok and res.rmax.rmax_rad_s >= spec.vessel.yaw_rate_limit_rad_s
    assert len(res.tradeoff) == 1 and all(p.stage == "tradeoff" for p in res.tradeoff)


def test_reduced_search_constraints_by_a_dense_sweep(small):
    """(C2), (C3) and the cost recomputed from the chosen design by frequency sweeps."""
    spec, res = small
    sysm = res.design.system
    w0 = float(spec.observer.position.wave.omega0_rad_s[0])
    w = np.logspace(np.log10(w0) - 5, np.log10(w0 / 5), 3000)
    for i, o in (("y_x", "x_hat"), ("y_y", "y_hat"), ("y_psi", "psi_hat")):
        assert np.max(np.abs(sysm.response(i, o, w))) <= spec.targets.lf_gain_max + 1e-6
        assert abs(sysm.response(i, o, np.array([w0]))[0]) <= spec.targets.notch_depth_max
    obs = observer_matrices_from_system(sysm, spec.name)
    for g in spec.laws:
        ch = output_feedback_loop(g, obs).channel(0, "x")
        swept = hinf_sweep(ch.A, ch.B, ch.C, ch.D, n=2000)[0]
        assert swept == pytest.approx(res.chosen.peaks[g.name], rel=2e-3)
        assert swept <= res.chosen.peaks[g.name] * (1 + 1e-9)


def test_acceleration_error_column_matches_a_perturbed_measurement():
    """(C6): the loop driven by an acceleration-measurement error equals the loop whose observer
    reads the measurement y_udot + e (its B column applied to e), checked at one frequency
    against the observer's own response times the plant-side loop (separation)."""
    spec = load_observer_spec(SPECS / "observers" / "cs2-imu-dp.yaml")
    obs = observer_matrices_from_system(design_observer(spec).system, "dp")
    loop_spec = load_observer_spec(LOOP_SPEC)
    g = loop_spec.laws[0]
    loop = output_feedback_loop(g, obs)
    b = measurement_error_column(loop, obs, "y_udot")
    # the error only drives the observer states z
    nz = obs.A.shape[0]
    assert np.all(b[:6] == 0) and np.all(b[6 + nz:] == 0)
    C = np.zeros((1, loop.n))
    C[0, 0] = 1.0
    gain = acceleration_error_gain(loop, obs)
    swept = max(hinf_sweep(loop.A, b[:, None], C, np.zeros((1, 1)), n=2000)[0],
                hinf_sweep(loop.A, measurement_error_column(loop, obs, "y_vdot")[:, None],
                           np.eye(1, loop.n, 1), np.zeros((1, 1)), n=2000)[0])
    assert gain == pytest.approx(swept, rel=2e-3)


# ---------------------------------------------------------------------------- the shipped design
@pytest.mark.parametrize("name", ["cs2-imu-loop", "cs2-imu-loop-afb", "sv-imu-loop"])
def test_shipped_gain_file_is_a_fixed_point_of_its_spec(name):
    """Each committed loop_design gain file (specs/scenarios/gains) is the design of its spec at
    the chosen point it stores (same spec bytes), and meets every target of the spec."""
    spec = load_observer_spec(SPECS / "observers" / f"{name}.yaml")
    gf = load_observer_gains(SPECS / "scenarios" / "gains" / f"{name}.gains.yaml")  # re-verifies r_max
    assert gf.spec_sha256 == spec.sha256
    assert gf.loop is not None and gf.loop.outcome == LoopOutcome.CERTIFIED.value
    chosen = gf.loop.chosen
    design = design_observer(observer_spec_at(spec.observer, chosen["params"]))
    assert np.allclose(design.system.A, gf.state_space.A, rtol=1e-12, atol=1e-12)
    point, _ = evaluate(spec, chosen["params"])
    # an LMI controller in the loop is re-synthesised here; before the synthesis' second stage
    # (dpdesign/control/lmi/unique.py) its closed loop was not unique at the optimum and moved with the
    # OpenBLAS kernel, and so did the in-loop norms (sv-imu-loop's cost, with sv-lmi-hinf-rmax: 1.58487e-5
    # on an AVX512 machine, 1.57634e-5 with AVX2); the second stage makes sv-lmi-hinf-rmax's gain the same
    # on both kernels, the tolerance stays for LMI designs whose second stage does not apply; the
    # observer-only quantities and the targets (point.status) do not depend on it
    lmi_in_loop = any(yaml.safe_load((SPECS / "observers" / c).read_text()).get("method") == "lmi"
                      for c in spec.controller_specs)
    rel = 2e-2 if lmi_in_loop else 1e-9
    assert point.cost == pytest.approx(chosen["cost"], rel=rel)
    for k in ("acceleration_error_gain", "thrust_noise"):
        if chosen.get(k) is not None:
            assert getattr(point, k) == pytest.approx(chosen[k], rel=rel)
    for k in ("lf_gain", "acceleration_leak"):
        if chosen.get(k) is not None:
            assert getattr(point, k) == pytest.approx(chosen[k], rel=1e-9)
    # the notch depth |y -> y^(j w0)| ~ 1e-5 is a cancellation at the notch: it moves by 0.5 % between
    # OpenBLAS kernels (sv-imu-loop: 1.5849e-5 on an AVX512 machine, 1.5763e-5 with AVX2), far inside
    # its target, which is what the design promises
    assert point.notch_depth == pytest.approx(chosen["notch_depth"], rel=2e-2)
    assert point.notch_depth <= spec.targets.notch_depth_max
    assert point.status is PointStatus.FEASIBLE
    assert gf.rmax.rad_s >= spec.vessel.yaw_rate_limit_rad_s
    feasible = [cost for _, cost, ok in gf.loop.explored if ok]
    assert chosen["cost"] == min(feasible)
    assert gf.loop.sweep, "the trade-off sweep is stored for the report"


# ---------------------------------------------------------------------------- bad input
def test_searched_parameter_also_given_is_refused(tmp_path):
    doc = _base()
    doc["wave_models"]["acceleration"]["weight"] = 0.7
    with pytest.raises(SpecError, match=r"wave_models\.acceleration\.weight.*loop_design\.box chooses it") as exc:
        load_observer_spec(_write(tmp_path, doc))
    assert "loop.yaml" in str(exc.value)


def test_bad_box_is_refused(tmp_path):
    doc = _base()
    doc["loop_design"]["box"]["omega_b_rad_s"] = [0.3, 0.1]
    with pytest.raises(SpecError, match=r"loop_design\.box\.omega_b_rad_s.*min < max"):
        load_observer_spec(_write(tmp_path, doc))


def test_backstepping_controller_is_refused(tmp_path):
    doc = _base()
    doc["loop_design"]["controllers"] = ["cs2-backstepping.yaml"]
    with pytest.raises(SpecError, match=r"loop_design\.controllers\[0\].*backstepping"):
        load_observer_spec(_write(tmp_path, doc))


def test_scenario_cannot_design_a_loop_spec_itself():
    with pytest.raises(SpecError, match=r"loop_design.*observer_gains"):
        observer_matrices_from_spec(LOOP_SPEC)


def test_placeholders_are_replaced_by_the_box_centre():
    spec = load_observer_spec(LOOP_SPEC)
    box = spec.targets.box
    lo, hi = box[next(k for k in box if k.value == "omega_b_rad_s")]
    assert spec.observer.omega_b[0] == pytest.approx(np.sqrt(lo * hi))


def test_acceleration_gains_of_a_position_only_observer_are_an_empty_table():
    """No measured acceleration: no rows, one column per frequency (a loop_design spec with position
    sensors only once failed here with an internal error, numpy's reshape of an empty array)."""
    design = design_observer(load_observer_spec(ROOT / "specs/observers/cs2-position.yaml"))
    assert acceleration_gains(design, np.array([0.5, 1.0, 3.0])).shape == (0, 3)
