"""The parameter-dependent robust state-feedback synthesis (dpdesign/control/lmi/pdl_synthesis.py):
the dilation identity N M N^T = Phi its theorem rests on (the sign check), the one-vertex level
between the Riccati optimum (tests/lmi_reference.py, an independent method) and the nominal LMI
optimum of the same goals, a random polytope's bound against the common-X synthesis, the
Hamiltonian norms at the vertices and inside the hull (evidence), and the goals it refuses."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dpdesign.certify.norms import hinf_hamiltonian
from dpdesign.control.lmi.objectives import DesignGoals, brl_matrix, region_matrix
from dpdesign.control.lmi.pdl_synthesis import (
    PdlOutcome,
    PdlScope,
    dilated_brl,
    dilated_region,
    dilated_stability,
    pdl_lmi_synthesis,
)
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import disk, half_plane, min_damping
from dpdesign.control.lmi.robust_synthesis import hull_plant, robust_lmi_synthesis
from dpdesign.core.errors import SpecError
from tests.lmi_reference import hinf_riccati_optimum


def _random_plant(rng, n=4, m=2, nw=2, A0=None, B0=None) -> LtiPlant:
    A = rng.standard_normal((n, n)) if A0 is None else A0 + 0.3 * rng.standard_normal((n, n))
    B = rng.standard_normal((n, m)) if B0 is None else B0 + 0.1 * rng.standard_normal((n, m))
    E = np.eye(n)[:, :nw]
    C = np.vstack([np.eye(n), np.zeros((m, n))])
    D = np.vstack([np.zeros((n, m)), 0.5 * np.eye(m)])
    return LtiPlant(A=A, B_w=E, B_u=B, C_z=C, D_zu=D, D_zw=np.zeros((n + m, nw)))


def test_dilation_identity_gives_the_dual_brl_and_the_region_lmi():
    """N M N^T with N = [I, E] is the dual bounded-real matrix (5.31) / region matrix (5.37) at
    X and the closed loop of K = -Y G^-1, for arbitrary (X, G, Y, a): the theorem's algebra, signs included."""
    rng = np.random.default_rng(5)
    p = _random_plant(rng)
    n = p.n
    X = rng.standard_normal((n, n))
    X = X @ X.T + n * np.eye(n)
    G = rng.standard_normal((n, n)) + 3 * np.eye(n)
    Y = rng.standard_normal((p.m, n))
    g, a = 1.7, 0.37
    K = -Y @ np.linalg.inv(G)
    Acl, Ccl = p.A - p.B_u @ K, p.C_z - p.D_zu @ K
    Yx = -K @ X                                   # the common-X variable of the same gain at X
    nw, nz = p.B_w.shape[1], p.C_z.shape[0]
    E = np.vstack([Acl, np.zeros((nw, n)), Ccl])
    N = np.hstack([np.eye(n + nw + nz), E])
    M = dilated_brl(p, X, G, Y, g, a)
    np.testing.assert_allclose(N @ M @ N.T, brl_matrix(p, X, Yx, g), atol=1e-10)
    for piece in (half_plane(0.3), min_damping(0.5)):
        k = piece.order
        Nr = np.hstack([np.eye(k * n), np.kron(piece.beta, Acl)])
        np.testing.assert_allclose(Nr @ dilated_region(piece, p, X, G, Y, a) @ Nr.T,
                                   region_matrix(piece, p, X, Yx), atol=1e-10)
    Ns = np.hstack([np.eye(n), Acl])
    np.testing.assert_allclose(Ns @ dilated_stability(p.A @ G + p.B_u @ Y, X, G, a) @ Ns.T,
                               Acl @ X + X @ Acl.T, atol=1e-10)
    # the disk form: with G = X it is the common-X disk LMI (5.37) itself
    dk = disk(4.0, 0.5)
    np.testing.assert_allclose(dilated_region(dk, p, X, X, Yx, a), region_matrix(dk, p, X, Yx), atol=1e-10)


def test_one_vertex_level_between_the_riccati_optimum_and_the_nominal_lmi_optimum():
    """At a one-vertex set the dilated level is not below the unconstrained state-feedback H-inf
    optimum (game Riccati bisection, tests/lmi_reference.py) and at most the nominal LMI optimum of
    the same goals (robust_lmi_synthesis with no further vertex, the common-X problem at one plant)
    plus the O(a) of the dilation's smallest grid point."""
    rng = np.random.default_rng(11)
    p = _random_plant(rng)
    goals = DesignGoals("hinf", region=(half_plane(0.1), disk(30.0)))
    pdl = pdl_lmi_synthesis(p, [], [], goals)
    nom = robust_lmi_synthesis(p, [], [], goals)
    opt = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    assert pdl.outcome is PdlOutcome.CERTIFIED
    assert pdl.hinf_bound >= opt * (1 - 1e-6)
    assert nom.hinf_bound is not None and pdl.hinf_bound <= nom.hinf_bound * (1 + 1e-2)
    assert pdl.worst_hinf_achieved[0] <= pdl.hinf_bound


