"""The one simulator kernel (dpdesign/sim/kernel.py) in a batch (dpdesign/sim/batch.py) and in
single runs (dpdesign/sim/loop.py, B = 1).  Independent references that can fail: a batch of
20 random (seed, heading, H_s) cases (vectorised allocation, metrics accumulated per window)
against 20 single runs (single-demand allocation, metrics from the recorded series by
sim.metrics.run_metrics) to 1e-12 relative on the trajectories and 1e-9 on the metrics; a
B = 3 batch against three B = 1 runs; the head-seas Table 6.3 numbers of a 120 s run equal to
those recorded before the batched simulator existed (tests/data/head-seas-short-before.json,
computed by the separate single-run loop at the commit named in the file), by the single run
and by the batch; a diverged member is a result and leaves the others untouched."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dpdesign.core.errors import SpecError
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.modelling.environment import Wind, drift_force, drift_force_direct
from dpdesign.modelling.waves import wave_motion
from dpdesign.pipeline.inputs import observer_matrices_from_spec
from dpdesign.sim.batch import BatchMember, RunStatus, simulate_batch
from dpdesign.sim.loop import SimulationDiverged, environment, sea_inputs, simulate
from dpdesign.sim.metrics import run_metrics, table_63

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
BEFORE = ROOT / "tests" / "data" / "head-seas-short-before.json"


@pytest.fixture(scope="module")
def head_seas():
    return load_scenario(ROOT / "specs/scenarios/cs2-head-seas.yaml")


@pytest.fixture(scope="module")
def afb_high():
    return load_gain_file(GOLDEN / "cs2-afb-high.gains.yaml")


def _member(scn, seed, heading_deg, hs, duration=30.0, start=10.0):
    sea = replace(scn.waves.sea, Hs_m=hs, direction_rad=float(np.deg2rad(heading_deg)))
    return BatchMember(replace(scn, waves=replace(scn.waves, sea=sea), duration_s=duration, analysis_start_s=start),
                       seed)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


@pytest.fixture(scope="module")
def twenty(head_seas, afb_high):
    rng = np.random.default_rng(20)
    mem = [_member(head_seas, int(rng.integers(0, 10_000)), float(rng.uniform(0.0, 360.0)),
                   float(rng.uniform(0.01, 0.06))) for _ in range(20)]
    return mem, simulate_batch(mem, afb_high, keep_series=True)


def test_batch_equals_single_runs_for_20_random_cases(twenty, afb_high):
    mem, res = twenty
    assert res.meta["batch"] == 20     # > PER_DEMAND_MAX: the allocation on arrays
    for m, run in zip(mem, res.runs):
        one = simulate(m.scenario, afb_high, m.seed)
        assert run.status is RunStatus.OK
        for name, series in run.columns.items():
            assert _rel(series, one.columns[name]) < 1e-12, (m.seed, name)
        ref = run_metrics(one, m.scenario.analysis_start_s)
        for sig, ind in ref.indicators.items():
            got = run.metrics.indicators[sig]
            for q in ("mean", "std", "rms"):
                assert getattr(got, q) == pytest.approx(getattr(ind, q), rel=1e-9, abs=1e-300), (m.seed, sig, q)
        for thr in ref.peak_power:
            assert run.metrics.peak_power[thr] == pytest.approx(ref.peak_power[thr], rel=1e-9)
            assert run.metrics.energy[thr] == pytest.approx(ref.energy[thr], rel=1e-9)
        # the capability quantities from the single run's series
        t = one.t >= m.scenario.analysis_start_s - 1e-9
        off = np.hypot(one.columns["x"][t] - one.columns["x_d"][t], one.columns["y"][t] - one.columns["y_d"][t])
        assert run.capability.max_offset_m == pytest.approx(off.max(), rel=1e-9)
        wmax = np.array([th.max_shaft_speed_hz for th in m.scenario.vessel.thrusters])
        u = np.max(np.abs(np.column_stack([one.columns[f"omega_{x}"][t] for x in one.thrusters])) / wmax, axis=1)
        assert run.capability.util_mean == pytest.approx(np.mean(u * u), rel=1e-9)
        assert run.capability.util_peak == pytest.approx(np.max(u * u), rel=1e-9)


def test_batch_of_three_equals_three_single_runs(head_seas, afb_high):
    """A B = 3 batch (the members in (B,) arrays) against three B = 1 runs, every series."""
    mem = [_member(head_seas, s, 30.0 * s, 0.03, duration=20.0, start=5.0) for s in range(3)]
    res = simulate_batch(mem, afb_high, keep_series=True)
    assert res.meta["single_allocations"] > 0 and set(res.runs[0].columns) >= {"omega_port", "delta_port"}
    for m, run in zip(mem, res.runs):
        one = simulate(m.scenario, afb_high, m.seed)
        for name, series in run.columns.items():
            assert _rel(series, one.columns[name]) < 1e-12, name


@pytest.mark.slow
def test_head_seas_table_63_unchanged(head_seas):
    """Table 6.3 ratios and indicators of a 120 s head-seas run (3 thesis designs, 2 seeds) equal
    those loop.simulate gave before the batched simulator, by the single run and by the batch."""
    before = json.loads(BEFORE.read_text())
    # the record was made with the hand-tuned observer cs2-imu-dp (the shipped scenario now names
    # the loop-designed cs2-imu-loop-afb)
    dp = ROOT / "specs/observers/cs2-imu-dp.yaml"
    est = replace(head_seas.estimator, observer=observer_matrices_from_spec(dp), observer_spec=dp, observer_gains=None)
    scn = replace(head_seas, duration_s=120.0, analysis_start_s=40.0, estimator=est)
    single, batched = [], []
    for d in ("cs2-pid", "cs2-afb-low", "cs2-afb-high"):
        law = load_gain_file(GOLDEN / f"{d}.gains.yaml")
        for seed in (0, 1):
            single.append(run_metrics(simulate(scn, law, seed), scn.analysis_start_s))
        batched += [r.metrics for r in simulate_batch([BatchMember(scn, 0), BatchMember(scn, 1)], law).runs]
    for ms in (single, batched):
        for got, ref in zip(ms, before["runs"]):
            assert got.label == ref["label"]
            for sig, ind in ref["indicators"].items():
                for q, v in ind.items():
                    assert getattr(got.indicators[sig], q) == pytest.approx(v, rel=1e-9, abs=1e-15)
        for row in table_63(ms, "cs2-pid"):
            for k, (mean, _) in row.ratios.items():
                assert mean == pytest.approx(before["table_6_3"][row.design][k], rel=1e-9)


def test_a_diverged_member_is_a_result_and_leaves_the_others(head_seas, afb_high):
    ok = [_member(head_seas, s, 45.0 * s, 0.03, duration=20.0, start=5.0) for s in range(13)]
    m = ok[5]
    wild = BatchMember(replace(m.scenario, wind=Wind(speed_m_s=1e155, direction_rad=1.0, A_T_m2=1.0, A_L_m2=1.0,
                                                     length_m=1.0, c_x=1.0, c_y=1.0, c_n=0.1)), 99)
    res = simulate_batch(ok[:5] + [wild] + ok[5:], afb_high, keep_series=True)
    ref = simulate_batch(ok, afb_high, keep_series=True)
    bad = res.runs[5]
    assert bad.status is RunStatus.DIVERGED and bad.metrics is None and 0.0 <= bad.diverged_at_s < 1.0
    with pytest.raises(SimulationDiverged, match=r"the simulation diverged at t = 0\.\d\d s") as e:
        simulate(wild.scenario, afb_high, wild.seed)   # the single run stops with the time, its rows kept
    # the demand is not finite at t_0 (the wind force is infinite): no complete row, in both
    assert e.value.result.columns["x"].size == e.value.result.t.size == bad.columns["x"].size == 0
    for got, want in zip(res.runs[:5] + res.runs[6:], ref.runs):
        assert got.status is RunStatus.OK
        for name in want.columns:
            assert _rel(got.columns[name], want.columns[name]) < 1e-12


def test_a_batch_mixing_timings_is_refused(head_seas, afb_high):
    a = _member(head_seas, 0, 0.0, 0.02)
    b = BatchMember(replace(a.scenario, timing=replace(a.scenario.timing, control_every=1)), 1)
    with pytest.raises(SpecError, match="timing"):
        simulate_batch([a, b], afb_high)


def test_environment_matches_wave_motion_and_newman(head_seas):
    """The single run's environment (SeaBatch, B = 1) against wave_motion, the cumulative-sum
    drift_force and the term-by-term double sum (2.82) of drift_force_direct."""
    t = np.arange(6000) * head_seas.step_s
    comp, resp, beta, drift = sea_inputs(head_seas, 4)
    wm, fd = environment(head_seas, 4, t)
    ref = wave_motion(comp, resp, beta, t)
    for a, b in ((wm.pos, ref.pos), (wm.vel, ref.vel), (wm.acc, ref.acc), (wm.zeta, ref.zeta)):
        assert _rel(a, b) < 1e-11
    assert _rel(fd, drift_force(comp, drift, t)) < 1e-11
    for k in (0, 1234, 5999):
        assert fd[k] == pytest.approx(drift_force_direct(comp, drift, t[k]), rel=1e-10, abs=1e-12)
