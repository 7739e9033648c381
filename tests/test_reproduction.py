"""Thesis Tables 6.1 and 6.2 reproduced (acceptance criteria of the foundation issue)."""

import pytest
from shipped import GOLDEN

from dpdesign.files.gainfile import load_gain_file
from dpdesign.report.controllers import compute_report, ratios
from dpdesign.report.thesis import THESIS


@pytest.fixture(scope="module")
def report_data(cs2_gainfiles):
    gfs = [load_gain_file(cs2_gainfiles[n]) for n in ("cs2-pid", "cs2-afb-low", "cs2-afb-high")]
    return compute_report(gfs, tf_sweep=False)


def test_table_6_2_within_0_02(report_data):
    rat = ratios(report_data)
    for name, row in (("cs2-afb-low", "low-afb"), ("cs2-afb-high", "high-afb")):
        for key in ("hinf_x", "hinf_tau", "e2p_x"):
            assert abs(rat[name][key] - THESIS[row][key]) <= 0.02, (name, key, rat[name][key])


def test_energy_to_peak_thrust_exceeds_one_and_grows_with_gain(report_data):
    rat = ratios(report_data)
    assert 1.0 < rat["cs2-afb-low"]["e2p_tau"] < rat["cs2-afb-high"]["e2p_tau"]


def test_table_6_1_bounds(report_data):
    for d in report_data.designs:
        pub = THESIS[d.thesis]["rmax_deg_s"]
        assert d.rmax_check_ok
        assert d.rmax_deg_s >= 2 / 3 * pub
        assert d.rmax_deg_s >= 5 * d.limit_deg_s
        assert d.rmax_rel_width <= 1e-3


def test_thesis_designs_recognised_by_content_not_by_name(cs2_gainfiles, tmp_path):
    """The shipped designs are the thesis's (Table E.1 model, 6.2 gains); a renamed copy still is,
    and the same name on another model (damping changed by 1 %) is not."""
    import yaml

    from dpdesign.report.reproduction import thesis_design

    for name, key in (("cs2-pid", "pid"), ("cs2-afb-low", "low-afb"), ("cs2-afb-high", "high-afb")):
        assert thesis_design(load_gain_file(cs2_gainfiles[name])) == key
    doc = yaml.safe_load(cs2_gainfiles["cs2-afb-low"].read_text())
    doc["name"] = "my-design"
    (tmp_path / "a.gains.yaml").write_text(yaml.safe_dump(doc))
    assert thesis_design(load_gain_file(tmp_path / "a.gains.yaml")) == "low-afb"
    doc["name"] = "cs2-afb-low"
    doc["vessel"]["D"][0][0] *= 1.01
    (tmp_path / "b.gains.yaml").write_text(yaml.safe_dump(doc))
    assert thesis_design(load_gain_file(tmp_path / "b.gains.yaml")) is None
    assert thesis_design(load_gain_file(GOLDEN / "cs2-backstepping.gains.yaml")) is None
    assert thesis_design(load_gain_file(GOLDEN / "cs2-lmi-hinf-rmax.gains.yaml")) is None
