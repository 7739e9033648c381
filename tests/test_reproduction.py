"""Thesis Tables 6.1 and 6.2 reproduced (acceptance criteria of the foundation issue)."""

import pytest

from dpdesign.files.gainfile import load_gain_file
from dpdesign.report.controllers import compute_report, ratios
from dpdesign.report.thesis import THESIS


@pytest.fixture(scope="module")
def report_data(cs2_gainfiles):
    gfs = [load_gain_file(cs2_gainfiles[n]) for n in ("cs2-pid", "cs2-afb-low", "cs2-afb-high")]
    return compute_report(gfs, tf_sweep=False)


def test_table_6_2_within_0_02(report_data):
    rat = ratios(report_data)
    for name in ("cs2-afb-low", "cs2-afb-high"):
        for key in ("hinf_x", "hinf_tau", "e2p_x"):
            assert abs(rat[name][key] - THESIS[name][key]) <= 0.02, (name, key, rat[name][key])


def test_energy_to_peak_thrust_exceeds_one_and_grows_with_gain(report_data):
    rat = ratios(report_data)
    assert 1.0 < rat["cs2-afb-low"]["e2p_tau"] < rat["cs2-afb-high"]["e2p_tau"]


def test_table_6_1_bounds(report_data):
    for d in report_data.designs:
        pub = THESIS[d.name]["rmax_deg_s"]
        assert d.rmax_check_ok
        assert d.rmax_deg_s >= 2 / 3 * pub
        assert d.rmax_deg_s >= 5 * d.limit_deg_s
        assert d.rmax_rel_width <= 1e-3
