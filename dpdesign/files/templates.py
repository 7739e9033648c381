"""Commented templates for ``dpdesign new KIND NAME``: a vessel, a controller, an observer, a
scenario and a project file that validate as written, with numbers of the right size for the
engineer's vessel (Froude scaling of the thesis's choices, :mod:`dpdesign.modelling.froude`)
and comments that say what each key means and what to replace.  Text only: the command
validates each template with the same parser as any spec before writing it.
"""

from __future__ import annotations

import enum

import numpy as np

from dpdesign.modelling.froude import (
    REF_HS_M,
    REF_LAMBDA,
    REF_LENGTH_M,
    REF_MASS_KG,
    REF_OMEGA_RAD_S,
    REF_TP_S,
    REF_YAW_RATE_LIMIT_DEG_S,
    Froude,
    round_sig,
)
from dpdesign.modelling.vessel import Vessel


class TemplateKind(str, enum.Enum):
    VESSEL = "vessel"
    CONTROLLER = "controller"
    OBSERVER = "observer"
    SCENARIO = "scenario"
    PROJECT = "project"


def _row(v) -> str:
    return "[" + ", ".join(f"{round_sig(float(x), 4):g}" for x in v) + "]"


def _mat(A: np.ndarray, indent: str = "  ") -> str:
    return "\n".join(f"{indent}- {_row(r)}" for r in A)


def vessel_template(name: str, length_m: float, mass_kg: float | None) -> str:
    """A vessel spec of ``length_m`` and rigid-body ``mass_kg`` (default: a supply-vessel form)."""
    fr = Froude.of(length_m, mass_kg)
    M, D = fr.inertia(), fr.damping()
    limit = round_sig(float(fr.rate(REF_YAW_RATE_LIMIT_DEG_S)), 2)
    mass = round_sig(fr.mu * 23.8, 3)
    return f"""\
# Vessel spec written by `dpdesign new vessel` (schema dpdesign.vessel/1; every key in
# docs/spec-reference.md).  The numbers are of the right size, not your vessel's: they are
# the thesis's model supply vessel (Cybership II, Table E.1) Froude-scaled to L = {length_m:g} m and
# a rigid-body mass of {mass:g} kg.  Replace M and D by your vessel's low-speed model (from
# hydrodynamic software or identification) and set the yaw-rate limit before trusting a design.
schema: dpdesign.vessel/1
name: {name}
description: Template vessel, L = {length_m:g} m (Froude-scaled supply-vessel form; replace with real data).
length_m: {length_m:g}          # length between perpendiculars L_pp, m
# Inertia M = M_RB + M_A (rigid body plus zero-frequency added mass), symmetric positive
# definite; rows and columns surge, sway, yaw.  [kg, kg, kg m^2]
M:
{_mat(M)}
# Linear damping D_L (its symmetric part positive semidefinite).  [kg/s, kg m/s, kg m^2/s]
# The surge and sway time constants m11/d11 = {M[0, 0] / D[0, 0]:.3g} s and m22/d22 = {M[1, 1] / D[1, 1]:.3g} s set the
# scale of the acceleration filter (thesis (5.54): T_f small against the smaller one).
D:
{_mat(D)}
# The largest yaw rate the vessel can physically reach, deg/s: `dpdesign rmax check` proves
# stability up to a certified r_max and compares it with this.  Froude scaling of the thesis's
# 60 deg/s gives {limit:g} deg/s; a DP vessel's real maximum (turning in transit) is usually lower.
yaw_rate_limit_deg_s: {limit:g}
# Thrusters and rudders (for `dpdesign allocate` and simulations with `allocation: thrusters`)
# and a truth model (`plant: {{model: truth}}`) are optional: see docs/spec-reference.md and
# docs/thrusters.md.
{_thruster_block(length_m, fr)}"""


#: the thrusters of specs/vessels/supply-vessel-truth.yaml (L = 76.2 m, m = 6.0e6 kg), the
#: reference the template's commented thruster block is Froude-scaled from (sources there)
_REF_THRUSTER_LENGTH_M, _REF_THRUSTER_MASS_KG = 76.2, 6.0e6


