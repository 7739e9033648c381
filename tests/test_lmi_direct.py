"""Direct Clarabel formulation (dpdesign.control.lmi.conic) against the cvxpy one, and the exact
mirror-symmetry reduction (X = J X J, Y = J_u Y J) on Cybership II."""

from pathlib import Path

import numpy as np
import pytest

from dpdesign.control.closedloop import AccelerationFilter
from dpdesign.control.lmi.conic import mirror_signature
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import dp_plant
from dpdesign.control.lmi.regions import disk, half_plane, min_damping
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.files.vessel_spec import load_vessel

from lmi_reference import generic_plants

ROOT = Path(__file__).resolve().parents[1]


def _cs2():
    v = load_vessel(str(ROOT / "specs/vessels/cybership2.yaml"))
    filt = AccelerationFilter.lowpass(0.5, [0, 1])
    w = {"xi_x": 0.01, "xi_y": 0.01, "xi_psi": 0.01, "x": 1.0, "y": 1.0, "psi": 1.0,
         "tau_surge": 0.05, "tau_sway": 0.05, "tau_yaw": 0.05}
    dp = dp_plant(v.M, v.D, filt, v.G, {"w_surge": 1.0, "w_sway": 1.0, "w_yaw": 1.0}, w)
    goals = DesignGoals("hinf", region=(half_plane(0.02), min_damping(0.5), disk(10.0)),
                        rmax_rad_s=float(np.deg2rad(600.0)))
    return dp.plant, goals


def test_signature_of_the_dp_plant_is_port_starboard():
    p, _ = _cs2()
    sig = mirror_signature(p)
    assert sig is not None
    s = sig.x * sig.x[0]
    assert s.tolist() == [1, -1, -1] * 3 + [1, -1]          # x/u/surge +, y/psi/v/r/sway -
    assert (sig.u * sig.x[0]).tolist() == [1, -1, -1]
    assert mirror_signature(generic_plants()["random4"]) is None


@pytest.fixture(scope="module")
def cs2_results():
    p, goals = _cs2()
    out = {}
    for key, kw in (("reduced", {}), ("full", {"symmetry": False}), ("cvxpy", {"direct": False})):
        out[key] = LmiSynthesiser(p, goals, independent=(key == "reduced"), **kw).solve()
    return p, out


def test_reduction_is_exact_and_matches_cvxpy(cs2_results):
    p, out = cs2_results
    g = {k: r.hinf_bound for k, r in out.items()}
    assert abs(g["reduced"] / g["full"] - 1) < 1e-5, g
    assert abs(g["reduced"] / g["cvxpy"] - 1) < 1e-5, g
    assert out["reduced"].attempts[0].interface == "direct"
    assert out["cvxpy"].attempts[0].interface == "cvxpy"
    assert out["reduced"].status == "certified"


def test_reduced_gain_keeps_the_symmetry_exactly(cs2_results):
    p, out = cs2_results
    sig = mirror_signature(p)
    K = out["reduced"].K
    assert np.array_equal(sig.u[:, None] * K * sig.x[None, :], K)
    Acl = p.A - p.B_u @ K
    assert np.array_equal(sig.x[:, None] * Acl * sig.x[None, :], Acl)   # what RmaxSolver's mirror needs
    assert out["reduced"].certificate.rmax.rmax_deg_s >= 600.0


@pytest.mark.parametrize("obj", ["hinf", "h2"])
def test_direct_matches_cvxpy_without_symmetry(obj):
    p = generic_plants()["unstable6"]
    goals = DesignGoals(obj, region=(half_plane(0.1), disk(50.0)))
    a = LmiSynthesiser(p, goals, independent=False, central=False).solve()
    b = LmiSynthesiser(p, goals, independent=False, direct=False, central=False).solve()
    assert a.attempts[0].interface == "direct" and b.attempts[0].interface == "cvxpy"
    assert abs(a.objective_value / b.objective_value - 1) < 1e-3   # the acceptance tolerance of the optimality tests
