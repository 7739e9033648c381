"""Backstepping tracking controller of thesis 5.5.2 (Theorem 5.5, gains (5.89)-(5.91), C11 = I):
spec parsing and refusals, the matching rule against cs2-pid, UGES (Appendix B.2) at yaw rates
far above the commutating design's certified r_max, gain files and the simulator."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.control.backstepping import BacksteppingLaw, closed_loop_matrix, design_backstepping, lyapunov
from dpdesign.control.pole_placement import design_pole_placement
from dpdesign.core.errors import GainFileError, SpecError
from dpdesign.files.gainfile import load_gain_file, write_gain_file
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.files.specs import read_spec
from dpdesign.modelling.kinematics import S
from dpdesign.pipeline.synth import resolve_backstepping, synthesise_file
from dpdesign.sim.controller import BacksteppingController, DiscreteController, make_controller
from dpdesign.sim.loop import simulate

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs" / "controllers" / "cs2-backstepping.yaml"
PID_SPEC = ROOT / "specs" / "controllers" / "cs2-pid.yaml"
PID_GAINS = ROOT / "tests" / "golden" / "cs2-pid.gains.yaml"
CS2 = ROOT / "specs" / "vessels" / "cybership2.yaml"
CS2_TRUTH = ROOT / "specs" / "vessels" / "cybership2-truth.yaml"
runner = CliRunner()

#: small diagonal example: M = diag(2, 3, 1), D_L = diag(1, 1, 0.5)
HAND = {"Delta1": [0.5, 0.5, 0.25], "Delta2": [2.0, 2.0, 1.0], "C12": [1.0, 0.5, 2.0],
        "C2": [1.0, 2.0, 0.5], "Lambda": [0.1, 0.1, 0.2]}


def _vessel(tmp_path: Path) -> Path:
    p = tmp_path / "hand-vessel.yaml"
    p.write_text(yaml.safe_dump({"schema": "dpdesign.vessel/1", "name": "hand", "M": {"diag": [2.0, 3.0, 1.0]},
                                 "D": {"diag": [1.0, 1.0, 0.5]}, "yaw_rate_limit_deg_s": 10.0}))
    return p


def _spec(tmp_path: Path, params: dict, vessel: Path | None = None, name: str = "hand-bs") -> Path:
    p = tmp_path / f"{name}.yaml"
    p.write_text(yaml.safe_dump({"schema": "dpdesign.controller/1", "name": name,
                                 "vessel": str(vessel or _vessel(tmp_path)), "method": "backstepping",
                                 "parameters": params}))
    return p


@pytest.fixture(scope="module")
def cs2_bs():
    return design_backstepping(resolve_backstepping(read_spec(SPEC)))


@pytest.fixture(scope="module")
def bs_gainfile(tmp_path_factory):
    d = tmp_path_factory.mktemp("bs")
    return write_gain_file(d / "cs2-backstepping.gains.yaml", synthesise_file(SPEC).document)


# -- (5.89)-(5.91) ---------------------------------------------------------------------------------

def test_r0_gains_equal_589_591_by_hand(tmp_path):
    """Closed form for diagonal data, A = Delta2^-1 Delta1 = 0.25 I:
    Ki_ii = (d + c2) a - m a l, Kp_ii = delta2 + (d + c2) c12 + m a, Kd_ii = c2 + m c12,
    dKi/dr = M A S^T, dKp/dr = M C12 S^T."""
    d = design_backstepping(resolve_backstepping(read_spec(_spec(tmp_path, HAND))))
    assert np.allclose(d.Ki0, np.diag([2 * 0.25 - 2 * 0.25 * 0.1, 3 * 0.25 - 3 * 0.25 * 0.1, 1 * 0.25 - 0.25 * 0.2]),
                       rtol=0, atol=1e-14)
    assert np.allclose(d.Ki0, np.diag([0.45, 0.675, 0.2]), rtol=0, atol=1e-14)
    assert np.allclose(d.Kp0, np.diag([4.5, 4.25, 3.25]), rtol=0, atol=1e-14)
    assert np.allclose(d.Kd, np.diag([3.0, 3.5, 2.5]), rtol=0, atol=1e-14)
    # the yaw-rate terms: r M Delta2^-1 Delta1 S^T and r M C12 S^T, S^T = [[0, 1, 0], [-1, 0, 0], [0, 0, 0]]
    assert np.allclose(d.law.Ki(2.0) - d.Ki0, 2.0 * np.array([[0, 0.5, 0], [-0.75, 0, 0], [0, 0, 0]]), atol=1e-14)
    assert np.allclose(d.law.Kp(2.0) - d.Kp0, 2.0 * np.array([[0, 2.0, 0], [-1.5, 0, 0], [0, 0, 0]]), atol=1e-14)
    # (5.83)-(5.85): 2 min(Delta1 Lambda) = 0.1, 2 min(Delta2 C12) = 2, 2 min(D_L + C2) = 2;
    # Lyapunov rate lambda_min(Q, P_z) = min(2 Lambda, 2 C12, 2 M^-1 (D_L + C2)) = 0.2
    diag = d.diagnostics
    assert diag["lambda_min_5_83"] == pytest.approx(0.1, rel=1e-12)
    assert diag["lambda_min_5_84"] == pytest.approx(2.0, rel=1e-12)
    assert diag["lambda_min_5_85"] == pytest.approx(2.0, rel=1e-12)
    assert diag["lyapunov_rate_1_s"] == pytest.approx(0.2, rel=1e-12)
    assert diag["match"] is None


def test_matching_rule_reproduces_cs2_pid(cs2_bs):
    """cs2-pid (thesis (6.1)-(6.3)): Kp = M Omega^2, Kd = 2 M Omega - D_L, Ki = 0.02 I, with the
    Table E.1 model; the matched r = 0 gains equal it to 1e-12 (relative, max-abs)."""
    pid = design_pole_placement(read_spec(PID_SPEC))
    assert np.allclose(np.diag(pid.Kp), [25.8 * 1.44, 33.8 * 0.49, 2.76 * 0.64], rtol=1e-12)
    assert np.allclose(pid.Kd, [[59.92, 0, 0], [0, 40.32, -0.1], [0, -0.1, 3.916]], rtol=1e-12)
    for mine, theirs in ((cs2_bs.Ki0, pid.Ki), (cs2_bs.Kp0, pid.Kp), (cs2_bs.Kd, pid.Kd)):
        assert np.max(np.abs(mine - theirs)) <= 1e-12 * np.max(np.abs(theirs))
    mm = cs2_bs.diagnostics["match"]["rel_mismatch"]
    assert max(mm.values()) <= 1e-12 and cs2_bs.diagnostics["match"]["pid_name"] == "cs2-pid"
    # structure of Theorem 5.5: Delta1, Delta2 = diag(a, a, b), C12 > 0, (5.83)-(5.85) positive
    for X in (cs2_bs.Delta1, cs2_bs.Delta2, cs2_bs.Lambda):
        assert np.allclose(X, np.diag(np.diag(X))) and X[0, 0] == pytest.approx(X[1, 1], rel=1e-12)
    assert min(cs2_bs.diagnostics[k] for k in ("lambda_min_5_83", "lambda_min_5_84", "lambda_min_5_85")) > 0
    # V decays at least at 2 Lambda = 0.02 1/s (the leak is the slowest block)
    assert cs2_bs.diagnostics["lyapunov_rate_1_s"] == pytest.approx(0.02, rel=1e-9)


@pytest.mark.parametrize("key,value,fragment", [
    ("Lambda", [-0.1, -0.1, 0.2], "(5.83)"),
    ("C12", [1.0, -0.5, 2.0], "(5.84)"),
    ("C2", [-2.0, 2.0, 0.5], "(5.85)"),          # D_L + C2 = -1 in surge
    ("Delta2", [2.0, 3.0, 1.0], "Delta2 commutes with R(psi)"),
    ("Delta1", [0.5, 0.5, -0.25], "positive definite"),
    ("Lambda", [0.1, 0.2, 0.2], "(B.53)"),
])
def test_refuses_specs_violating_theorem_5_5(tmp_path, key, value, fragment):
    spec = _spec(tmp_path, {**HAND, key: value})
    with pytest.raises(SpecError) as ei:
        design_backstepping(resolve_backstepping(read_spec(spec)))
    assert ei.value.key == f"parameters.{key}" and fragment in ei.value.message
    res = runner.invoke(app, ["synth", str(spec), "-o", str(tmp_path / "out")])
    assert res.exit_code == 2
    assert f"parameters.{key}" in res.output and fragment in res.output and "Traceback" not in res.output
    assert not (tmp_path / "out").exists()


def test_refuses_match_and_parameters_together(tmp_path):
    spec = _spec(tmp_path, HAND)
    doc = yaml.safe_load(spec.read_text())
    doc["match"] = {"pid_spec": str(PID_SPEC), "Lambda": [0.01, 0.01, 0.01]}
    spec.write_text(yaml.safe_dump(doc))
    with pytest.raises(SpecError, match="exactly one of the keys 'parameters' and 'match'"):
        design_backstepping(resolve_backstepping(read_spec(spec)))


# -- UGES, Appendix B.2 ----------------------------------------------------------------------------

def _fast_law(M, D_L) -> BacksteppingLaw:
    return BacksteppingLaw(np.diag([1.0, 1.0, 0.1]), np.diag([5.0, 5.0, 0.5]), 0.5 * np.eye(3),
                           np.diag([10.0, 10.0, 1.0]), 0.5 * np.eye(3), M, D_L)


def test_lyapunov_derivative_negative_for_any_yaw_rate(cs2_bs, tmp_path):
    """(B.42)-(B.43): A_cl(r)^T P + P A_cl(r) = -T^T Q T for every r, Q > 0, so V' <= -rate V at
    random states and yaw rates; the other sign of either yaw-rate term of (5.89)-(5.90), or
    S^T C12 for C12 S^T, breaks the identity (the reading of the garbled equations)."""
    rng = np.random.default_rng(5)
    hand = design_backstepping(resolve_backstepping(read_spec(_spec(tmp_path, HAND)))).law
    for law in (cs2_bs.law, hand, _fast_law(cs2_bs.M, cs2_bs.D_L)):
        ly = lyapunov(law)
        TQT = ly.T.T @ ly.Q @ ly.T
        assert np.linalg.eigvalsh(ly.Q)[0] > 0 and np.linalg.eigvalsh(ly.P)[0] > 0
        scale = np.max(np.abs(ly.P))
        for r in rng.uniform(-300.0, 300.0, 8):  # rad/s, up to ~19 x r_max of cs2-pid
            A = closed_loop_matrix(law, r)
            assert np.max(np.abs(A.T @ ly.P + ly.P @ A + TQT)) <= 1e-9 * scale * max(1.0, abs(r))
            s = rng.standard_normal((9, 20))
            vdot = np.einsum("ik,ij,jk->k", s, A.T @ ly.P + ly.P @ A, s)
            v = np.einsum("ik,ij,jk->k", s, ly.P, s)
            assert np.all(vdot <= -ly.rate * v * (1 - 1e-9))
        # other readings of the garbled (5.89)-(5.90): either r-term with the opposite sign, S^T C12
        r, Minv = 10.0, np.linalg.inv(law.M)
        readings = [(law.Ki(-r), law.Kp(r)), (law.Ki(r), law.Kp(-r))]
        if np.max(np.abs(law.C12 @ S - S @ law.C12)) > 0:
            readings.append((law.Ki(r), law.Kp(0.0) + r * law.M @ S.T @ law.C12))
        for Ki, Kp in readings:
            wrong = closed_loop_matrix(law, r)
            wrong[6:9, 0:3], wrong[6:9, 3:6] = -Minv @ Ki, -Minv @ Kp
            assert np.max(np.abs(wrong.T @ ly.P + ly.P @ wrong + TQT)) > 1e-3 * scale


def test_frozen_gains_lose_stability_above_rmax_backstepping_does_not(cs2_bs):
    """At constant r the rotating-frame loop is LTI (5.25): cs2-pid's fixed gains (certified to
    909 deg/s by Corollary 5.1) are not Hurwitz at 5 r_max, the backstepping loop with the same
    r = 0 gains keeps every eigenvalue left of -rate/2 up to 20 r_max."""
    gf = load_gain_file(PID_GAINS)
    rmax = gf.stored_rmax_rad_s
    assert gf.stored_rmax_deg_s == pytest.approx(909.3, abs=0.5)
    cl = gf.closed_loop()
    assert np.max(np.linalg.eigvals(cl.A + 5 * rmax * cl.S_T).real) > 1e-5
    rate = cs2_bs.diagnostics["lyapunov_rate_1_s"]
    for r in np.linspace(-20 * rmax, 20 * rmax, 41):
        assert np.max(np.linalg.eigvals(closed_loop_matrix(cs2_bs.law, r)).real) <= -rate / 2 * (1 - 1e-9)


def _rotate_T(psi: float, v) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]])


def _circle_run(law: BacksteppingLaw, r_d: float, x0: np.ndarray, T: float, frozen: bool = False):
    """Linear low-speed plant M nu' + D_L nu = tau, eta' = R(psi) nu under (5.76)-(5.78) with the
    exact feed-forward (5.82), tracking a circle at constant yaw rate r_d (surge 0.2 m/s).
    Returns t and V(t) of (B.40).  ``frozen`` drops the yaw-rate terms (fixed gains Ki(0), Kp(0))."""
    M, D = law.M, law.D_L
    Minv = np.linalg.inv(M)
    Ki0, Kp0, Kd = law.Ki(0.0), law.Kp(0.0), law.Kd
    dKi, dKp = (np.zeros((3, 3)), np.zeros((3, 3))) if frozen else (law.dKi_dr, law.dKp_dr)
    lam = np.diag(law.Lambda)
    u_d = 0.2
    nu_d, rho = np.array([u_d, 0.0, r_d]), u_d / r_d
    MST = M @ S.T

    def f(t, s):
        psd = r_d * t
        eta_e = s[:3] - (rho * math.sin(psd), rho * (1.0 - math.cos(psd)), psd)
        psi, nu, r = s[2], s[3:6], s[5]
        nu_r = _rotate_T(eta_e[2], nu_d)
        tau = (-(Ki0 + r * dKi) @ _rotate_T(psi, s[6:]) - (Kp0 + r * dKp) @ _rotate_T(psi, eta_e)
               - Kd @ (nu - nu_r) + D @ nu_r + (r - r_d) * (MST @ nu_r))
        c, sn = math.cos(psi), math.sin(psi)
        return np.concatenate([(c * nu[0] - sn * nu[1], sn * nu[0] + c * nu[1], r),
                               Minv @ (tau - D @ nu), -lam * s[6:] + eta_e])

    t = np.linspace(0.0, T, 121)
    sol = solve_ivp(f, (0.0, T), x0, method="DOP853", t_eval=t, rtol=1e-9, atol=1e-11)
    assert sol.success
    Y, psd = sol.y, r_d * t
    eta_e = Y[:3] - np.vstack([rho * np.sin(psd), rho * (1 - np.cos(psd)), psd])
    c, s = np.cos(Y[2]), np.sin(Y[2])
    ce, se = np.cos(eta_e[2]), np.sin(eta_e[2])
    nu_e = Y[3:6] - np.vstack([ce * u_d, -se * u_d, np.full_like(t, r_d)])
    z = np.vstack([c * Y[6] + s * Y[7], -s * Y[6] + c * Y[7], Y[8],
                   c * eta_e[0] + s * eta_e[1], -s * eta_e[0] + c * eta_e[1], eta_e[2], nu_e])
    return t, 0.5 * np.einsum("ik,ij,jk->k", z, lyapunov(law).P, z)


@pytest.mark.parametrize("which,T", [("cs2-backstepping", 3.0), ("fast", 4.0)])
def test_converges_exponentially_at_five_times_rmax(cs2_bs, which, T):
    """Theorem 5.5 in the original coordinates: from random initial states, tracking a reference
    turning at r_d = 5 r_max of cs2-pid (~79 rad/s), V(t) <= V(0) exp(-rate t) (B.43); the same
    loop with the yaw-rate terms dropped violates the bound."""
    law = cs2_bs.law if which == "cs2-backstepping" else _fast_law(cs2_bs.M, cs2_bs.D_L)
    rate = lyapunov(law).rate
    r_d = 5.0 * load_gain_file(PID_GAINS).stored_rmax_rad_s
    rng = np.random.default_rng(11)
    x0 = np.concatenate([rng.uniform(-1, 1, 3) * [1.0, 1.0, 3.0], rng.uniform(-0.5, 0.5, 3) + [0, 0, r_d],
                         rng.uniform(-1, 1, 3)])
    t, V = _circle_run(law, r_d, x0, T)
    assert np.all(V <= V[0] * np.exp(-rate * t) * (1 + 1e-6))
    if which == "fast":  # rate 0.93 1/s: visibly exponential, and the bound is nearly attained
        assert rate == pytest.approx(2 * 12.0 / 25.8, rel=1e-9)  # 2 (D_L + C2)_11 / M_11
        assert 0.5 * np.exp(-rate * T) < V[-1] / V[0] <= np.exp(-rate * T)
    t, Vf = _circle_run(law, r_d, x0, T, frozen=True)
    assert np.max(Vf / (Vf[0] * np.exp(-rate * t))) > 1.01


# -- gain files ------------------------------------------------------------------------------------

def test_gain_file_round_trip_and_r0_analysis(bs_gainfile, cs2_bs):
    gf = load_gain_file(bs_gainfile)
    assert gf.backstepping is not None and load_gain_file(PID_GAINS).backstepping is None
    for k in ("Delta1", "Delta2", "C12", "C2", "Lambda", "D_L"):
        assert np.allclose(getattr(gf.backstepping, k), getattr(cs2_bs, k), rtol=1e-15, atol=0)
    assert np.allclose(gf.Ki, cs2_bs.Ki0) and np.allclose(gf.Kp, cs2_bs.Kp0) and gf.Ka.shape == (3, 0)
    # the r = 0 linearisation has cs2-pid's gains, so its certified r_max is cs2-pid's
    assert gf.stored_rmax_deg_s == pytest.approx(load_gain_file(PID_GAINS).stored_rmax_deg_s, rel=3e-3)
    assert "Theorem 5.5" in gf.backstepping_certification
    res = runner.invoke(app, ["rmax", "check", str(bs_gainfile)])
    assert res.exit_code == 0 and "OK" in res.output


def test_gain_file_with_inconsistent_backstepping_section_is_refused(bs_gainfile, tmp_path):
    doc = yaml.safe_load(Path(bs_gainfile).read_text())
    doc["backstepping"]["Delta2"][2][2] *= 1.01  # no longer reproduces gains.Ki, gains.Kp
    p = tmp_path / "bad.gains.yaml"
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(GainFileError, match=r"\(5.89\)-\(5.91\) equals gains.K"):
        load_gain_file(p)
    doc["backstepping"]["Delta2"][1][1] *= 1.5  # and breaks commutation
    p.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["rmax", "check", str(p)])
    assert res.exit_code == 2 and "backstepping.Delta2" in res.output


# -- simulator -------------------------------------------------------------------------------------

def _scenario(tmp_path: Path, step_m: float, duration_s: float = 30.0):
    sps = [{"time_s": 0.0, "eta": [0.0, 0.0, 0.0]}]
    if step_m:
        sps.append({"time_s": 2.0, "eta": [0.0, step_m, 0.0], "ramp_s": 0.0})
    doc = {"schema": "dpdesign.scenario/1", "name": "bs-sway-step", "vessel": str(CS2_TRUTH),
           "plant": {"model": "truth", "nonlinear": True, "coriolis": True}, "duration_s": duration_s,
           "timing": {"step_s": 0.05, "control_rate_hz": 10.0}, "estimator": {"type": "perfect"},
           "reference": {"centre_of_rotation_m": [0.0, 0.0], "setpoints": sps}, "allocation": {"type": "ideal"}}
    p = tmp_path / "scenario.yaml"
    p.write_text(yaml.safe_dump(doc))
    return load_scenario(p)


def test_controller_output_is_578_and_reduces_to_pid_at_r0(bs_gainfile):
    bs, pid = load_gain_file(bs_gainfile), load_gain_file(PID_GAINS)
    T_c = 0.1
    ctrl = make_controller(bs, T_c, feedforward=True)
    assert isinstance(ctrl, BacksteppingController) and isinstance(make_controller(pid, T_c), DiscreteController)
    assert ctrl.name == "cs2-backstepping" and ctrl.T_c == T_c
    law = bs.backstepping
    eta, nu = np.array([0.3, -0.2, 0.4]), np.array([0.05, -0.02, 0.3])
    eta_d, nu_d, nud_d = np.array([0.1, 0.1, 0.1]), np.array([0.1, 0.0, 0.05]), np.array([0.01, 0.0, 0.0])
    ctrl.xi = np.array([0.5, -0.5, 0.2])
    inputs = [a.copy() for a in (eta, nu, eta_d, nu_d, nud_d)]
    tau = ctrl.output(eta, nu, eta_d, nu_d, nud_d)
    for a, b in zip(inputs, (eta, nu, eta_d, nu_d, nud_d)):
        assert np.array_equal(a, b)  # inputs not mutated
    psi_e, r = 0.3, 0.3
    eta_e = eta - eta_d
    nu_e = nu - _rotate_T(psi_e, nu_d)
    expect = (-law.Ki(r) @ _rotate_T(0.4, ctrl.xi) - law.Kp(r) @ _rotate_T(0.4, eta_e) - law.Kd @ nu_e
              + law.feedforward(psi_e, r - 0.05, nu_d, nud_d))
    assert np.allclose(tau, expect, rtol=1e-13, atol=1e-13)
    # exact ZOH of xi' = -Lambda xi + eta_e over T_c (Lambda = 0.01 I)
    ctrl.advance(np.zeros(3))
    l = 0.01
    assert np.allclose(ctrl.xi, np.exp(-l * T_c) * np.array([0.5, -0.5, 0.2]) + (1 - np.exp(-l * T_c)) / l * eta_e,
                       rtol=1e-12)
    # r^ = 0, psi_e = 0, no feed-forward: the same tau as the commutating PID with the same xi
    b, p = make_controller(bs, T_c), make_controller(pid, T_c)
    b.xi = p.xi = np.array([0.5, -0.5, 0.2])
    eta0, nu0 = np.array([0.3, -0.2, 0.1]), np.array([0.05, -0.02, 0.0])
    z = np.zeros(3)
    assert np.allclose(b.output(eta0, nu0, np.array([0, 0, 0.1]), z, z),
                       p.output(eta0, nu0, np.array([0, 0, 0.1]), z, z), rtol=1e-12, atol=1e-13)
    with pytest.raises(GainFileError, match="backstepping"):
        BacksteppingController(pid, T_c)


def test_simulator_keeps_still_at_zero_setpoint(bs_gainfile, tmp_path):
    res = simulate(_scenario(tmp_path, 0.0, 10.0), load_gain_file(bs_gainfile))
    for k in ("x", "y", "psi", "u", "v", "r", "tau_c_surge", "tau_c_sway", "tau_c_yaw"):
        assert np.max(np.abs(res.columns[k])) == 0.0


def test_simulator_tracks_sway_step_like_pid(bs_gainfile, tmp_path):
    """0.30 m sway step (cf. specs/scenarios/cs2-sway-step.yaml) on the truth plant, ideal
    actuation: settles like cs2-pid, whose gains it shares at r = 0."""
    scn = _scenario(tmp_path, 0.30)
    bs = simulate(scn, load_gain_file(bs_gainfile))
    pid = simulate(scn, load_gain_file(PID_GAINS))
    y = bs.columns["y"]
    late = bs.t >= 15.0
    assert np.all(np.abs(y[late] - 0.30) < 5e-3)
    assert np.max(np.abs(y - pid.columns["y"])) < 2e-3
    assert np.max(np.abs(bs.columns["x"])) < 5e-3 and np.max(np.abs(bs.columns["psi"])) < np.deg2rad(1.0)


# -- method and backstepping section must agree --------------------------------------------------

BS_GAINS = ROOT / "tests" / "golden" / "cs2-backstepping.gains.yaml"


def _rmax_check(tmp_path: Path, doc: dict):
    p = tmp_path / "edited.gains.yaml"
    p.write_text(yaml.safe_dump(doc))
    return runner.invoke(app, ["rmax", "check", str(p)])


def test_backstepping_section_in_a_non_backstepping_gain_file_is_refused(tmp_path):
    """The simulator runs the backstepping law whenever the section is there, so a section in a
    pole-placement file (or in a backstepping file relabelled) must be refused at load."""
    doc = yaml.safe_load(PID_GAINS.read_text())
    doc["backstepping"] = yaml.safe_load(BS_GAINS.read_text())["backstepping"]
    res = _rmax_check(tmp_path, doc)
    assert res.exit_code == 2, res.output
    assert "'backstepping'" in res.output and "only in a gain file with method: backstepping" in res.output
    assert "found method: pole-placement" in res.output and "Traceback" not in res.output
    bs = yaml.safe_load(BS_GAINS.read_text())
    bs["method"] = "pole-placement"
    res = _rmax_check(tmp_path, bs)
    assert res.exit_code == 2 and "found method: pole-placement" in res.output
    del bs["method"]
    res = _rmax_check(tmp_path, bs)
    assert res.exit_code == 2 and "'backstepping'" in res.output and "found no method key" in res.output


def test_backstepping_gain_file_without_its_section_is_refused(tmp_path):
    doc = yaml.safe_load(BS_GAINS.read_text())
    del doc["backstepping"]
    res = _rmax_check(tmp_path, doc)
    assert res.exit_code == 2, res.output
    assert "'backstepping'" in res.output and "with method: backstepping" in res.output
    assert "found no backstepping key" in res.output and "Traceback" not in res.output
    # the unedited files load
    assert load_gain_file(BS_GAINS).backstepping is not None and load_gain_file(PID_GAINS).backstepping is None


def test_backstepping_gain_file_with_mooring_is_refused_with_the_found_G(tmp_path):
    doc = yaml.safe_load(BS_GAINS.read_text())
    doc["vessel"]["G"] = [[0.5, 0.0, 0.0], [0.0, 0.25, 0.0], [0.0, 0.0, 0.0]]
    p = tmp_path / "moored.gains.yaml"
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(GainFileError, match=r"vessel.G = 0.*found vessel.G = \[\[0.5, 0.0, 0.0\], \[0.0, 0.25"):
        load_gain_file(p)


def test_backstepping_controller_refuses_a_gain_file_without_its_law():
    """The simulator's backstepping law needs the gain file's backstepping section; a PID gain file
    is refused naming its method (read from the typed gain file, not its raw document)."""
    pid = load_gain_file(ROOT / "tests/golden/cs2-pid.gains.yaml")
    assert pid.method == "pole-placement" and pid.backstepping is None
    with pytest.raises(GainFileError, match="method 'pole-placement' without one"):
        BacksteppingController(pid, 0.1)
