"""Shipped LMI designs (Cybership II and the full-scale supply vessel): every promise of the
spec re-checked by an independent computation on the closed loop rebuilt from the gains in
the gain document with dpdesign.control.closedloop (thesis (5.21)/(5.50), Cor. 5.1, App. A)."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from shipped import nominal_spec

from dpdesign.certify.norms import hinf_hamiltonian, hinf_sweep
from dpdesign.certify.rmax import RmaxSolver
from dpdesign.control.closedloop import AccelerationFilter, closed_loop
from dpdesign.pipeline.synth import synthesise_file

ROOT = Path(__file__).resolve().parents[1]
SPECS = {"cs2": str(ROOT / "specs/controllers/cs2-lmi-hinf-rmax.yaml"),
         "sv": str(ROOT / "specs/controllers/sv-lmi-hinf-rmax.yaml")}



@pytest.fixture(scope="module", params=sorted(SPECS))
def design(request, tmp_path_factory):
    """The shipped spec synthesised on its vessel without the loading set (the same gains and nominal
    certificates; the robust analysis over loading is tests/test_robust.py's)."""
    spec = nominal_spec(Path(SPECS[request.param]), tmp_path_factory.mktemp(request.param))
    return request.param, synthesise_file(spec)


def test_every_promise_holds(design):
    key, res = design
    with open(SPECS[key]) as fh:
        spec = yaml.safe_load(fh)
    doc = res.document
    g = doc["gains"]
    f = doc["acceleration_filter"]
    filt = AccelerationFilter(np.array(f["A_f"]), np.array(f["B_f"]), np.array(f["Pi"]), f["type"], f["T_f_s"])
    M, D = np.array(doc["vessel"]["M"]), np.array(doc["vessel"]["D"])
    cl = closed_loop(M, D, np.array(g["Ki"]), np.array(g["Kp"]), np.array(g["Kd"]), np.array(g["Ka"]), filt)
    poles = np.linalg.eigvals(cl.A)
    for piece in spec["design"]["region"]:                       # region, closed form
        if piece["type"] == "half-plane":
            assert np.all(poles.real < -piece["decay_rate_rad_s"])
        elif piece["type"] == "sector":
            assert np.all(-poles.real / np.abs(poles) > piece["min_damping"])
        elif piece["type"] == "disk":
            assert np.all(np.abs(poles) < piece["radius_rad_s"])
    # H-inf of the weighted channel w -> z, rebuilt from the spec's weights
    w = spec["disturbances"]
    Bw = cl.E[:, [0, 1, 2]] * np.array([float(w["w_surge"]), float(w["w_sway"]), float(w["w_yaw"])])[None, :]
    names = ["xi_x", "xi_y", "xi_psi", "x", "y", "psi"]
    rows = []
    for name, wt in spec["performance"]["hinf"].items():
        if name in names:
            rows.append(float(wt) * np.eye(cl.n)[names.index(name)])
        else:
            rows.append(-float(wt) * cl.K[["tau_surge", "tau_sway", "tau_yaw"].index(name)])
    C = np.vstack(rows)
    g_ham = hinf_hamiltonian(cl.A, Bw, C).value
    g_sweep, _ = hinf_sweep(cl.A, Bw, C)
    bound = res.summary()["bound"]
    assert g_sweep <= g_ham * (1 + 1e-6) and g_ham <= bound
    assert doc["lmi"]["bounds"]["hinf"] == bound
    # r_max: independent bisection on the rebuilt closed loop
    rm = RmaxSolver(rtol=1e-3).solve(cl.A, cl.S_T)
    assert rm.rmax_deg_s >= spec["design"]["rmax_deg_s"]
    assert doc["rmax"]["deg_s"] >= spec["design"]["rmax_deg_s"]
    # every LMI re-checked in float64 with a negative margin
    for name, c in doc["lmi"]["certificate"]["lmi_float64_checks"].items():
        assert c["lambda_max"] < -c["tol"], name
    assert res.summary()["status"] == "certified"


def test_document_and_summary_fields(design):
    _, res = design
    s = res.summary()
    assert {"K", "objective", "bound", "status"} <= set(s)
    assert np.array(s["K"]).shape == (3, 11)
    assert res.document["schema"] == "dpdesign.gains/1" and res.document["method"] == "lmi"
    assert "common Lyapunov matrix" in res.document["lmi"]["note"]
    # K = [Ki, Kp, Kd, Ka] in the document
    g = res.document["gains"]
    K = np.hstack([g["Ki"], g["Kp"], g["Kd"], g["Ka"]])
    assert np.allclose(K, s["K"])