def _thruster_block(length_m: float, fr: Froude) -> str:
    """A commented thruster block, one device of each type, Froude-scaled from
    :data:`_REF_THRUSTER_LENGTH_M`: forces by mu, lengths by lambda, times by sqrt(lambda),
    power by mu sqrt(lambda) (kg m^2 / s^3)."""
    lam = length_m / _REF_THRUSTER_LENGTH_M
    mu = fr.mu * REF_MASS_KG / _REF_THRUSTER_MASS_KG

    def n(x: float) -> str:
        return f"{round_sig(x, 3):g}"

    F, P, X, t = (lambda v: n(v * mu)), (lambda v: n(v * mu * lam ** 0.5)), (lambda v: n(v * lam)), \
        (lambda v: n(v * lam ** 0.5))
    return f"""\
# Uncomment and edit (angles deg, 0 = ahead, positive towards starboard; a tunnel pushes to
# starboard with positive thrust).  Numbers: the thrusters of specs/vessels/supply-vessel-truth.yaml
# Froude-scaled to this length and mass.
# thrusters:
#   - name: stern-port
#     type: azimuth
#     position_m: [{X(-33.0)}, {X(-5.5)}]
#     max_thrust_N: {F(263.0e3)}
#     rated_thrust_N: {F(263.0e3)}
#     rated_power_kW: {P(2000.0)}
#     max_power_kW: {P(2000.0)}
#     azimuth_rate_deg_s: {n(12.0 / lam ** 0.5)}
#     thrust_time_constant_s: {t(1.0)}
#     efficiency: 0.95
#     forbidden_sectors_deg: [[255.0, 285.0]]     # its jet would hit the starboard pod
#     angle_loss: {{angles_deg: [0.0, 220.0, 240.0, 300.0, 320.0], efficiency: [1.0, 1.0, 0.6, 0.6, 1.0]}}
#   - name: stern-starboard
#     type: azimuth
#     position_m: [{X(-33.0)}, {X(5.5)}]
#     max_thrust_N: {F(263.0e3)}
#     forbidden_sectors_deg: [[75.0, 105.0]]
#   - name: bow-tunnel
#     type: tunnel
#     position_m: [{X(30.0)}, 0.0]
#     max_thrust_N: {F(200.0e3)}
#     max_thrust_reverse_N: {F(200.0e3)}
#     thrust_rate_N_s: {n(200.0e3 * mu / lam ** 0.5 / 2.0)}
#     speed_loss: {{speeds_m_s: [0.0, {n(1.0 * lam ** 0.5)}, {n(2.0 * lam ** 0.5)}], efficiency: [1.0, 0.7, 0.5]}}
#   - name: main
#     type: propeller
#     position_m: [{X(-36.0)}, 0.0]
#     max_thrust_N: {F(263.0e3)}
#     max_thrust_reverse_N: {F(150.0e3)}
#   - name: bow-azimuth
#     type: azimuth
#     position_m: [{X(16.0)}, 0.0]
#     max_thrust_N: {F(105.0e3)}
#     retractable: true
# redundancy_groups:
#   - {{name: port-switchboard, thrusters: [stern-port, bow-tunnel]}}
#   - {{name: starboard-switchboard, thrusters: [stern-starboard, main, bow-azimuth]}}
"""


def _scaling_of(vessel: Vessel) -> Froude:
    return Froude.from_inertia(vessel.M, vessel.length_m)


