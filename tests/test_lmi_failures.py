"""Failure modes of the LMI synthesis: infeasible region, conflicting objectives, solver
error, ill-posed specs; each with its message and exit code (dpdesign/core/errors.py)."""

import re
from pathlib import Path

import numpy as np
import pytest
import yaml

import dpdesign.control.lmi.second_stage as second_stage
import dpdesign.control.lmi.synthesis as synthesis
from dpdesign.control.lmi.objectives import DesignGoals
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import disk, half_plane, min_damping
from dpdesign.control.lmi.synthesis import LmiSynthesiser
from dpdesign.core.errors import InfeasibleError, NumericalError, SpecError
from dpdesign.core.solvers import SolveOutcome
from dpdesign.pipeline.synth import synthesise_file

from lmi_reference import generic_plants, h2_riccati_optimum, hinf_riccati_optimum, rotation_plant

ROOT = Path(__file__).resolve().parents[1]


def _uncontrollable():
    """x2 is an uncontrollable stable mode at -0.1 (closed form: no K moves it)."""
    A = np.array([[1.0, 0.0], [0.0, -0.1]])
    B = np.array([[1.0], [0.0]])
    E = np.eye(2)
    C = np.array([[1.0, 1.0], [0.0, 0.0]])
    D = np.array([[0.0], [1.0]])
    return LtiPlant(A, E, B, C, D, np.zeros((2, 2)))


def test_infeasible_region_names_the_region_and_the_fixed_pole():
    with pytest.raises(InfeasibleError) as ei:
        LmiSynthesiser(_uncontrollable(), DesignGoals("hinf", region=(half_plane(1.0),))).solve()
    msg = ei.value.message
    assert ei.value.exit_code == 4
    assert "the pole region" in msg and "uncontrollable" in msg and "-0.1" in msg
    assert ei.value.diagnosis["conflicts"] == [["region"]]


def test_conflicting_objectives_reported_as_a_combination():
    p = generic_plants()["random4"]
    gi = hinf_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    g2 = h2_riccati_optimum(p.A, p.B_u, p.B_w, p.C_z, p.D_zu)
    goals = DesignGoals("hinf", hinf_bound=1.01 * gi, h2_bound=1.01 * g2)
    with pytest.raises(InfeasibleError) as ei:
        LmiSynthesiser(p, goals).solve()
    msg = ei.value.message
    assert "the H-inf bound + the H2 bound together cannot be met" in msg
    assert ei.value.diagnosis["conflicts"] == [["hinf_bound", "h2_bound"]]
    # what to relax: the smallest achievable H-inf with the H2 bound exceeds the request
    assert "smallest achievable" in msg


def test_solver_error_is_numerical_not_infeasible(monkeypatch):
    def boom(prob, solver):
        return SolveOutcome(solver, "solver_error", None, "boom")

    monkeypatch.setattr(synthesis, "solve", boom)       # the synthesiser's solver calls
    monkeypatch.setattr(second_stage, "solve", boom)    # and the second stage's
    # the LMI path (a pure objective is answered by its Riccati optimum first, which needs no conic solver)
    with pytest.raises(NumericalError) as ei:
        LmiSynthesiser(generic_plants()["random4"], DesignGoals("h2"), riccati=False).solve()
    assert ei.value.exit_code == 3
    assert "numerical trouble" in ei.value.message and "not a proof of infeasibility" in ei.value.message
    assert not isinstance(ei.value, InfeasibleError)
    res = LmiSynthesiser(generic_plants()["random4"], DesignGoals("h2")).solve()
    assert res.solver == "riccati" and res.certificate.ok


def test_inaccurate_status_is_never_success(monkeypatch):
    real = synthesis.solve

    def inaccurate(prob, solver):
        out = real(prob, solver)
        return SolveOutcome(solver, "optimal_inaccurate", out.value)

    monkeypatch.setattr(synthesis, "solve", inaccurate)       # the synthesiser's solver calls
    monkeypatch.setattr(second_stage, "solve", inaccurate)    # and the second stage's
    with pytest.raises(NumericalError) as ei:
        LmiSynthesiser(generic_plants()["random4"], DesignGoals("hinf"), riccati=False).solve()
    assert "optimal_inaccurate" in ei.value.message