@pytest.mark.parametrize("scope", [PdlScope.HINF, PdlScope.ALL])
def test_random_polytope_bound_holds_at_vertices_and_inside(scope):
    """Three random vertex plants: the dilated bound is at most the common-X bound (up to the O(a) of
    the grid), every vertex's Hamiltonian H-inf norm of the one K is at most it, and so is that of
    ten seeded random plants of the hull (evidence for the hull theorem), in both scopes."""
    rng = np.random.default_rng(3)
    base = _random_plant(rng)
    verts = [_random_plant(rng, A0=base.A, B0=base.B_u) for _ in range(2)]
    goals = DesignGoals("hinf", region=(half_plane(0.05), disk(30.0)))
    pdl = pdl_lmi_synthesis(base, verts, ["v1", "v2"], goals, scope=scope)
    com = robust_lmi_synthesis(base, verts, ["v1", "v2"], goals)
    assert pdl.ok and com.hinf_bound is not None
    assert pdl.hinf_bound <= com.hinf_bound * (1 + 1e-2)
    plants = [base] + verts
    for p in plants:
        cl = p.closed_loop(pdl.K)
        assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= pdl.hinf_bound
    for _ in range(10):
        p = hull_plant(plants, rng.dirichlet(np.ones(3)))
        cl = p.closed_loop(pdl.K)
        assert np.max(np.linalg.eigvals(cl["A"]).real) < -0.05
        assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= pdl.hinf_bound


@pytest.mark.parametrize("goals,key", [(DesignGoals("h2"), "design.objective"),
                                       (DesignGoals("hinf", h2_bound=1.0), "design.h2_bound"),
                                       (DesignGoals("hinf", max_gain=10.0), "design.max_gain")])
def test_goals_out_of_scope_are_refused_naming_the_key(goals, key):
    p = _random_plant(np.random.default_rng(1))
    with pytest.raises(SpecError) as exc:
        pdl_lmi_synthesis(p, [], [], goals)
    assert exc.value.key == key and key in str(exc.value)


def _spec_copy(tmp_path, robust: str, objective: str = "hinf"):
    import shutil
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "specs"
    (tmp_path / "controllers").mkdir(parents=True)
    (tmp_path / "vessels").mkdir()
    shutil.copy(root / "vessels" / "cybership2.yaml", tmp_path / "vessels" / "cybership2.yaml")
    text = (root / "controllers" / "cs2-lmi-robust.yaml").read_text()
    text = text.replace("robust: true ", f"robust: {robust} ").replace("objective: hinf", f"objective: {objective}")
    if objective == "h2":
        text = text.replace("performance:\n", "performance:\n  h2: {x: 1.0, y: 1.0, psi: 1.0}\n")
    path = tmp_path / "controllers" / "cs2-lmi-robust.yaml"
    path.write_text(text)
    return path


def test_spec_opts_in_with_robust_parameter_dependent_and_true_stays_common_x(tmp_path):
    """``design.robust: parameter_dependent`` selects the dilated synthesis; the shipped ``true`` stays
    the common X; a goal out of its scope is refused at parse time naming the key."""
    from dpdesign.files.specs import read_spec

    assert read_spec(_spec_copy(tmp_path / "a", "true")).robust_lyapunov == "common"
    spec = read_spec(_spec_copy(tmp_path / "b", "parameter_dependent"))
    assert spec.robust and spec.robust_lyapunov == "parameter_dependent"
    with pytest.raises(SpecError) as exc:
        read_spec(_spec_copy(tmp_path / "c", "parameter_dependent", "h2"))
    assert "design.objective" in str(exc.value.key)
    with pytest.raises(SpecError) as exc:
        read_spec(_spec_copy(tmp_path / "d", "pdl"))
    assert "design.robust" in str(exc.value.key)


@pytest.mark.slow
def test_shipped_set_parameter_dependent_synth_end_to_end(tmp_path):
    """``dpdesign synth`` of cs2-lmi-robust with ``robust: parameter_dependent`` (about a minute): the
    gain file records the dilated synthesis, every vertex certificate passes, the bound is at most
    the common-X bound of tests/golden/cs2-lmi-robust.gains.yaml up to the grid's O(a), and one P
    proves r_max >= 600 deg/s over the set."""
    import yaml
    from typer.testing import CliRunner

    from dpdesign.cli import app

    spec = _spec_copy(tmp_path / "s", "parameter_dependent")
    res = CliRunner().invoke(app, ["-q", "synth", str(spec), "-o", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    rs = yaml.safe_load((tmp_path / "out" / "cs2-lmi-robust.gains.yaml").read_text())["lmi"]["robust_synthesis"]
    golden = yaml.safe_load((Path(__file__).resolve().parent / "golden" / "cs2-lmi-robust.gains.yaml").read_text())
    assert rs["ok"] and rs["parameter_dependent"]["outcome"] == "certified"
    assert rs["hinf_bound"] <= golden["lmi"]["robust_synthesis"]["hinf_bound"] * (1 + 1e-4)
    assert rs["worst_hinf_achieved"] <= rs["hinf_bound"] and rs["robust_rmax_deg_s"] >= 600.0