def controller_template(name: str, vessel_ref: str, vessel: Vessel, gamma: float | None) -> str:
    """A ``method: pole-placement`` PID (5.4.2), with surge acceleration feedback ``gamma`` m11
    when given, tuned by Froude scaling of the thesis's 6.2 choices to ``vessel``."""
    fr = _scaling_of(vessel)
    omega = [round_sig(float(w), 3) for w in fr.rate(REF_OMEGA_RAD_S)]
    ki_bar = [round_sig(float(k), 3) for k in fr.ki_bar()]
    M, D = vessel.M, vessel.D
    tcs = [M[i, i] / D[i, i] for i in (0, 1) if D[i, i] > 0]
    tc = min(tcs) if tcs else float("nan")
    T_f = round_sig(0.1 * tc, 2) if np.isfinite(tc) else round_sig(fr.time(0.5), 2)
    periods = ", ".join(f"{2 * np.pi / w:.3g}" for w in omega)
    afb = ""
    if gamma is not None:
        afb = f"""\
# Acceleration feedback (5.4): tau gets -Ka a_f with a_f the filtered measured acceleration.
# The gain is a fraction gamma of the mass of each measured DOF (Table 6.1: 0.78 "low", 2.0
# "high" in surge); it adds gamma m11 of virtual mass (5.46), so the same Omega gives a lower
# H-inf peak from surge disturbances, at the cost of more high-frequency thrust.
acceleration_feedback:
  measured: [surge, sway]
  gain_fraction: [{gamma:g}, 0.0]
  filter:
    type: lowpass
    # (5.54): T_f << min(m11/d11, m22/d22) = {tc:.3g} s; one tenth of it.
    T_f_s: {T_f:g}
"""
    return f"""\
# Controller spec written by `dpdesign new controller` (schema dpdesign.controller/1; keys in
# docs/spec-reference.md, tuning advice in docs/tuning-guide.md).  A commutating PID by pole
# placement (thesis 5.4.2): Kp = M_a Omega^2, Kd = 2 M_a Lambda Omega - D, Ki = M_a Ki_bar.
schema: dpdesign.controller/1
name: {name}
description: PID{" with acceleration feedback" if gamma is not None else ""} by pole placement (template).
vessel: {vessel_ref}
method: pole-placement
tuning:
  # Natural frequencies of the position loops, rad/s (periods {periods} s): the thesis's
  # (1.2, 0.7, 0.8) rad/s Froude-scaled to this vessel (lambda = {fr.lam:.3g}: rates / sqrt(lambda)).
  # Higher is stiffer and needs more thrust; keep them well below the wave band.
  Omega_rad_s: {_row(omega)}
  # Relative damping of each loop (1 = critically damped, as in the thesis).
  Lambda: {_row(REF_LAMBDA)}
  # Integral action normalised by the virtual mass, Ki = M_a Ki_bar (5.61), 1/s^3: the thesis's
  # Ki = 0.02 I on Cybership II, Froude-scaled (lambda^-1.5).  Slow: it removes the mean drift.
  Ki_bar: {_row(ki_bar)}
{afb}analysis:
  rmax_rtol: 1.0e-3     # relative width of the certified r_max bracket (Corollary 5.1)
"""