LTI = {"kind": "lti-plant", "name": "demo",
       "A": [[0.0, 1.0], [-1.0, -0.2]], "B_w": [[0.0], [1.0]], "B_u": [[0.0], [1.0]],
       "C_z": [[1.0, 0.0], [0.0, 0.0]], "D_zu": [[0.0], [0.5]],
       "design": {"objective": "hinf"}}


def _write(tmp_path, doc):
    p = tmp_path / "spec.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


@pytest.mark.parametrize("patch, key, expected", [
    ({"B_u": [[0.0, 1.0, 2.0]]}, "B_u", "the wrong shape: 1 rows instead of 2"),
    ({"design": {"objective": "hinfinity"}}, "design.objective", "did you mean 'hinf'"),
    ({"design": {"objective": "hinf", "rmax_rad_s": 1.0}}, "design.rmax_rad_s", "rotation structure"),
    ({"design": {"objective": "hinf", "region": [{"type": "sector", "min_damping": 1.5}]}},
     "design.region[0].min_damping", "strictly between 0 and 1"),
    ({"design": {"objective": "h2"}, "D_zw": [[1.0], [0.0]]}, "design", "H2 norm with the feed-through"),
    ({"C_2": [[1.0, 0.0]]}, None, "both or neither of the keys 'C_2' and 'D_2u'"),
    ({"design": {"objective": "hinf", "hinf_bound": -1}}, "design.hinf_bound", "positive"),
])
def test_ill_posed_lti_specs(tmp_path, patch, key, expected):
    with pytest.raises(SpecError) as ei:
        synthesise_file(_write(tmp_path, {**LTI, **patch}))
    assert ei.value.exit_code == 2
    assert expected in ei.value.message
    if key is not None:
        assert ei.value.key == key


def test_ill_posed_dp_spec(tmp_path):
    with open(str(ROOT / "specs/controllers/cs2-lmi-hinf-rmax.yaml")) as fh:
        doc = yaml.safe_load(fh)
    doc["vessel"] = str(ROOT / "specs/vessels/cybership2.yaml")
    doc["performance"]["hinf"]["tau_surgee"] = 1.0
    with pytest.raises(SpecError) as ei:
        synthesise_file(_write(tmp_path, doc))
    assert ei.value.key == "performance.hinf.tau_surgee" and "did you mean 'tau_surge'" in ei.value.message


def test_lti_plant_spec_document(tmp_path):
    """Mass-spring-damper, H2 = LQR optimum (Riccati), document holds K and the closed loop."""
    res = synthesise_file(_write(tmp_path, {**LTI, "design": {"objective": "h2"}}))
    A, B, C, D = (np.array(LTI[k]) for k in ("A", "B_u", "C_z", "D_zu"))
    ref = h2_riccati_optimum(A, B, np.array(LTI["B_w"]), C, D)
    s = res.summary()
    assert abs(s["bound"] - ref) / ref < 1e-3 and s["objective"] == "h2" and s["status"] == "certified"
    K = np.array(res.document["K"])
    assert np.allclose(np.array(res.document["closed_loop"]["A"]), A - B @ K)
    assert res.document["kind"] == "lti-plant"


@pytest.mark.slow      # 8 s: CI's slow tier runs it
def test_an_undecided_prescribed_rmax_reports_the_largest_certified_rate():
    """A prescribed r_max beyond what the pole region allows over one common X is numerically
    undecided (exit 3, no proof of infeasibility); the error states the largest prescribed
    r_max found whose LMIs re-verify in float64, and that rate does give a certified design."""
    p = rotation_plant()
    region = (half_plane(0.05), min_damping(0.7), disk(5.0))
    with pytest.raises(NumericalError) as e:
        LmiSynthesiser(p, DesignGoals("hinf", region=region, rmax_rad_s=25.0)).solve()
    m = re.search(r"largest prescribed r_max found .* is ([0-9.]+) rad/s \(([0-9.]+) deg/s\), against the 25 rad/s",
                  e.value.message)
    assert m and e.value.exit_code == 3, e.value.message
    found = float(m.group(1))
    assert 2.5 <= found < 25.0 and float(m.group(2)) == pytest.approx(np.rad2deg(found), rel=1e-5)
    r = LmiSynthesiser(p, DesignGoals("hinf", region=region, rmax_rad_s=found)).solve()
    assert r.certificate.ok and r.certificate.rmax.rmax_rad_s >= found
