"""H-inf with a pole region by the central Riccati family (dpdesign.control.lmi.central): the lowest
member of the game Riccati equation's central controllers K(g) with its poles in the region, certified
on its closed loop (a Lyapunov matrix per region piece, the bounded-real Riccati solution), checked here
independently: numpy eigenvalues for the region, a dense frequency sweep for the norm, an independent
scipy gamma-iteration (tests/lmi_reference.py) for the optimum below it, and the common-X LMIs
(Clarabel) for the level they certify on the same problem."""

import numpy as np
import pytest
import scipy.linalg as sla
from shipped import nominal_vessel

from dpdesign.certify.norms import hinf_sweep
from dpdesign.control.lmi import central, riccati
from dpdesign.control.lmi.central import CentralOutcome
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import random_plant
from dpdesign.control.lmi.regions import disk, half_plane
from dpdesign.control.lmi.synthesis import LmiSynthesiser

from lmi_reference import hinf_riccati_optimum

REGION = (half_plane(0.05), disk(5.0))


def _in_region(p, K):
    poles = np.linalg.eigvals(p.A - p.B_u @ K)
    return bool(np.max(poles.real) < -0.05 and np.max(np.abs(poles)) < 5.0)


def _check_certified(p, res):
    assert res.certificate.ok and _in_region(p, res.K)
    own = {k: c for k, c in res.lmi_checks.items() if "(own X)" in k}
    assert len(own) == 4 and all(c.ok for c in own.values())
    assert res.lmi_checks["hinf_closed_loop_brl"].ok and res.lmi_checks["hinf_closed_loop_P_positive"].ok
    swept, _ = hinf_sweep(p.A - p.B_u @ res.K, p.B_w, p.C_z - p.D_zu @ res.K)
    assert swept <= res.hinf_bound <= res.certificate.hinf_achieved * (1 + 2e-4)
    ref = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    assert ref < res.hinf_bound and res.single_objective_optimum == pytest.approx(ref, rel=1e-6)


def test_at_40_states_the_central_member_is_the_design_and_the_lmis_do_not_run():
    """Issue 14 item 3 at 40 states (H-inf + half-plane 0.05 + disk 5): one attempt, the central family,
    well under a second of Riccati equations instead of a ~40 s interior-point solve."""
    p = random_plant(40)
    assert p.n >= central.CENTRAL_STATES
    res = LmiSynthesiser(p, DesignGoals("hinf", region=REGION)).solve()
    assert res.solver == "riccati-central" and len(res.attempts) == 1
    assert res.attempts[0].status == CentralOutcome.CERTIFIED and "region active" in res.attempts[0].note
    _check_certified(p, res)


def test_the_search_returns_the_lowest_member_in_the_region():
    """The bisection's claim, re-checked: the member at the returned level is in the region and achieves
    less than its level (the game Riccati equation's guarantee); the member a bracket's width below is
    not in the region."""
    p = random_plant(20)
    br = riccati.gamma_bracket(p)
    d = central.search(p, REGION, br)
    assert d is not None and d.region_active and d.level > d.optimum
    assert _in_region(p, d.K)
    swept, _ = hinf_sweep(p.A - p.B_u @ d.K, p.B_w, p.C_z - p.D_zu @ d.K)
    assert swept < d.level
    # the central gain there from scipy's own Riccati solver (QZ of the extended pencil), not the
    # search's Hamiltonian Schur form
    g = d.optimum * (1.0 + d.excess / (1.0 + 2 * central.EXCESS_RTOL))
    R, N, nw = p.D_zu.T @ p.D_zu, p.C_z.T @ p.D_zu, p.B_w.shape[1]
    P = sla.solve_continuous_are(p.A, np.hstack([p.B_u, p.B_w]), p.C_z.T @ p.C_z,
                                 sla.block_diag(R, -g * g * np.eye(nw)), s=np.hstack([N, np.zeros((p.n, nw))]))
    below = np.linalg.solve(R, p.B_u.T @ P + N.T)
    assert np.max(np.linalg.eigvals(p.A - p.B_u @ below).real) < 0 and not _in_region(p, below)