def lmi_controller_template(name: str, vessel_ref: str, vessel: Vessel) -> str:
    """A ``method: lmi`` design (5.3.2): the shipped Cybership II design (specs/controllers/
    cs2-lmi-hinf-rmax.yaml) Froude-scaled to ``vessel`` by the rules of docs/tuning-guide.md 3:
    disturbances and thrust weights by mu (moments mu lambda), position weights by 1/lambda, the
    integral weights by lambda^-1.5, rates by 1/sqrt(lambda)."""
    fr = _scaling_of(vessel)
    lam, mu = fr.lam, fr.mu

    def n(x: float) -> str:
        return f"{round_sig(float(x), 3):g}"

    M, D = vessel.M, vessel.D
    tcs = [M[i, i] / D[i, i] for i in (0, 1) if D[i, i] > 0]
    tc = min(tcs) if tcs else float("nan")
    T_f = round_sig(0.1 * tc, 2) if np.isfinite(tc) else round_sig(fr.time(0.5), 2)
    rmax = round_sig(10.0 * vessel.yaw_rate_limit_deg_s, 2)
    xi = 0.01 / lam ** 1.5
    return f"""\
# Controller spec written by `dpdesign new controller --method lmi` (schema dpdesign.controller/1;
# keys in docs/spec-reference.md#lmi-controller, tuning advice in docs/tuning-guide.md 3).
# State feedback by LMIs (thesis 5.3.2, Theorems 5.2-5.3): minimise the H-inf norm from the
# weighted disturbance to the weighted output with the poles in a region (5.37) and stability
# certified for |r| <= rmax_deg_s (5.41); Ki, Kp, Kd and Ka are all decision variables.  The
# numbers are the shipped Cybership II design (specs/controllers/cs2-lmi-hinf-rmax.yaml)
# Froude-scaled to this vessel (lambda = {lam:.3g}, mu = {mu:.3g}).
schema: dpdesign.controller/1
name: {name}
description: H-inf LMI design with a pole region and a prescribed r_max, surge and sway acceleration feedback (template).
vessel: {vessel_ref}
method: lmi
acceleration_feedback:
  measured: [surge, sway]       # Pi of (5.53)
  filter:
    type: lowpass
    # (5.54): T_f << min(m11/d11, m22/d22) = {tc:.3g} s; one tenth of it.
    T_f_s: {T_f:g}
# The size of a typical disturbance per DOF (N, N, N m): the column scaling of B_w.
disturbances: {{w_surge: {n(mu)}, w_sway: {n(mu)}, w_yaw: {n(mu * lam)}}}
performance:
  # One weight per output, 1/unit: the inverse of what you accept (1/(m s), 1/m, 1/rad, 1/N, 1/(N m)).
  hinf: {{xi_x: {n(xi)}, xi_y: {n(xi)}, xi_psi: 0.01, x: {n(1.0 / lam)}, y: {n(1.0 / lam)}, psi: 1.0,
         tau_surge: {n(0.05 / mu)}, tau_sway: {n(0.05 / mu)}, tau_yaw: {n(0.05 / (mu * lam))}}}
design:
  objective: hinf
  region:                       # always a disk with a sector and a half-plane: it bounds the gain
    - {{type: half-plane, decay_rate_rad_s: {n(fr.rate(0.02))}}}
    - {{type: sector, min_damping: 0.5}}
    - {{type: disk, radius_rad_s: {n(fr.rate(10.0))}}}
  # Ten times the vessel's yaw-rate limit ({vessel.yaw_rate_limit_deg_s:g} deg/s), the thesis's margin.
  rmax_deg_s: {rmax:g}
  # max_gain: 1.0e+6            # optional bound ||K||_2 <= max_gain (plant units), for practical gains
analysis:
  rmax_rtol: 1.0e-3
"""  # noqa: E501 - the template text is written verbatim into the new spec


def observer_template(name: str, vessel_ref: str, vessel: Vessel) -> str:
    """The simplified wave-filtering observer of 4.4 (positions and heading measured) for a
    design sea state Froude-scaled from the thesis's experiments."""
    fr = _scaling_of(vessel)
    tp = round_sig(fr.time(REF_TP_S), 2)
    hs = round_sig(fr.length(REF_HS_M), 2)
    w0 = 2 * np.pi / tp
    limit = vessel.yaw_rate_limit_deg_s
    tb = round_sig(fr.time(100.0), 2)
    return f"""\
# Observer spec written by `dpdesign new observer` (schema dpdesign.observer/1; keys in
# docs/spec-reference.md).  The wave-filtering observer of thesis 4.4: low-frequency position
# and velocity estimates with the first-order wave motion notched out around w0 = 2 pi / T_p.
schema: dpdesign.observer/1
name: {name}
description: Wave-filtering observer, positions and heading measured (template).
vessel: {vessel_ref}
sea_state:
  # The design sea state: the notch sits at its peak frequency.  Froude scaling of the thesis's
  # experiment (T_p = 0.75 s, H_s = 2 cm at 1:70) gives the values below; use your site's.
  spectrum: jonswap
  peak_period_s: {tp:g}          # w0 = {w0:.3g} rad/s
  significant_height_m: {hs:g}
  gamma: 3.3
sensors:
  velocity: []                  # no velocity measurement
  acceleration: []              # add [surge, sway] for IMU-aided estimates
bias:
  time_constant_s: null         # infinite: integral action on the slowly-varying forces
wave_models:
  position:
    order: 4                    # two second-order sections per DOF (4.103)
    zeta: 5.0e-4                # nearly undamped wave model: a deep notch
    delta: 1000.0               # delta * zeta = 0.5 sets the notch width (4.101)
    omega_c_rad_s: {round_sig(1.1 * w0, 3):g}       # roll-off 1.1 w0 (w_c >= w0, 4.4.3)
free_gains:
  rule: critical-lf             # low-frequency gains from the vessel's own damping
analysis:
  rmax_rtol: 1.0e-3
consistent_observer:            # the observer of 4.3 from the same tuning, checked by Theorem 4.1
  bias_time_constant_s: {tb:g}    # Theorem 4.1 needs a finite bias time constant
  yaw_rate_range_deg_s: [{-limit:g}, {limit:g}]
"""


