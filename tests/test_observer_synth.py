"""The shipped observer specs end to end: tuning acceptance, observer r_max (Thm 4.2),
structured-P certificate (Thm 4.1), gain file round trip (issue 4 acceptance)."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.certify.rmax import check_certificate, frozen_rate_bound
from dpdesign.core.errors import GainFileError
from dpdesign.files.gain_views import GainFileKind
from dpdesign.files.gainfile import write_gain_file
from dpdesign.files.observer_gains import load_observer_gain_file
from dpdesign.observer.consistent import check_structured
from dpdesign.observer.plotdata import fig44_data, notch_depth, notch_sensitivity
from dpdesign.observer.tuning import h_d
from dpdesign.pipeline.inputs import load_observer_gains, verify_observer_gains
from dpdesign.pipeline.synth import synthesise_file
from dpdesign.report.figures import fig44_png

SPECS = Path(__file__).resolve().parents[1] / "specs" / "observers"
W0 = 2 * np.pi / 0.75


@pytest.fixture(scope="module", params=["cs2-position", "cs2-imu"])
def synth(request):
    return synthesise_file(SPECS / f"{request.param}.yaml")


def test_shipped_free_gains_keep_the_notch(synth):
    sysm = synth.inner.design.system
    w = np.logspace(np.log10(W0 / 5), np.log10(100 * W0), 121)
    for k, (inp, out) in enumerate((("y_x", "x_hat"), ("y_y", "y_hat"), ("y_psi", "psi_hat"))):
        d = synth.inner.design.tuning.position[k]
        ref = h_d(w, d.omega0_rad_s, d.zeta, d.delta, d.omega_c_rad_s, d.p)
        rel = np.abs(sysm.response(inp, out, w) - ref) / np.abs(ref)
        assert rel.max() < 1e-2
        assert notch_depth(sysm, inp, out, W0) < 1e-6
        # the closed form at w0: w_c / (delta^p |j w0 + w_c|)
        assert notch_depth(sysm, inp, out, d.omega0_rad_s) == pytest.approx(
            d.omega_c_rad_s / (d.delta ** d.p * abs(1j * d.omega0_rad_s + d.omega_c_rad_s)), rel=1e-3)


def test_observer_rmax_certificate_reverifies(synth):
    r = synth.inner.rmax
    sysm = synth.inner.design.system
    chk = check_certificate(sysm.A, sysm.S_z, r.P, r.rmax_rad_s)
    assert chk.ok
    assert r.rmax_deg_s > synth.inner.design.spec.vessel.yaw_rate_limit_deg_s
    assert r.upper_rad_s >= r.rmax_rad_s
    # the frozen-rate bound is an independent upper bound on any certified r_max
    assert frozen_rate_bound(sysm.A, sysm.S_z, 1e-3, 1e9) >= r.rmax_rad_s


def test_structured_p_certificate(synth):
    st = synth.inner.structured
    assert st.status == "certified"
    A0, A1 = synth.inner.consistent.error_dynamics()
    chk = check_structured(A0, A1, synth.inner.consistent.n_earth, st.P, st.yaw_rates_rad_s)
    assert chk["res_commute"] <= 1e-9 and chk["res_P12"] <= 1e-9
    assert chk["lambda_min_P"] > 0 and max(chk["lambda_max"]) < 0
    if synth.inner.design.spec.sensors.n_y3:
        assert st.classification.startswith("USGES") and len(st.yaw_rates_rad_s) == 2
        assert np.any(A1)
    else:
        assert st.classification.startswith("UGES") and not np.any(A1)


def test_gain_file_round_trip_and_tamper(synth, tmp_path):
    p = write_gain_file(tmp_path / "obs.yaml", synth.document)
    gf = load_observer_gain_file(p)   # the reader verifies nothing: the pipeline does
    assert gf.kind is GainFileKind.OBSERVER and verify_observer_gains(gf).ok
    ss = gf.state_space
    assert list(ss.inputs[:3]) == ["y_x", "y_y", "y_psi"] and ss.outputs[-1] == "b_psi_hat"
    assert np.allclose(ss.A, synth.inner.design.system.A)
    raw = yaml.safe_load(p.read_text())
    raw["rmax"]["rad_s"] *= 10  # claim more than the certificate proves
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(raw))
    load_observer_gain_file(bad)      # read as data
    with pytest.raises(GainFileError, match="certificate"):
        load_observer_gains(bad)


def test_fig44_and_sensitivity_data(synth, tmp_path):
    sysm = synth.inner.design.system
    fd = fig44_data(sysm, n=60)
    assert set(fd.panels) >= {"position", "heading", "velocity"}
    assert ("acceleration" in fd.panels) == bool(synth.inner.design.spec.sensors.n_y3)
    # low frequencies pass (0 dB below 0.1 Hz in Fig. 4.4)
    north = fd.panels["position"][0]
    assert abs(north.magnitude_db[0]) < 0.5
    ns = notch_sensitivity(sysm, "y_x", "x_hat", 0.75, np.array([-0.05, 0.0, 0.05]))
    d = synth.inner.design.tuning.position[0]
    ref = np.abs(h_d(2 * np.pi / (0.75 * (1 + ns.period_error)), d.omega0_rad_s, d.zeta, d.delta,
                     d.omega_c_rad_s, d.p))
    np.testing.assert_allclose(ns.magnitude, ref, rtol=1e-2)
    assert fig44_png(fd, 1 / 0.75)[:8] == b"\x89PNG\r\n\x1a\n"
