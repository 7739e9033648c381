"""Regression comparisons (dpdesign.pipeline.regress) of r_max: two-sided within the bracket
tolerance when both brackets ended on a decided upper end; when either ended on the solver's
numerical resolution (cs2-position: 32181.5 deg/s with OpenBLAS's AVX512 kernel, 26681 with its
AVX2 kernels, OPENBLAS_CORETYPE=Zen/Haswell) a lower bound gated against the vessel's limit (or,
without a vessel, one-sided against the golden value); and the promises of
an LMI design (certified, poles in the region (5.34)-(5.35), r_max, norm bounds)."""

import copy
from pathlib import Path

import pytest
import yaml

from dpdesign.files.controller_sections import RmaxSection
from dpdesign.pipeline.regress import (
    RESOLUTION_LIMITED_SHORTFALL,
    lmi_promises,
    resolution_limited,
    rmax_comparison,
    synthesised_gain_file,
)

NUMERICAL = "not certified (numerical: solver failure or inaccurate result after rescaling and fall-back)"
BELOW = "not certified (solver margin below the float64 verification resolution)"
DECIDED = "not certifiable (solver optimal, margin <= 0)"
PARTIAL = "certificate verified only up to 10.9086 rad/s (float64 re-check at r failed)"


def _doc(deg, reason):
    return RmaxSection(deg_s=deg, upper_reason=reason)


def test_resolution_limited_reasons():
    assert resolution_limited(_doc(1.0, NUMERICAL)) and resolution_limited(_doc(1.0, BELOW))
    assert not resolution_limited(_doc(1.0, DECIDED)) and not resolution_limited(_doc(1.0, PARTIAL))
    assert not resolution_limited(RmaxSection(deg_s=1.0))


@pytest.mark.parametrize("golden,current,ok", [
    (_doc(32181.5, NUMERICAL), _doc(26681.0, BELOW), True),        # the AVX2 kernel's value
    (_doc(32181.5, NUMERICAL), _doc(40000.0, NUMERICAL), True),    # higher: a valid certificate
    (_doc(32181.5, NUMERICAL), _doc(15000.0, NUMERICAL), False),   # 53 % short
    (_doc(625.0, DECIDED), _doc(26681.0 / 32181.5 * 625.0, BELOW), True),   # either bracket suffices
    (_doc(625.0, DECIDED), _doc(0.45 * 625.0, BELOW), False),
])
def test_one_sided_when_a_bracket_ended_on_resolution_without_a_vessel(golden, current, ok):
    c = rmax_comparison("d", golden, current, 3e-3)
    assert c.ok is ok
    assert c.tol == RESOLUTION_LIMITED_SHORTFALL and "one-sided" in c.quantity
    assert c.rel_diff == pytest.approx(max(0.0, 1 - current.deg_s / golden.deg_s))


@pytest.mark.parametrize("golden,current,limit,ok", [
    (_doc(32181.5, NUMERICAL), _doc(26681.0, BELOW), 10.0, True),      # the AVX2 kernel's value
    (_doc(32181.5, NUMERICAL), _doc(15000.0, NUMERICAL), 10.0, True),  # any certified value above the limit
    (_doc(32181.5, NUMERICAL), _doc(9.9, NUMERICAL), 10.0, False),     # below the vessel's limit
    (_doc(625.0, DECIDED), _doc(9.99, BELOW), 10.0, False),
])
def test_a_resolution_limited_rmax_is_a_lower_bound_gated_against_the_limit(golden, current, limit, ok):
    """cs2-position's bracket ends on solver resolution: its r_max is gated against the vessel's
    yaw-rate limit, not against a golden value it could not reproduce on another BLAS kernel."""
    c = rmax_comparison("d", golden, current, 3e-3, limit)
    assert c.ok is ok and c.golden == limit and c.tol == 0.0 and "lower bound" in c.quantity
    assert c.rel_diff == pytest.approx(max(0.0, 1 - current.deg_s / limit))


@pytest.mark.parametrize("current,ok", [(625.0 * (1 + 2.9e-3), True), (625.0 * (1 - 2.9e-3), True),
                                        (625.0 * (1 + 3.1e-3), False), (625.0 * (1 - 3.1e-3), False)])
def test_two_sided_when_both_brackets_decided(current, ok):
    c = rmax_comparison("d", _doc(625.0, DECIDED), _doc(current, PARTIAL), 3e-3)
    assert c.quantity == "rmax_deg_s" and c.ok is ok


# -- LMI designs: the promises of the spec, checked on the document itself -------------------

GOLDEN = Path(__file__).resolve().parent / "golden"
SV = yaml.safe_load((GOLDEN / "sv-lmi-hinf-rmax.gains.yaml").read_text())


def _failed(doc):
    return {c.quantity for c in lmi_promises("sv", synthesised_gain_file(doc)) if not c.ok}