def scenario_template(name: str, vessel_ref: str, vessel: Vessel) -> str:
    """A set-point step in calm water on the design model with ideal wave filtering and ideal
    allocation: the smallest scenario that shows a design's response."""
    fr = _scaling_of(vessel)
    step_s = min(0.5, round_sig(fr.time(0.05), 1))
    T = round_sig(fr.time(120.0), 2)
    t_step = round_sig(0.1 * T, 2)
    ramp = round_sig(fr.time(2.0), 2)
    dy = round_sig(0.05 * fr.length(REF_LENGTH_M), 2)   # 5 % of the length
    return f"""\
# Scenario written by `dpdesign new scenario` (schema dpdesign.scenario/1; keys in
# docs/spec-reference.md).  A {dy:g} m sway step at t = {t_step:g} s in calm water: run it with
#   dpdesign simulate {name}.yaml --design GAINFILE... -o OUTDIR
schema: dpdesign.scenario/1
name: {name}
description: Sway set-point step in calm water on the design model (template).
vessel: {vessel_ref}
plant: {{model: design, nonlinear: true, coriolis: false}}   # the vessel spec's M and D
duration_s: {T:g}
analysis_start_s: 0.0
timing:
  step_s: {step_s:g}            # integration step (RK4), s; at most 0.5 s
reference:
  centre_of_rotation_m: [0.0, 0.0]
  setpoints:
    - {{time_s: 0.0, eta: [0.0, 0.0, 0.0]}}
    # eta = [North m, East m, heading deg], reached along a smooth ramp of ramp_s seconds
    - {{time_s: {t_step:g}, eta: [0.0, {dy:g}, 0.0], ramp_s: {ramp:g}}}
estimator:
  type: perfect                 # ideal wave filtering; `type: observer` with observer_spec: PATH
allocation:
  type: ideal                   # the commanded thrust is produced; `thrusters` needs them in the vessel
# waves, drift, current, wind and sensors are optional sections: see docs/spec-reference.md.
"""


def project_template(name: str) -> str:
    """A ``dpdesign.yaml`` project file for ``dpdesign build`` (keys in docs/project.md)."""
    return f"""\
# Project file written by `dpdesign new project` (schema dpdesign.project/1, docs/project.md).
# `dpdesign build` brings every output below up to date (skipping what is current);
# `dpdesign build --check` is the CI gate: regression against the golden files plus every
# certificate against the vessel's yaw-rate limit.
schema: dpdesign.project/1
name: {name}
# Design specs (controllers, observers), paths or glob patterns relative to this file.
designs:
  - specs/controllers/*.yaml
  - specs/observers/*.yaml
gains: out/gains                # where synth writes <name>.gains.yaml
golden: tests/golden            # golden gain files for `build --check` (create with --update-golden)
simulations: []
#  - scenario: specs/scenarios/step.yaml
#    designs: [my-pid]          # design names from `designs`, or gain-file paths
#    seeds: 1
#    output: out/sim/step
reports: []
#  - output: reports/main
#    designs: all               # or a list of design names / gain-file paths
#    simulations: [step]        # scenario names of the simulations above
"""


__all__ = ["TemplateKind", "vessel_template", "controller_template", "lmi_controller_template", "observer_template",
           "scenario_template", "project_template"]
