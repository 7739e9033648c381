"""H-inf + pole region + a prescribed r_max at 40 states by the central Riccati family (issue 14): each
member in the region needs its own r_max certificate (Corollary 5.1 at the prescribed rate, one SCS margin
SDP or the previous member's P), so the design is the lowest member meeting the region and r_max.  The plant:
random_plant(40) with the rotation structure S_T of (5.25) on its first two 3-blocks."""

import dataclasses

import numpy as np
import pytest

from dpdesign.certify.rmax import check_certificate
from dpdesign.control.lmi import central
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.regions import disk, half_plane
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.modelling.kinematics import S_T

REGION = (half_plane(0.05), disk(5.0))
#: above what the region-only design reaches: its frozen matrices A_cl +/- r S_T lose stability at ~4.62 rad/s
RMAX = 4.8


def _plant(n: int):
    return dataclasses.replace(random_plant(n), S_T=S_T(n, 2))


@pytest.fixture(scope="module")
def designs():
    p = _plant(40)
    free = LmiSynthesiser(p, DesignGoals("hinf", region=REGION)).solve()
    held = LmiSynthesiser(p, DesignGoals("hinf", region=REGION, rmax_rad_s=RMAX)).solve()
    return p, free, held


def _frozen_stable(A, S, r) -> bool:
    return all(np.max(np.linalg.eigvals(A + s * r * S).real) < 0 for s in (1.0, -1.0))


def test_the_prescribed_rate_moves_the_central_member_up(designs):
    p, free, held = designs
    assert free.solver == held.solver == "riccati-central" and free.certificate.ok and held.certificate.ok
    A_free, A_held = p.closed_loop(free.K)["A"], p.closed_loop(held.K)["A"]
    # the region-only design cannot have r_max = RMAX: a frozen matrix at RMAX is not Hurwitz (numpy eigenvalues)
    assert not _frozen_stable(A_free, p.S_T, RMAX)
    # the held design: its own certificate (5.28) at RMAX re-checked here, and the independent one above RMAX
    assert _frozen_stable(A_held, p.S_T, RMAX)
    assert all(held.lmi_checks[k].ok for k in ("rmax (own P) P_positive", "rmax (own P) +r", "rmax (own P) -r"))
    rm = held.certificate.rmax
    assert rm.rmax_rad_s >= RMAX and check_certificate(A_held, p.S_T, rm.P, RMAX).ok
    lam_P = np.linalg.eigvalsh(rm.P)[0]
    L0, L1 = A_held.T @ rm.P + rm.P @ A_held, rm.P @ p.S_T + p.S_T.T @ rm.P
    assert lam_P > 0 and np.linalg.eigvalsh(L0 + RMAX * L1)[-1] < 0 and np.linalg.eigvalsh(L0 - RMAX * L1)[-1] < 0
    # the price: a higher certified level, both above their Hamiltonian norms
    assert free.certificate.hinf_achieved <= free.hinf_bound < held.certificate.hinf_achieved <= held.hinf_bound
    assert held.rmax_design_rad_s == RMAX and "r_max certified on" in held.note


def test_central_family_takes_a_prescribed_rate_only_at_scale():
    goals = DesignGoals("hinf", region=REGION, rmax_rad_s=1.0)
    assert not central.applies(_plant(20), goals)          # below 40 states the LMIs handle r_max
    assert central.applies(_plant(40), goals)
    assert not central.applies(random_plant(40), goals)    # no S_T, no r_max


def test_cli_synth_and_rmax_check_at_forty_states(tmp_path):
    """As a user: a 40-state `kind: lti-plant` spec with S_T, region and r_max synthesises by the central
    family; `rmax check` proves r_max >= the limit with one margin SDP (not the ~27 s bisection), exit 0
    (above what the design reaches the bisection runs and tells how far below: not run here, ~30 s)."""
    import json

    import yaml
    from typer.testing import CliRunner

    from dpdesign.cli import app

    p = _plant(40)
    doc = {"kind": "lti-plant", "name": "rot40", "A": p.A.tolist(), "B_w": p.B_w.tolist(), "B_u": p.B_u.tolist(),
           "C_z": p.C_z.tolist(), "D_zu": p.D_zu.tolist(), "S_T": p.S_T.tolist(),
           "design": {"objective": "hinf", "rmax_rad_s": 4.0,
                      "region": [{"type": "half-plane", "decay_rate_rad_s": 0.05},
                                 {"type": "disk", "radius_rad_s": 5.0}]}}
    spec = tmp_path / "rot40.yaml"
    spec.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["synth", str(spec), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert "member 1 in the region, r_max 4 rad/s certified by SCS" in res.output     # progress of the search
    gains = next(out.glob("*.gains.yaml"))
    g = yaml.safe_load(gains.read_text())
    assert g["lmi"]["solver"]["name"] == "riccati-central" and g["lmi"]["rmax_design_rad_s"] == 4.0
    ok = CliRunner().invoke(app, ["rmax", "check", str(gains), "--limit", f"{np.rad2deg(4.0):.6f}", "--json"])
    assert ok.exit_code == 0, ok.output
    rec = json.loads(ok.output[ok.output.index("["):])[0]
    assert rec["proved_at_limit"] and rec["rmax_rad_s"] >= 4.0 and rec["certificate"]["ok"]
    text = CliRunner().invoke(app, ["rmax", "check", str(gains), "--limit", f"{np.rad2deg(4.0):.6f}"])
    assert text.exit_code == 0 and "certified at the limit, bracket not resolved" in text.output


def test_independent_check_under_a_budget_does_not_start_the_bisection(designs):
    """From 40 states the independent r_max check is one margin SDP at the prescribed rate; under a time
    budget, when that does not certify (here: the region-only design, whose frozen matrices at RMAX are not
    Hurwitz), the promise fails at once instead of starting the ~20-SDP bisection."""
    from dpdesign.control.lmi.certificate import certify_closed_loop

    p, free, _ = designs
    goals = DesignGoals("hinf", region=REGION, rmax_rad_s=RMAX)
    cert = certify_closed_loop(p, goals, free.K, free.hinf_bound, None, time_left=lambda: 60.0)
    # no r_max result at all: the bisection (which would return one, certified below RMAX) did not run
    assert not cert.ok and cert.rmax is None
    assert any("bisection is not started under a time budget" in f for f in cert.failures)
