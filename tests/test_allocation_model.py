"""Actuator model (7.1)-(7.13), domains (Fig. 7.4), equicost line (7.41)-(7.44),
inscribed sector: closed forms from the thesis equations and Appendix E."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dpdesign.allocation.actuators import actuator_model, sector_domain
from dpdesign.allocation.force import AllocationSettings, SectorAllocator
from dpdesign.allocation.mapping import inscribed_sector_deg
from dpdesign.core.errors import SpecError
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]
CS2 = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml")
STERN = load_vessel(ROOT / "tests" / "data" / "vessel_stern_tunnel.yaml")


def test_extended_thrust_matrix_cs2():
    m = actuator_model(CS2)
    # (7.11)-(7.12) with r_1 = (-0.54, -0.075), r_2 = (-0.54, 0.075), r_3 = (1.14, 0) (E.9)-(E.11)
    B = np.array([[1, 0, 1, 0, 0], [0, 1, 0, 1, 1], [0.075, -0.54, -0.075, -0.54, 1.14]])
    np.testing.assert_allclose(m.B, B, atol=1e-15)
    # F_kmax = k_Tp w_max^2 (7.2), (E.5): 3.74e-3 * 20^2, 1.84e-4 * 60^2
    np.testing.assert_allclose(m.F_max_N, [1.496, 1.496, 0.6624], rtol=1e-14)
    np.testing.assert_allclose(m.A, B * [1.496, 1.496, 1.496, 1.496, 0.6624], rtol=1e-14)
    assert m.labels == ("port.x", "port.y", "starboard.x", "starboard.y", "bow")


def test_domain_membership_fig_7_4():
    m = actuator_model(CS2)
    a = np.deg2rad(20)
    sym = sector_domain(m, 0, a, "symmetric", (0.0, 0.0))
    pts = np.array([[1, 0], [np.cos(a), np.sin(a)], [1, np.tan(a) * 1.01], [-1, 0], [-1, 1e-3], [1, -0.3], [0, 0]])
    assert sym.contains(pts, 1e-12).tolist() == [True, True, False, True, False, True, True]
    inward_port = sector_domain(m, 0, a, "inward", (0.0, 0.0))  # port: lateral force to port (y < 0), 7.4.2
    assert inward_port.contains(np.array([[1, -0.3], [1, 0.3]]), 1e-12).tolist() == [True, False]
    inward_stbd = sector_domain(m, 1, a, "inward", (0.0, 0.0))
    assert inward_stbd.contains(np.array([[1, -0.3], [1, 0.3]]), 1e-12).tolist() == [False, True]
    # anti-chattering offset (7.34): the sector apex moves to r_o = 1.5 mN / F_max along x
    off = sector_domain(m, 0, a, "symmetric", (0.0015, 0.0))
    np.testing.assert_allclose(off.r_o, [0.0015 / 1.496, 0.0])
    assert not off.contains(np.array([[0.0, 0.0005]]), 0.0)[0]


def test_equicost_line_equal_costs_7_41():
    cfg = SectorAllocator(actuator_model(STERN), AllocationSettings(layout="symmetric"),
                          {0: np.deg2rad(25), 1: np.deg2rad(25)}).configs[0]
    Wi = cfg.W_inv
    for reg in cfg.regions:
        el = reg.e_l
        J = [((np.array([-a[1], a[0]]) @ el) ** 2) / (np.array([-a[1], a[0]]) @ Wi @ np.array([-a[1], a[0]]))
             for a in (reg.a1, reg.a2)]
        assert J[0] == pytest.approx(J[1], rel=1e-12)
        # e_l lies strictly between a1 and a2 (7.44, "the one lying in the sector")
        M = np.column_stack([reg.a1, reg.a2])
        assert np.all(np.linalg.solve(M, el) > 0)


def test_inscribed_sector_closed_form():
    # at omega -> 0 the corrections (1 + k w) -> 1 and beta rises up to delta_max = 35 deg:
    # tan beta = C_L / (1 - C_D) with (D.45)-(D.46)
    d = np.deg2rad(35.0)
    CL, CD = 0.927 * d - 0.557 * d * d, 0.079 * d + 0.615 * d * d
    assert inscribed_sector_deg(CS2.thrusters[0]) == pytest.approx(np.rad2deg(np.arctan2(CL, 1 - CD)), abs=1e-6)
    with pytest.raises(ValueError):
        inscribed_sector_deg(CS2.thrusters[2])


def test_null_space_dimensions():
    # CS2 with one rudder fixed at zero (7.4.2): n = 4, dim N(A) = 1; the stern-tunnel vessel: 2
    a = {0: 0.4, 1: 0.4}
    assert [(c.null_dim, c.rank) for c in SectorAllocator(actuator_model(CS2), AllocationSettings(), a).configs] \
        == [(1, 1), (1, 1)]
    assert [(c.null_dim, c.rank) for c in SectorAllocator(actuator_model(STERN), AllocationSettings(), a).configs] \
        == [(2, 2), (2, 2)]


def test_argument_errors():
    m = actuator_model(CS2)
    with pytest.raises(ValueError):
        sector_domain(m, 2, 0.3, "symmetric", (0, 0))      # bow has no rudder
    with pytest.raises(ValueError):
        sector_domain(m, 0, np.pi / 2, "symmetric", (0, 0))
    with pytest.raises(ValueError):
        sector_domain(m, 0, 0.3, "outward", (0, 0))
    for bad in (dict(alpha_max_deg=95), dict(layout="x"), dict(r_o_N=(-1.0, 0.0)), dict(r_o_N=(0.0, 1.0)),
                dict(gamma_r=0.0), dict(gamma_r=1.0), dict(weighting="cubic")):
        with pytest.raises(ValueError):
            AllocationSettings(**bad)
    with pytest.raises(ValueError):
        SectorAllocator(m, AllocationSettings(rudders=("bow",)), {0: 0.3, 1: 0.3})
    nolimit = replace(CS2, thrusters=(replace(CS2.thrusters[0], max_shaft_speed_hz=float("inf")),) + CS2.thrusters[1:])
    with pytest.raises(SpecError, match="max_shaft_speed_hz"):
        actuator_model(nolimit)
    with pytest.raises(SpecError, match="rank"):
        actuator_model(replace(CS2, thrusters=(CS2.thrusters[2],)))
    with pytest.raises(SpecError):
        actuator_model(replace(CS2, thrusters=()))
