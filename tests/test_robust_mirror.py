"""The mirror (port-starboard) symmetry in the robust syntheses (dpdesign/control/lmi/robust_synthesis.py,
pdl_synthesis.py): when every vertex plant has the same +/-1 signature J (J A J = A, J B_u J_u = B_u, ...),
the mirror image (J X J, J_u Y J) of a feasible point is feasible, so the average (exact zeros where
the signatures differ) is feasible with the same level (the argument of dpdesign/control/lmi/conic.py's
docstring, applied at every vertex).  Checked: the gain is exactly symmetric (J_u K J = K, bit for bit);
the level equals the one of the same LMIs posed without the symmetry (the plants' mirror broken by a
1e-9 coupling, which moves the optimum by far less than the comparison's tolerance), an independent
solve; the Hamiltonian norm at every vertex is at most it; a set whose vertices differ in signature
gets no symmetrisation.  And the shipped cs2-lmi-robust gain file: its closed loop at every loading
vertex keeps J A J = A exactly, which is what lets the robust r_max certificates use the reduction
(dpdesign/certify/robust.py checks the identity before using it)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dpdesign.certify.norms import h2, hinf_hamiltonian
from dpdesign.control.lmi.conic import common_mirror_signature
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.pdl_synthesis import pdl_lmi_synthesis
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import disk, half_plane
from dpdesign.control.lmi.robust_synthesis import robust_lmi_synthesis
from dpdesign.control.robust import loop_at
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.vessel_spec import load_vessel

ROOT = Path(__file__).resolve().parents[1]
JX = np.array([1.0, 1.0, -1.0, -1.0])          # states: two even, two odd
JU = np.array([1.0, -1.0])                     # inputs: one of each


def _mask(J1, J2):
    return np.outer(J1, J2) > 0


def _plant(rng, couple: float = 0.0) -> LtiPlant:
    """A random 4-state plant with the signatures JX (states), JU (inputs), JX (disturbances) and
    [JX, JU] (outputs); ``couple``: a coupling of opposite signatures that breaks the mirror."""
    A = np.where(_mask(JX, JX), rng.standard_normal((4, 4)), 0.0)
    A[0, 2] = couple
    B = np.where(_mask(JX, JU), rng.standard_normal((4, 2)) + 1.0, 0.0)
    C = np.vstack([np.eye(4), np.zeros((2, 4))])
    D = np.vstack([np.zeros((4, 2)), 0.5 * np.eye(2)])
    return LtiPlant(A=A, B_w=np.eye(4), B_u=B, C_z=C, D_zu=D, D_zw=np.zeros((6, 4)))


def _set(couple: float = 0.0):
    rng = np.random.default_rng(7)
    base = _plant(rng)
    verts = []
    for _ in range(2):
        p = _plant(rng)
        verts.append(LtiPlant(A=base.A + 0.3 * p.A, B_w=base.B_w, B_u=base.B_u + 0.1 * p.B_u, C_z=base.C_z,
                              D_zu=base.D_zu, D_zw=base.D_zw))
    if couple:
        v = verts[1]
        A = v.A.copy()
        A[0, 2] = couple
        verts[1] = LtiPlant(A=A, B_w=v.B_w, B_u=v.B_u, C_z=v.C_z, D_zu=v.D_zu, D_zw=v.D_zw)
    return base, verts


GOALS = DesignGoals("hinf", region=(half_plane(0.05), disk(30.0)))


def test_signature_is_found_only_when_every_vertex_shares_it():
    base, verts = _set()
    sig = common_mirror_signature([base] + verts)
    assert sig is not None
    assert np.array_equal(sig.x * sig.x[0], JX) and np.array_equal(sig.u * sig.x[0], JU)
    broken = _set(couple=1e-9)
    assert common_mirror_signature([broken[0]] + broken[1]) is None


@pytest.mark.parametrize("objective", ["hinf", "h2"])
def test_common_x_gain_is_exactly_symmetric_and_loses_nothing(objective):
    """H-inf (its second stage's unique minimiser is symmetric anyway) and H2 (no second stage: the
    first-stage point is the design, symmetric only by the averaging)."""
    goals = DesignGoals(objective, region=GOALS.region)
    base, verts = _set()
    res = robust_lmi_synthesis(base, verts, ["v1", "v2"], goals)
    K = res.result.K
    assert res.ok and np.array_equal(np.where(_mask(JU, JX), K, 0.0), K)      # J_u K J = K, exact zeros
    assert np.count_nonzero(K) == int(_mask(JU, JX).sum())                     # and only those
    # the same LMIs without the symmetry (mirror broken by 1e-9 at one vertex): the same optimum
    bb, bv = _set(couple=1e-9)
    assert common_mirror_signature([bb] + bv) is None       # posed and solved without the restriction
    ref = robust_lmi_synthesis(bb, bv, ["v1", "v2"], goals)
    bound, ref_bound = (res.hinf_bound, ref.hinf_bound) if objective == "hinf" else (res.h2_bound, ref.h2_bound)
    assert bound is not None and bound == pytest.approx(ref_bound, rel=2e-3)
    for p in [base] + verts:
        cl = p.closed_loop(K)
        if objective == "hinf":
            assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= bound
        else:
            assert h2(cl["A"], cl["B"], cl["C2"]) <= bound


def test_parameter_dependent_gain_is_exactly_symmetric():
    base, verts = _set()
    pdl = pdl_lmi_synthesis(base, verts, ["v1", "v2"], GOALS)
    assert pdl.ok and np.array_equal(np.where(_mask(JU, JX), pdl.K, 0.0), pdl.K)
    for p in [base] + verts:
        cl = p.closed_loop(pdl.K)
        assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= pdl.hinf_bound


def test_shipped_robust_design_keeps_the_mirror_at_every_loading_vertex():
    g = load_gain_file(ROOT / "tests" / "golden" / "cs2-lmi-robust.gains.yaml")
    loading = load_vessel(ROOT / "specs" / "vessels" / "cybership2.yaml").loading
    assert loading is not None
    for v in loading.vertices:
        cl = loop_at(v, g.Ki, g.Kp, g.Kd, g.Ka, g.filter, g.G)
        J = cl.mirror
        assert J is not None
        assert np.array_equal(J[:, None] * cl.A * J[None, :], cl.A), v.name
