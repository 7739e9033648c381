"""The ``noise`` objective of the observer's LMI free-gain synthesis (dpdesign/observer/lmi_noise.py,
issue 12): the largest gain from a position / heading measurement to its low-frequency estimate.

References: a dense frequency sweep of each channel (independent of the Hamiltonian norm the synthesis
uses); the pole-placement observer's channel peak (1.58 for x of cs2-imu-dp, the number the report's
"amplifies" statement gives); an independent RmaxSolver run for Theorem 4.2 at the decoded gains; the
closed-form notch depth w_c / (delta^p |j w0 + w_c|) of (4.101)."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from dpdesign.certify.norms import hinf_sweep
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.core.errors import SpecError
from dpdesign.files.observer_spec import load_observer_spec
from dpdesign.files.serialise import plain
from dpdesign.observer.lmi_gains import LmiObjective, LmiOutcome, decay_check
from dpdesign.observer.lmi_noise import CHANNELS, INTERIOR, brl_check
from dpdesign.observer.plotdata import notch_depth
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
DP = ROOT / "specs" / "observers" / "cs2-imu-dp.yaml"


def _spec(tmp: Path, **free) -> Path:
    doc = yaml.safe_load(DP.read_text())
    doc["name"] = "cs2-imu-dp-noise"
    doc["vessel"] = str(ROOT / "specs" / "vessels" / "cybership2.yaml")
    doc["free_gains"] = {**doc["free_gains"], "rule": "lmi", **free}
    p = tmp / f"{doc['name']}.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


@pytest.fixture(scope="module")
def noise(tmp_path_factory):
    return synthesise_file(_spec(tmp_path_factory.mktemp("noise"), objective="noise", iterations=2))


def _channel_peaks(system) -> list[float]:
    out = []
    for inp, est in CHANNELS:
        i, j = system.index(inp, est)
        out.append(hinf_sweep(system.A, system.B[:, [j]], system.C[[i], :], n=3000)[0])
    return out


@pytest.mark.slow
def test_largest_channel_gain_lowered_and_matches_a_sweep(noise):
    res = noise.inner.design.lmi
    assert res.objective is LmiObjective.NOISE and res.outcome in (LmiOutcome.IMPROVED, LmiOutcome.CONVERGED)
    # the pole-placement starting point: the x channel's peak of the shipped cs2-imu-dp
    assert res.start_value == pytest.approx(1.581, abs=1e-3)
    sweep = _channel_peaks(res.system)
    assert np.allclose(sweep, res.extra["channel_gains"], rtol=1e-5)
    assert max(sweep) == pytest.approx(res.value, rel=1e-5)
    assert res.value < 0.85 * res.start_value            # two gain steps: 1.581 -> 1.286


@pytest.mark.slow
def test_certificates_reverify_in_float64(noise):
    res = noise.inner.design.lmi
    sysm = res.system
    P_channels = res.extra["bounded_real_P"]
    for k, (inp, est) in enumerate(CHANNELS):
        idx = np.array(res.extra["channel_states"][k])
        i, j = sysm.index(inp, est)
        A = sysm.A[np.ix_(idx, idx)]
        chk = brl_check(A, sysm.B[idx, j], sysm.C[i, idx], P_channels[k], INTERIOR * res.extra["channel_gains"][k])
        assert chk.ok, chk.as_dict()
    alpha, r = res.extra["min_decay_rate_1_s"], res.extra["yaw_rate_rad_s"]
    assert alpha > 0 and decay_check(sysm.A, sysm.S_z, res.P_gain_step, r, alpha).ok
    # the decay at the yaw-rate limit implies the observer's r_max is above it (Theorem 4.2)
    again = RmaxSolver(rtol=1e-3).solve(sysm.A, sysm.S_z, sysm.mirror)
    assert again.rmax_rad_s >= r and again.rmax_rad_s == pytest.approx(noise.inner.rmax.rmax_rad_s, rel=2e-3)


@pytest.mark.slow
def test_notch_is_that_of_pole_placement(noise):
    sysm = noise.inner.design.system
    for k, (inp, est) in enumerate(CHANNELS):
        d = noise.inner.design.tuning.position[k]
        assert notch_depth(sysm, inp, est, d.omega0_rad_s) == pytest.approx(
            d.omega_c_rad_s / (d.delta ** d.p * abs(1j * d.omega0_rad_s + d.omega_c_rad_s)), rel=1e-3)


def test_min_decay_rate_belongs_to_the_noise_objective(tmp_path):
    p = _spec(tmp_path, objective="rmax", min_decay_rate_1_s=0.01)
    with pytest.raises(SpecError) as e:
        load_observer_spec(p)
    assert "free_gains.min_decay_rate_1_s" in str(e.value) and "noise" in str(e.value)


@pytest.mark.slow
def test_agreement_with_h_d_above_w0_over_5_no_worse_than_the_start(noise):
    """h_d of (4.101) above w0/5: the pole-placement start (w_b = 0.5 rad/s) departs from it by up to 63 %
    in its low-frequency loop; the noise design may not depart further."""
    from dpdesign.observer.tuning import h_d

    start = synthesise_file(DP).inner.design.system
    sysm = noise.inner.design.system
    for k, (inp, est) in enumerate(CHANNELS):
        d = noise.inner.design.tuning.position[k]
        w = np.logspace(np.log10(d.omega0_rad_s / 5), np.log10(100 * d.omega0_rad_s), 121)
        ref = h_d(w, d.omega0_rad_s, d.zeta, d.delta, d.omega_c_rad_s, d.p)
        dev = (np.abs(sysm.response(inp, est, w) - ref) / np.abs(ref)).max()
        dev0 = (np.abs(start.response(inp, est, w) - ref) / np.abs(ref)).max()
        assert dev <= dev0 and dev0 > 0.4


@pytest.mark.slow
def test_gain_file_certificates_are_rechecked_on_load(noise, tmp_path):
    """The gain file's decay P and the three bounded-real P are re-verified when the file is read;
    a bounded-real P scaled down by 10 (it then proves nothing at the stored level) is refused."""
    from dpdesign.core.errors import GainFileError
    from dpdesign.files.gainfile import write_gain_file
    from dpdesign.pipeline.inputs import load_observer_gains

    p = write_gain_file(tmp_path / "obs.yaml", noise.document)
    gf = load_observer_gains(p)
    fs = gf.free_gain_synthesis
    assert fs is not None and fs.to_dict() == plain(noise.inner.design.lmi.as_dict())
    det = fs.details
    assert det["channels"] == ["y_x->x_hat", "y_y->y_hat", "y_psi->psi_hat"]
    doc = yaml.safe_load(p.read_text())
    P0 = np.array(doc["free_gain_synthesis"]["details"]["bounded_real_P"][0])
    doc["free_gain_synthesis"]["details"]["bounded_real_P"][0] = (0.1 * P0).tolist()
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(GainFileError, match=r"bounded_real_P\[0\]"):
        load_observer_gains(bad)