@pytest.mark.slow      # 17 s (a 20-state LMI synthesis with its second stage): CI's slow tier runs it
def test_below_40_states_the_lower_of_the_central_member_and_the_lmis_is_the_design():
    """At 20 states both run; the common-X LMIs (Clarabel, the same problem alone) certify a higher level
    here, so the central member stands and its note gives the LMI level."""
    p = random_plant(20)
    goals = DesignGoals("hinf", region=REGION)
    lmi = LmiSynthesiser(p, goals, central=False).solve()
    assert lmi.solver == "CLARABEL" and lmi.certificate.ok
    res = LmiSynthesiser(p, goals).solve()
    assert res.solver == "riccati-central" and res.hinf_bound < lmi.hinf_bound
    assert f"{lmi.hinf_bound:.8g}" in res.note
    # the central member, the LMIs' level search and their second stage (dpdesign/control/lmi/unique.py)
    assert [a.solver for a in res.attempts] == ["riccati-central", "CLARABEL", "CLARABEL"]
    assert res.attempts[-1].note.startswith("second stage")
    _check_certified(p, res)


def test_no_member_in_the_region_falls_back_to_the_lmis():
    """A tighter region (decay 0.5, disk 3) that no central member meets on this plant (the members tend to
    the LQR gain; the slowest pole of every member decays at 0.26-0.28 rad/s here): the attempt says so, and the LMIs
    give the design."""
    p = random_plant(10, 0)
    region = (half_plane(0.5), disk(3.0))
    res = LmiSynthesiser(p, DesignGoals("hinf", region=region)).solve()
    assert res.attempts[0].solver == "riccati-central" and res.attempts[0].status == CentralOutcome.NO_MEMBER
    assert res.solver == "CLARABEL" and res.certificate.ok
    poles = np.linalg.eigvals(p.A - p.B_u @ res.K)
    assert np.max(poles.real) < -0.5 and np.max(np.abs(poles)) < 3.0


def test_a_gain_bound_moves_the_member_up_the_family():
    """design.max_gain: members with ||K||_2 above it are rejected, so the design is a member at a higher
    level with a smaller gain, still certified, and the bound is stated."""
    p = random_plant(40)
    free = LmiSynthesiser(p, DesignGoals("hinf", region=REGION)).solve()
    kmax = 0.5 * free.gain_norm
    res = LmiSynthesiser(p, DesignGoals("hinf", region=REGION, max_gain=kmax)).solve()
    assert res.solver == "riccati-central" and res.gain_norm <= kmax
    assert res.gain_bound is not None and res.gain_bound.value == kmax
    assert res.hinf_bound > free.hinf_bound
    _check_certified(p, res)


def test_the_gain_file_records_the_central_attempt(tmp_path):
    """A Cybership II H-inf design with a half-plane and a disk only (no sector, no r_max): below 40
    states both methods run; the gain file's attempts list the central family first with its outcome,
    and the design kept is the lower certified level of the two."""
    import yaml

    from dpdesign.pipeline.synth import synthesise_file

    root = __import__("pathlib").Path(__file__).resolve().parents[1]
    doc = yaml.safe_load((root / "specs/controllers/cs2-lmi-hinf-rmax.yaml").read_text())
    doc["name"] = "cs2-central"
    doc["vessel"] = str(nominal_vessel(tmp_path / "vessels"))     # no loading set: no robust analysis
    doc["design"] = {"objective": "hinf", "region": [{"type": "half-plane", "decay_rate_rad_s": 0.001},
                                                     {"type": "disk", "radius_rad_s": 100.0}]}
    spec = tmp_path / "cs2-central.yaml"
    spec.write_text(yaml.safe_dump(doc))
    out = synthesise_file(spec)
    attempts = out.document["lmi"]["solver"]["attempts"]
    assert attempts[0]["solver"] == "riccati-central" and attempts[0]["status"] == CentralOutcome.CERTIFIED
    assert attempts[1]["solver"] == "CLARABEL"
    r = out.result
    assert r.certificate.ok and out.document["lmi"]["solver"]["name"] == r.solver
    other = "the central Riccati family certified" if r.solver == "CLARABEL" else "the common-X LMIs certified"
    assert other in r.note


def test_the_search_respects_the_time_budget():
    """design.time_limit_s: the central search checks the budget before each Riccati equation, so a budget
    spent before any member is certified ends in TimeLimitError (exit 5), never in a design or a claim of
    numerical trouble."""
    from dpdesign.core.errors import TimeLimitError

    with pytest.raises(TimeLimitError) as exc:
        LmiSynthesiser(random_plant(40), DesignGoals("hinf", region=REGION, time_limit_s=1e-9)).solve()
    assert exc.value.exit_code == 5
