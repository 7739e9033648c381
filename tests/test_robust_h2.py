"""Robust H2 over a set of plants (dpdesign/control/lmi/robust_synthesis.py): the H2 LMIs (5.33) at
every vertex with one (X, Y, Z) give a guaranteed cost, ||T_zw||_2 <= sqrt(trace Z) for every plant of
the convex hull (quadratic guaranteed cost, Boyd, El Ghaoui, Feron & Balakrishnan 1994).

The reference numbers are computed here independently of the synthesis: the H2 state-feedback
optimum from the algebraic Riccati equation (LQ theory: with P the stabilising solution of
A^T P + P A - (P B_u + C^T D) (D^T D)^-1 (B_u^T P + D^T C) + C^T C = 0, min_K ||T_zw||_2^2 =
trace(B_w^T P B_w); Zhou, Doyle & Glover 1996, ch. 14) and the closed-loop H2 norm from the
controllability Gramian (scipy's Lyapunov solver: ||T||_2^2 = trace(C W C^T), A W + W A^T + B B^T = 0).
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import scipy.linalg as sla
import yaml
from shipped import SPECS
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant, dp_plant, random_plant
from dpdesign.control.lmi.robust_synthesis import robust_lmi_synthesis
from dpdesign.control.lmi.unique import Uniqueness
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.specs import read_spec
from dpdesign.modelling.loading import interior_points

run = CliRunner().invoke


def lq_h2_optimum(p: LtiPlant) -> float:
    """min over stabilising K of ||T_zw||_2 for u = -K x (Riccati; see the module docstring)."""
    C, D = p.h2_C, p.h2_D
    P = sla.solve_continuous_are(p.A, p.B_u, C.T @ C, D.T @ D, s=C.T @ D)
    return float(np.sqrt(np.trace(p.B_w.T @ P @ p.B_w)))


def gramian_h2(A: np.ndarray, B: np.ndarray, C: np.ndarray) -> float:
    """||C (sI - A)^-1 B||_2 from the controllability Gramian (A Hurwitz, asserted)."""
    assert np.max(np.linalg.eigvals(A).real) < 0
    W = sla.solve_continuous_lyapunov(A, -B @ B.T)
    return float(np.sqrt(np.trace(C @ W @ C.T)))


def closed_h2(p: LtiPlant, K: np.ndarray) -> float:
    return gramian_h2(p.A - p.B_u @ K, p.B_w, p.h2_C - p.h2_D @ K)


def perturbed(p: LtiPlant, rng, size_a: float, size_b: float) -> LtiPlant:
    """``p`` with A and B_w perturbed (B_w enters the H2 Lyapunov LMI quadratically: the hull claim
    rests on the matrix convexity of B -> B B^T, exercised here)."""
    return LtiPlant(p.A + size_a * rng.standard_normal(p.A.shape), p.B_w + size_b * rng.standard_normal(p.B_w.shape),
                    p.B_u, p.C_z, p.D_zu, p.D_zw)


def combination(plants: list[LtiPlant], w: np.ndarray) -> LtiPlant:
    """sum_i w_i P_i, formed here (not by the module under test)."""
    return LtiPlant(sum(wi * q.A for wi, q in zip(w, plants)), sum(wi * q.B_w for wi, q in zip(w, plants)),
                    sum(wi * q.B_u for wi, q in zip(w, plants)), sum(wi * q.C_z for wi, q in zip(w, plants)),
                    sum(wi * q.D_zu for wi, q in zip(w, plants)), sum(wi * q.D_zw for wi, q in zip(w, plants)))


@pytest.mark.parametrize("n,seed", [(4, 1), (6, 2)])
def test_one_vertex_set_gives_the_riccati_optimum(n, seed):
    """All vertices equal to the nominal plant: the guaranteed cost is the nominal H2 optimum."""
    p = random_plant(n, seed)
    ref = lq_h2_optimum(p)
    r = robust_lmi_synthesis(p, [p, p], ["copy 1", "copy 2"], DesignGoals("h2"))
    assert r.ok and r.hinf_bound is None
    assert r.h2_bound == pytest.approx(ref, rel=1e-4)
    assert r.h2_bound >= ref * (1 - 1e-9)                     # never below the optimum
    assert all(c.h2_achieved <= r.h2_bound for c in r.vertex_certificates)
    assert r.result.h2_bound == r.h2_bound and r.result.objective_value == r.h2_bound
    # no second stage for H2 (as in the nominal synthesis), and the result says so
    assert r.result.second_stage.uniqueness is Uniqueness.FIRST_STAGE
    assert "H-inf objective alone" in r.result.second_stage.reason


@pytest.mark.parametrize("n,vertices,seed", [(4, 2, 3), (5, 3, 4), (6, 4, 5)])
def test_guaranteed_bound_holds_at_the_vertices_and_inside_the_hull(n, vertices, seed):
    p = random_plant(n, seed)
    rng = np.random.default_rng(100 + seed)
    verts = [perturbed(p, rng, 0.15, 0.1) for _ in range(vertices - 1)]
    r = robust_lmi_synthesis(p, verts, [f"v{k}" for k in range(len(verts))], DesignGoals("h2"))
    assert r.ok
    K = r.result.K
    plants = [p] + verts
    norms = [closed_h2(q, K) for q in plants]
    assert max(norms) <= r.h2_bound
    assert np.allclose([c.h2_achieved for c in r.vertex_certificates], norms, rtol=1e-8)
    assert r.worst_h2_achieved[0] == pytest.approx(max(norms), rel=1e-8)
    for w in np.random.default_rng(7 + seed).dirichlet(np.ones(len(plants)), size=20):
        assert closed_h2(combination(plants, w), K) <= r.h2_bound
    # the robust cost is at least the best any single vertex could get alone
    assert r.h2_bound >= max(lq_h2_optimum(q) for q in plants) * (1 - 1e-6)
    doc = r.as_dict()
    assert doc["h2_bound"] == r.h2_bound and doc["interior_h2"]["ok"] and "hinf_bound" not in doc
    assert max(doc["vertex_h2_norms"]) <= doc["h2_bound"]


def test_mixed_robust_design_keeps_both_bounds_over_the_set():
    """objective: h2 with an hinf_bound (and hinf with an h2_bound): both hold at every vertex."""
    from dpdesign.certify.norms import hinf_hamiltonian

    p = random_plant(5, 6)
    rng = np.random.default_rng(6)
    verts = [perturbed(p, rng, 0.1, 0.05) for _ in range(2)]
    hinf_only = robust_lmi_synthesis(p, verts, ["a", "b"], DesignGoals("hinf"))
    h2_only = robust_lmi_synthesis(p, verts, ["a", "b"], DesignGoals("h2"))
    cap = 1.3 * hinf_only.hinf_bound
    r = robust_lmi_synthesis(p, verts, ["a", "b"], DesignGoals("h2", hinf_bound=cap))
    assert r.ok and r.hinf_bound <= cap and r.h2_bound >= h2_only.h2_bound * (1 - 1e-6)
    for q in [p] + verts:
        cl = q.closed_loop(r.result.K)
        assert hinf_hamiltonian(cl["A"], cl["B"], cl["C"], cl["D"]).value <= r.hinf_bound
        assert closed_h2(q, r.result.K) <= r.h2_bound
    cap2 = 1.2 * h2_only.h2_bound
    r2 = robust_lmi_synthesis(p, verts, ["a", "b"], DesignGoals("hinf", h2_bound=cap2))
    assert r2.ok and r2.h2_bound <= cap2 and r2.hinf_bound >= hinf_only.hinf_bound * (1 - 1e-6)
    assert max(closed_h2(q, r2.result.K) for q in [p] + verts) <= r2.h2_bound


def _check_spec_gain_file(spec_path, out) -> dict:
    """The gain file of a robust H2 spec: certified, the guaranteed bound recorded, and the H2 norm
    recomputed here at every vertex and at random loadings inside the set at most that bound."""
    from dpdesign.report.controllers import summarise

    res = run(app, ["-q", "synth", str(spec_path), "-o", str(out)])
    assert res.exit_code == 0, res.output
    gain_path = next(out.glob("*.gains.yaml"))
    doc = yaml.safe_load(gain_path.read_text())
    lmi = doc["lmi"]
    rs = lmi["robust_synthesis"]
    bound = rs["h2_bound"]
    assert lmi["objective"] == "h2" and lmi["status"] == "certified" and rs["ok"]
    assert lmi["bounds"]["h2"] == bound and lmi["objective_value"] == bound and lmi["bounds"]["hinf"] is None
    assert rs["interior_h2"]["ok"] and rs["interior_h2"]["max_h2"] <= bound
    assert lmi["second_stage"]["uniqueness"] == "first-stage"
    spec = read_spec(spec_path)
    g = load_gain_file(gain_path)
    K = np.hstack([g.Ki, g.Kp, g.Kd, g.Ka])
    ls = spec.vessel.loading
    w = spec.hinf_weights or spec.h2_weights
    vertex_norms = []
    for v in [None] + list(ls.vertices):
        M, D = (spec.vessel.M, spec.vessel.D) if v is None else (v.M, v.D)
        vertex_norms.append(closed_h2(dp_plant(M, D, spec.filter, spec.vessel.G, spec.disturbances, w, None).plant, K))
    assert max(vertex_norms) <= bound
    assert np.allclose(rs["vertex_h2_norms"], vertex_norms, rtol=1e-6)
    for v, _ in interior_points(ls, 10, seed=3):
        assert closed_h2(dp_plant(v.M, v.D, spec.filter, spec.vessel.G, spec.disturbances, w, None).plant, K) <= bound
    s = summarise(g, 0.0)                               # what the report's comparison table prints
    assert s.lmi_objective == "h2" and s.lmi_bound == bound
    return rs


def test_small_robust_h2_spec_synthesises_to_a_certified_gain_file(tmp_path):
    """Fast variant: Cybership II without acceleration feedback, a two-vertex loading set (mass +-10 %),
    H2 with a decay-rate region."""
    v = yaml.safe_load((SPECS / "vessels" / "cybership2.yaml").read_text())
    v["loading"] = {"ranges": {"mass": 0.1}}
    (tmp_path / "v.yaml").write_text(yaml.safe_dump(v))
    d = yaml.safe_load((SPECS / "controllers" / "cs2-lmi-robust.yaml").read_text())
    d.pop("acceleration_feedback")
    d.update(name="small-robust-h2", vessel=str(tmp_path / "v.yaml"),
             design={"objective": "h2", "robust": True, "region": [{"type": "half-plane", "decay_rate_rad_s": 0.02}]})
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(d))
    rs = _check_spec_gain_file(tmp_path / "c.yaml", tmp_path / "out")
    assert len(rs["vertices"]) == 3


@pytest.mark.slow       # about 50 s alone: nine plants with r_max (5.41) and three region pieces
def test_shipped_robust_spec_with_an_h2_objective(tmp_path):
    d = yaml.safe_load((SPECS / "controllers" / "cs2-lmi-robust.yaml").read_text())
    d["vessel"] = str((SPECS / "vessels" / "cybership2.yaml").resolve())
    d["name"] = "cs2-lmi-robust-h2"
    d["design"]["objective"] = "h2"
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(d))
    t0 = time.perf_counter()
    rs = _check_spec_gain_file(tmp_path / "c.yaml", tmp_path / "out")
    assert len(rs["vertices"]) == 9 and rs["robust_rmax_deg_s"] >= 600.0
    assert time.perf_counter() - t0 < 600.0


@pytest.mark.parametrize("objective", ["h2-robust", "energy-to-peak"])
def test_robust_with_another_objective_is_refused_naming_the_key(tmp_path, objective):
    d = yaml.safe_load((SPECS / "controllers" / "cs2-lmi-robust.yaml").read_text())
    d["vessel"] = str((SPECS / "vessels" / "cybership2.yaml").resolve())
    d["design"]["objective"] = objective
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(d))
    res = run(app, ["-q", "synth", str(tmp_path / "c.yaml"), "-o", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output
    assert "design.objective" in res.output and objective in res.output
    assert not (tmp_path / "out").exists()
