"""Simulator results: the indicators of Table 6.3 and the power of Fig. 7.14-7.16.

* Closed forms for the metrics (dpdesign/sim/metrics.py): ||y||_RMS^2 = y_bar^2 + (n-1)/n s_y^2,
  the energy of a constant shaft speed is |omega|^3 T, the baseline's normalised row is 1.
* Thesis Table 6.3 in kind (6.3.2: s_x 1 / 0.86 / 0.83, ||tau1||_RMS 1 / 0.96 / 0.99) with the
  observer in the loop, on a shortened head-seas run (one seed, 10 min, the last 400 s analysed;
  ratios are per seed, so the seed spread of the 30-min runs is 0.002-0.004).
* Thesis Fig. 7.14-7.16 in kind (7.4.2: with alpha_max = 32 deg the main propellers' peak power
  is about 15 % of the 0 deg case, the bow thruster's about half).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.sim.loop import simulate
from dpdesign.sim.metrics import energy_series, indicators, power_fractions, run_metrics, table_63

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
SCN = ROOT / "specs" / "scenarios"


def test_rms_mean_and_std_identity():
    y = np.random.default_rng(3).normal(0.4, 1.3, 5001)
    ind = indicators(y)
    n = y.size
    assert ind.rms**2 == pytest.approx(ind.mean**2 + (n - 1) / n * ind.std**2, rel=1e-12)


def test_energy_of_a_constant_shaft_speed():
    t = np.linspace(0.0, 7.0, 141)
    e = energy_series(t, np.full(t.size, -2.5))
    np.testing.assert_allclose(e, 2.5**3 * t, rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def head_seas_short():
    scn = load_scenario(SCN / "cs2-head-seas.yaml")
    scn = replace(scn, duration_s=600.0, analysis_start_s=200.0)
    res = [simulate(scn, load_gain_file(GOLDEN / f"{d}.gains.yaml"), seed=0)
           for d in ("cs2-pid", "cs2-afb-low", "cs2-afb-high")]
    return [run_metrics(r, scn.analysis_start_s) for r in res]


def test_rows_are_normalised_by_the_baseline_of_the_same_seed(head_seas_short):
    """Each ratio is the design's indicator over the baseline's (one seed: no averaging)."""
    pid, low, high = head_seas_short
    rows = {r.design: r for r in table_63(head_seas_short, "cs2-pid")}
    for m in (low, high):
        r = rows[m.design].ratios
        assert r["s_x"][0] == pytest.approx(m.indicators["x"].std / pid.indicators["x"].std, rel=1e-12)
        assert r["rms_tau_surge"][0] == pytest.approx(m.indicators["tau_surge"].rms / pid.indicators["tau_surge"].rms,
                                                      rel=1e-12)
        assert r["s_x"][1] == 0.0 and rows[m.design].n_seeds == 1
    # normalised to another design the same numbers invert
    inv = {r.design: r.ratios for r in table_63(head_seas_short, "cs2-afb-high")}
    assert inv["cs2-pid"]["s_x"][0] == pytest.approx(1.0 / rows["cs2-afb-high"].ratios["s_x"][0], rel=1e-12)


def test_table_63_in_kind_with_the_observer_in_the_loop(head_seas_short):
    rows = {r.design: r.ratios for r in table_63(head_seas_short, "cs2-pid")}
    low, high = rows["cs2-afb-low"], rows["cs2-afb-high"]
    # acceleration feedback lowers the surge position spread, high gain more than low (0.86 / 0.83)
    assert low["s_x"][0] < 0.97
    assert high["s_x"][0] < low["s_x"][0]
    # for practically the same thrust (0.96 / 0.99): within 10 % of PID
    assert abs(low["rms_tau_surge"][0] - 1.0) < 0.1
    assert abs(high["rms_tau_surge"][0] - 1.0) < 0.1
    # sway has no acceleration feedback (6.4): the three designs keep station equally in y
    assert abs(high["s_y"][0] - 1.0) < 0.05


def test_fig_714_peak_power_falls_with_the_rudder_sector():
    scn = load_scenario(SCN / "cs2-sway-step.yaml")
    scn = replace(scn, duration_s=30.0, allocation=replace(scn.allocation, alpha_max_deg=(0.0, 32.0)))
    gains = load_gain_file(SCN / "gains" / "cs2-sway-step-pd.gains.yaml")
    ms = [run_metrics(simulate(scn, gains, 0, a), 0.0) for a in scn.allocation.alpha_max_deg]
    pw = power_fractions(ms, 0.0)
    frac = pw[ms[1].label]
    mains = [k for k in frac if k != "bow"]
    assert mains and "bow" in frac
    for k in mains:                       # thesis: about 15 %
        assert frac[k]["peak_power"] < 0.3
    assert frac["bow"]["peak_power"] < 0.7   # thesis: about half
    for k in frac:                        # the fraction is the 32 deg run's peak over the 0 deg run's
        assert ms[0].peak_power[k] > 0
        assert frac[k]["peak_power"] == pytest.approx(ms[1].peak_power[k] / ms[0].peak_power[k], rel=1e-12)
