"""docs/loading.md's table of the shipped designs' r_max over the Cybership II / supply-vessel loading
sets states the numbers of the golden files (tests/golden, the table says so): nominal r_max
(``rmax.deg_s``), one common P (``robust.rmax.deg_s``), the certified bracket's lower end and its
frozen-loading upper end (``robust.rmax_bracket``) and their ratio, each to the 0.1 deg/s (ratio: 4
digits) it is written with.  A design change that moves them fails here until the docs follow."""

import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def _rows() -> dict[str, list[float]]:
    text = (ROOT / "docs" / "loading.md").read_text()
    head = text.index("| design | nominal | one P | P(lambda) | frozen-loading upper (at) | certified / upper |")
    rows = {}
    for line in text[head:].splitlines()[2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        name = cells[0].split()[0]
        rows[name] = [float(re.match(r"[0-9.]+", c).group()) for c in cells[1:]]
    return rows


ROWS = _rows()


@pytest.mark.parametrize("name", sorted(ROWS))
def test_loading_table_states_the_golden_numbers(name):
    nominal, one_p, certified, upper, ratio = ROWS[name]
    doc = yaml.safe_load((ROOT / "tests" / "golden" / f"{name}.gains.yaml").read_text())
    bracket = doc["robust"]["rmax_bracket"]
    for written, stored in ((nominal, doc["rmax"]["deg_s"]), (one_p, doc["robust"]["rmax"]["deg_s"]),
                            (certified, bracket["certified_deg_s"]), (upper, bracket["upper_deg_s"])):
        assert abs(written - stored) <= 0.051, (name, written, stored)
    assert ratio == pytest.approx(bracket["certified_deg_s"] / bracket["upper_deg_s"], abs=6e-5)


def test_every_shipped_design_with_a_loading_set_is_in_the_table():
    assert set(ROWS) == {"cs2-pid", "cs2-afb-low", "cs2-afb-high", "cs2-backstepping", "cs2-lmi-hinf-rmax",
                         "cs2-lmi-robust", "sv-lmi-hinf-rmax"}
