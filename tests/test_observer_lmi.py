"""LMI synthesis of the observer's free gains (dpdesign/observer/lmi_gains.py, issue 12).

Reference: the pole-placement observer of the same spec (4.4.3, critical-lf free gains) with
its Theorem 4.2 r_max by the existing RmaxSolver; the closed forms of h_d (4.101) and of the
notch depth w_c / (delta^p |j w0 + w_c|) at w0, with the pole-placement observer's tolerances
(tests/test_observer_synth.py: 1e-2 relative above w0/5, 1e-3 on the notch depth)."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.certify.rmax import RmaxSolver, check_certificate
from dpdesign.core.errors import GainFileError, SpecError
from dpdesign.files.gainfile import write_gain_file
from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.files.serialise import plain
from dpdesign.observer.consistent import check_structured
from dpdesign.observer.lmi_gains import LmiObjective, LmiOutcome
from dpdesign.observer.plotdata import notch_depth
from dpdesign.observer.tuning import h_d
from dpdesign.pipeline.inputs import load_observer_gains
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
IMU = ROOT / "specs" / "observers" / "cs2-imu.yaml"


def _lmi_spec(tmp: Path, **free) -> Path:
    doc = yaml.safe_load(IMU.read_text())
    doc["name"] = "cs2-imu-lmi-" + str(free.get("objective", "rmax"))
    doc["vessel"] = str(ROOT / "specs" / "vessels" / "cybership2.yaml")
    doc["free_gains"] = {"rule": "lmi", **free}
    p = tmp / f"{doc['name']}.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


@pytest.fixture(scope="module")
def reference():
    """The pole-placement observer of the shipped IMU configuration and its certified r_max."""
    return synthesise_file(IMU)


@pytest.fixture(scope="module", params=["decay", "rmax"])
def lmi(request, tmp_path_factory):
    free = {"objective": request.param, "iterations": 2}
    return synthesise_file(_lmi_spec(tmp_path_factory.mktemp("lmi"), **free))


def test_certified_rmax_at_least_pole_placement(lmi, reference):
    ref = reference.inner.rmax
    got = lmi.inner.rmax
    assert got.check.ok and got.rmax_rad_s >= ref.rmax_rad_s * (1 - ref.rtol)
    # an independent RmaxSolver run on the stored A_z agrees with the stored certificate
    sysm = lmi.inner.design.system
    again = RmaxSolver(rtol=1e-3).solve(sysm.A, sysm.S_z, sysm.mirror)
    assert again.rmax_rad_s == pytest.approx(got.rmax_rad_s, rel=2e-3)
    assert np.max(np.linalg.eigvals(sysm.A).real) < 0


def test_wave_frequency_gains_and_notch_are_those_of_pole_placement(lmi, reference):
    g, g0 = lmi.inner.design.tuning.gains, reference.inner.design.tuning.gains
    for k in ("K11", "K21", "K53", "Ka", "Tf_inv"):
        np.testing.assert_array_equal(getattr(g, k), getattr(g0, k))
    sysm = lmi.inner.design.system
    w0 = lmi.inner.design.tuning.position[0].omega0_rad_s
    w = np.logspace(np.log10(w0 / 5), np.log10(100 * w0), 121)
    for k, (inp, out) in enumerate((("y_x", "x_hat"), ("y_y", "y_hat"), ("y_psi", "psi_hat"))):
        d = lmi.inner.design.tuning.position[k]
        ref = h_d(w, d.omega0_rad_s, d.zeta, d.delta, d.omega_c_rad_s, d.p)
        assert (np.abs(sysm.response(inp, out, w) - ref) / np.abs(ref)).max() < 1e-2
        assert notch_depth(sysm, inp, out, d.omega0_rad_s) == pytest.approx(
            d.omega_c_rad_s / (d.delta ** d.p * abs(1j * d.omega0_rad_s + d.omega_c_rad_s)), rel=1e-3)


def test_gain_step_certificate_and_structured_p(lmi):
    res = lmi.inner.design.lmi
    sysm = lmi.inner.design.system
    assert res.outcome in (LmiOutcome.IMPROVED, LmiOutcome.CONVERGED)
    if res.objective is LmiObjective.DECAY:
        # decay: the pole-placement start certifies no positive rate at the limit; the LMI does
        assert res.P_gain_step is not None and res.value > 0
        alpha, r = res.gain_step_check["value"], res.gain_step_check["r_rad_s"]
        assert check_certificate(sysm.A + alpha * np.eye(len(sysm.A)), sysm.S_z, res.P_gain_step, r).ok
        assert np.max(np.linalg.eigvals(sysm.A).real) < -alpha
    st = lmi.inner.structured
    assert st.ok and st.equality_residual_commute <= 1e-9 and st.equality_residual_P12 <= 1e-9
    A0, A1 = lmi.inner.consistent.error_dynamics()
    np.testing.assert_array_equal(lmi.inner.consistent.gains.K31, lmi.inner.design.tuning.gains.K31)
    chk = check_structured(A0, A1, lmi.inner.consistent.n_earth, st.P, st.yaw_rates_rad_s)
    assert chk["lambda_min_P"] > 0 and max(chk["lambda_max"]) < 0 and len(st.yaw_rates_rad_s) == 2
    assert st.yaw_rates_rad_s == pytest.approx((-np.deg2rad(60.0), np.deg2rad(60.0)))


def test_gain_file_stores_and_rechecks_the_certificate(lmi, tmp_path):
    p = write_gain_file(tmp_path / "obs.yaml", lmi.document)
    gf = load_observer_gains(p)
    fs = gf.free_gain_synthesis
    assert fs is not None and fs.rule == "lmi" and "LMI" in gf.method
    # the section read back is the synthesis' (one schema: FreeGainSynthesisSection), the file as written
    res = lmi.inner.design.lmi
    assert fs.to_dict() == yaml.safe_load(p.read_text())["free_gain_synthesis"] == plain(res.as_dict())
    assert fs.objective == res.objective.value and fs.value == res.value and len(fs.steps) == len(res.steps)
    if not fs.has_certificate:
        return
    raw = yaml.safe_load(p.read_text())
    raw["free_gain_synthesis"]["gain_step_certificate"]["check"]["value"] *= 100  # claim a faster decay
    raw["free_gain_synthesis"]["gain_step_certificate"]["check"]["r_rad_s"] *= 100
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(raw))
    with pytest.raises(GainFileError, match="gain_step_certificate"):
        load_observer_gains(bad)


def test_lmi_settings_need_rule_lmi(tmp_path):
    doc = yaml.safe_load(IMU.read_text())
    doc["vessel"] = str(ROOT / "specs" / "vessels" / "cybership2.yaml")
    doc["free_gains"] = {"rule": "critical-lf", "objective": "decay"}
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(SpecError, match="rule lmi"):
        load_observer_spec(p)
    doc["free_gains"] = {"rule": "lmi", "iterations": 1.5}
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(SpecError, match="integer"):
        load_observer_spec(p)