def test_lmi_promises_hold_on_the_golden_design():
    comps = lmi_promises("sv", synthesised_gain_file(SV))
    assert len(comps) == 1 + 3 + 1 + 1                  # certified, 3 region pieces, r_max, H-inf
    assert all(c.ok for c in comps)


def test_lmi_promises_catch_each_broken_promise():
    d = copy.deepcopy(SV)
    d["closed_loop"]["poles"][-1] = [-0.001, 0.0]       # slower than the decay rate 0.002 1/s
    assert _failed(d) == {"LMI promise: poles in Re(s) < -0.002 (lambda_max f_D <= 0)"}
    d = copy.deepcopy(SV)
    d["closed_loop"]["poles"][0] = [-0.3, 0.9]          # damping 0.32 < 0.5
    assert _failed(d) == {"LMI promise: poles in damping >= 0.5 (lambda_max f_D <= 0)"}
    d = copy.deepcopy(SV)
    d["rmax"]["rad_s"] = 0.5                            # requested 30 deg/s = 0.5236 rad/s
    assert _failed(d) == {"LMI promise: r_max >= requested [rad/s]"}
    d = copy.deepcopy(SV)
    d["lmi"]["certificate"]["independent"]["hinf_achieved"] = d["lmi"]["bounds"]["hinf"] * 1.001   # above the bound
    assert _failed(d) == {"LMI promise: hinf achieved <= certified bound"}
    d = copy.deepcopy(SV)
    d["lmi"]["certificate"]["lmi_float64_checks"]["hinf_brl"]["ok"] = False
    assert _failed(d) == {"LMI promise: certified (float64 LMI checks, independent check)"}


def test_a_golden_file_with_an_unknown_bracket_end_is_refused(tmp_path):
    """load_golden names the key of a bracket end no version of dpdesign wrote (exit 2 class)."""
    from dpdesign.core.errors import GainFileError
    from dpdesign.pipeline.regress import load_golden

    for key, value in (("upper_end", "maybe"), ("upper_reason", "it felt right")):
        doc = yaml.safe_load((GOLDEN / "cs2-pid.gains.yaml").read_text())
        doc["rmax"].pop("upper_end", None)
        doc["rmax"][key] = value
        f = tmp_path / f"{key}.gains.yaml"
        f.write_text(yaml.safe_dump(doc))
        with pytest.raises(GainFileError, match=f"rmax.{key}") as e:
            load_golden(f)
        assert e.value.exit_code == 2 and repr(value) in e.value.message
    assert load_golden(GOLDEN / "cs2-pid.gains.yaml").rmax.upper_reason.startswith("not certifiable")


@pytest.mark.parametrize("name", ["sv-lmi-hinf-rmax", "cs2-lmi-hinf-rmax"])
def test_a_one_percent_change_of_a_unique_lmi_gain_is_caught(name):
    """Issue 25: the CI gate catches a 1 % gain change.  An LMI design whose second stage made its
    gain unique (both files say so) is compared entry by entry (LMI_UNIQUE_GAIN_RTOL): the golden
    file against itself passes with every tolerance tight, a 1 % change of any one gain matrix's
    largest entry drifts; the same change in a design whose second stage did not finish
    (cs2-lmi-robust, first-stage gain) is not gated on its gains."""
    from dpdesign.pipeline.regress import LMI_NORM_RTOL, LMI_UNIQUE_GAIN_RTOL, compare_documents

    gold = yaml.safe_load((GOLDEN / f"{name}.gains.yaml").read_text())
    assert gold["lmi"]["second_stage"]["uniqueness"] == "unique"
    typed = synthesised_gain_file(gold)
    same = compare_documents(typed, synthesised_gain_file(copy.deepcopy(gold)))
    assert all(c.ok for c in same)
    assert any(c.quantity.startswith("gain Kp") and c.tol == LMI_UNIQUE_GAIN_RTOL for c in same)
    assert all(c.tol < LMI_NORM_RTOL for c in same if c.quantity.startswith("poles"))
    for g in ("Ki", "Kp", "Kd"):
        cur = copy.deepcopy(gold)
        M = cur["gains"][g]
        i, j = max(((i, j) for i in range(len(M)) for j in range(len(M[i]))), key=lambda ij: abs(M[ij[0]][ij[1]]))
        M[i][j] *= 1.01
        bad = [c for c in compare_documents(typed, synthesised_gain_file(cur)) if not c.ok]
        assert [c.quantity for c in bad] == [f"gain {g}[{i}][{j}]"]
    rob = yaml.safe_load((GOLDEN / "cs2-lmi-robust.gains.yaml").read_text())
    assert rob["lmi"]["second_stage"]["uniqueness"] != "unique"
    cur = copy.deepcopy(rob)
    cur["gains"]["Kp"][0][0] *= 1.01
    comps = compare_documents(synthesised_gain_file(rob), synthesised_gain_file(cur))
    assert all(c.ok for c in comps) and not any(c.quantity.startswith("gain") for c in comps)
