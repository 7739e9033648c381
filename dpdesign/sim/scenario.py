"""Scenario files, ``schema: dpdesign.scenario/1`` (validated at the edge with
:class:`dpdesign.validate.Node`; every error names file, key, expected and found).

Keys (SI units; angles in degrees where the key says ``deg``):

======================  ================================================================
``schema``, ``name``    ``dpdesign.scenario/1``; a name without spaces
``description``         free text (optional)
``vessel``              vessel spec path, relative to this file (design model, thrusters,
                        ``truth_model``); gain files must hold the same M and D
``plant``               ``model`` (``truth``/``design``), ``nonlinear``, ``coriolis``
``duration_s``          simulated time
``analysis_start_s``    start of the analysed window (default 0; Table 6.3: last 20 min)
``timing``              ``step_s`` base step (plant RK4, IMU, estimator), ``control_rate_hz``
                        (controller and allocation; step_s * rate must divide into 1)
``waves``               optional: ``Hs_m``, ``Tp_s``, ``gamma``, ``direction_deg`` (coming
                        from, relative to the bow, 0 = head seas), ``components``,
                        ``response`` {``surge_m_per_m``, ``sway_m_per_m``, ``yaw_rad_per_m``,
                        ``roll_rad_per_m``, ``pitch_rad_per_m``} (:mod:`.waves`)
``drift``               optional: ``coefficient_N_per_m2`` [surge, sway, yaw] (constant) or
                        ``omega_rad_s`` list with ``coefficient_N_per_m2`` rows (:mod:`.drift`)
``current``             optional: ``speed_m_s``, ``direction_deg`` (Earth-fixed, towards)
``wind``                optional: keys of :class:`~.drift.Wind` (direction in ``direction_deg``)
``sensors``             ``position`` {``rate_hz``, ``noise_std`` [m, m, deg], ``delay_s``};
                        ``imu`` {``acc_noise_std``, ``acc_bias`` [x, y], ``gyro_noise_std_deg_s``,
                        ``compensator`` (none/static/dynamic), ``T_lp_s``, ``k_c``, ``delay_s``}
``estimator``           ``type`` ``perfect`` or ``observer`` with ``observer_spec`` or
                        ``observer_gains`` (path); ``thrust_input`` (``commanded``, default:
                        the controller's tau_c; ``produced``: the thrust the thrusters
                        deliver, computed from the shaft speeds and rudder angles)
``controller``          ``acceleration_input`` (``estimate``/``imu``), ``feedforward``
``reference``           ``centre_of_rotation_m`` [x, y]; ``setpoints``: list of {``time_s``,
                        ``eta`` [x m, y m, psi deg], ``ramp_s``}
``allocation``          ``type`` (``thrusters``/``ideal``), ``alpha_max_deg`` (number, list of
                        numbers: one variant each, or null: inscribed sector), ``r_o_mN``,
                        ``layout``, ``rate_limits`` {``shaft_hz_per_s``, ``rudder_deg_s``}
``output``              ``baseline`` (design name for normalisation), ``csv_every`` (steps)
======================  ================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.allocation.force import SECTOR_LAYOUTS
from dpdesign.core.errors import SpecError
from dpdesign.core.validate import Node, design_name, expect_schema, load_yaml, resolve_relative
from dpdesign.modelling.vessel import Vessel, load_vessel
from dpdesign.modelling.environment import Current, DriftCoefficient, Wind
from dpdesign.modelling.plant import PLANT_KINDS, parse_truth_model
from dpdesign.control.reference import SetPoint
from dpdesign.sim.sensors import COMPENSATORS, ImuSpec, PositionSensorSpec
from dpdesign.sim.thrusters import RateLimits
from dpdesign.modelling.waves import SeaState, WaveResponse

SCENARIO_SCHEMA = "dpdesign.scenario/1"
ESTIMATORS = ("perfect", "observer")
THRUST_INPUTS = ("commanded", "produced")
ALLOCATION_TYPES = ("thrusters", "ideal")
_TOP = ["schema", "name", "description", "vessel", "plant", "duration_s", "analysis_start_s", "timing", "waves",
        "drift", "current", "wind", "sensors", "estimator", "controller", "reference", "allocation", "output"]


@dataclass(frozen=True)
class Scenario:
    name: str
    path: Path
    vessel: Vessel
    plant_kind: str
    nonlinear: bool
    coriolis: bool
    duration_s: float
    analysis_start_s: float
    step_s: float
    control_every: int
    sea: SeaState | None
    n_components: int
    response: WaveResponse
    drift: DriftCoefficient | None
    current: Current
    wind: Wind
    position: PositionSensorSpec
    imu: ImuSpec
    estimator: str
    observer_spec: Path | None
    observer_gains: Path | None
    acceleration_input: str
    feedforward: bool
    cor_m: tuple[float, float]
    setpoints: tuple[SetPoint, ...]
    allocation: str
    alpha_max_deg: tuple[float | None, ...]
    r_o_mN: float
    layout: str
    rate_limits: RateLimits
    baseline: str | None
    csv_every: int
    description: str = ""
    sha256: str = ""
    thrust_input: str = "commanded"

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.step_s))


def _path(node: Node, base: str) -> Path:
    p = resolve_relative(base, node.string())
    if not p.is_file():
        raise node.fail("the path of an existing file (relative to the scenario)", f"'{node.value}' (resolved to {p})")
    return p


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario file (SpecError, exit code 2, on any problem)."""
    loaded = load_yaml(path, kind="scenario")
    f = str(path)
    root = Node(loaded.data, f)
    root.mapping(_TOP, ["schema", "name", "vessel", "duration_s", "timing"])
    expect_schema(root, SCENARIO_SCHEMA)
    name = design_name(root, "scenario")
    vessel = load_vessel(_path(root["vessel"], f))

    pl = root.get("plant")
    kind, nonlinear, coriolis = "truth", True, True
    if pl is not None:
        pl.mapping(["model", "nonlinear", "coriolis"])
        kind = pl["model"].string(PLANT_KINDS) if pl.has("model") else kind
        nonlinear = pl["nonlinear"].boolean() if pl.has("nonlinear") else nonlinear
        coriolis = pl["coriolis"].boolean() if pl.has("coriolis") else coriolis
    if kind == "truth":
        if vessel.truth_model is None:
            raise SpecError(f, "plant.model", "a vessel spec with a truth_model for plant model 'truth' "
                            "(or plant.model: design)", f"{vessel.source} without truth_model")
        parse_truth_model(vessel)

    T = root["duration_s"].number(positive=True, units="s")
    t0 = root["analysis_start_s"].number(nonnegative=True, units="s") if root.has("analysis_start_s") else 0.0
    if t0 >= T:
        raise root["analysis_start_s"].fail(f"a start before the end of the run ({T:g} s)", f"{t0:g}")
    tm = root["timing"].mapping(["step_s", "control_rate_hz"], ["step_s"])
    h = tm["step_s"].number(positive=True, maximum=0.5, units="s")
    rate = tm["control_rate_hz"].number(positive=True, units="Hz") if tm.has("control_rate_hz") else 1.0 / h
    ratio = 1.0 / (rate * h)
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise tm["control_rate_hz"].fail(f"a rate whose period is a whole number of steps of {h:g} s",
                                         f"{rate:g} Hz (period = {ratio:g} steps)")

    sea, ncomp, resp = None, 0, WaveResponse()
    if root.has("waves"):
        w = root["waves"].mapping(["Hs_m", "Tp_s", "gamma", "direction_deg", "components", "response"],
                                  ["Hs_m", "Tp_s"])
        sea = SeaState(w["Hs_m"].number(positive=True, units="m"), w["Tp_s"].number(positive=True, units="s"),
                       w["gamma"].number(minimum=1.0) if w.has("gamma") else 3.3,
                       np.deg2rad(w["direction_deg"].number(units="deg")) if w.has("direction_deg") else 0.0)
        ncomp = int(w["components"].number(minimum=2, maximum=5000)) if w.has("components") else 200
        if w.has("response"):
            keys = ["surge_m_per_m", "sway_m_per_m", "yaw_rad_per_m", "roll_rad_per_m", "pitch_rad_per_m"]
            r = w["response"].mapping(keys)
            vals = {k: r[k].number() if r.has(k) else 0.0 for k in keys}
            resp = WaveResponse(*[vals[k] for k in keys])

    drift = None
    if root.has("drift"):
        d = root["drift"].mapping(["coefficient_N_per_m2", "omega_rad_s"], ["coefficient_N_per_m2"])
        if sea is None:
            raise d.fail("no drift without waves (Newman's approximation needs the wave components)")
        if d.has("omega_rad_s"):
            om = d["omega_rad_s"].vector()
            if om.size < 2 or np.any(np.diff(om) <= 0):
                raise d["omega_rad_s"].fail("at least 2 increasing frequencies", f"{om.tolist()}")
            drift = DriftCoefficient(om, d["coefficient_N_per_m2"].matrix(om.size, 3, "N/m^2"))
        else:
            drift = DriftCoefficient(np.zeros(0), d["coefficient_N_per_m2"].vector(3, "N/m^2"))

    current = Current()
    if root.has("current"):
        c = root["current"].mapping(["speed_m_s", "direction_deg"], ["speed_m_s"])
        current = Current(c["speed_m_s"].number(nonnegative=True, units="m/s"),
                          np.deg2rad(c["direction_deg"].number()) if c.has("direction_deg") else 0.0)
    wind = Wind()
    if root.has("wind"):
        keys = ["speed_m_s", "direction_deg", "rho_a", "A_T_m2", "A_L_m2", "length_m", "c_x", "c_y", "c_n"]
        wn = root["wind"].mapping(keys, ["speed_m_s"])
        kw = {k: wn[k].number() for k in keys if wn.has(k) and k != "direction_deg"}
        if wn.has("direction_deg"):
            kw["direction_rad"] = float(np.deg2rad(wn["direction_deg"].number()))
        wind = Wind(**kw)

    pos, imu = PositionSensorSpec(), ImuSpec()
    if root.has("sensors"):
        s = root["sensors"].mapping(["position", "imu"])
        if s.has("position"):
            p = s["position"].mapping(["rate_hz", "noise_std", "delay_s"])
            ns = p["noise_std"].vector(3, "m, m, deg") if p.has("noise_std") else np.zeros(3)
            if np.any(ns < 0):
                raise p["noise_std"].fail("non-negative standard deviations", f"{ns.tolist()}")
            pos = PositionSensorSpec(p["rate_hz"].number(positive=True, maximum=1.0 / h, units="Hz")
                                     if p.has("rate_hz") else 10.0,
                                     (float(ns[0]), float(ns[1]), float(np.deg2rad(ns[2]))),
                                     p["delay_s"].number(nonnegative=True, units="s") if p.has("delay_s") else 0.0)
        if s.has("imu"):
            keys = ["acc_noise_std", "acc_bias", "gyro_noise_std_deg_s", "compensator", "T_lp_s", "k_c", "delay_s"]
            i = s["imu"].mapping(keys)
            bias = i["acc_bias"].vector(2, "m/s^2") if i.has("acc_bias") else np.zeros(2)
            imu = ImuSpec(i["acc_noise_std"].number(nonnegative=True) if i.has("acc_noise_std") else 0.0,
                          (float(bias[0]), float(bias[1])),
                          float(np.deg2rad(i["gyro_noise_std_deg_s"].number(nonnegative=True)))
                          if i.has("gyro_noise_std_deg_s") else 0.0,
                          i["compensator"].string(COMPENSATORS) if i.has("compensator") else "dynamic",
                          i["T_lp_s"].number(positive=True) if i.has("T_lp_s") else 20.0,
                          i["k_c"].number(positive=True) if i.has("k_c") else 0.05,
                          i["delay_s"].number(nonnegative=True) if i.has("delay_s") else 0.0)

    est, ospec, ogains, thrust_in = "perfect", None, None, "commanded"
    if root.has("estimator"):
        e = root["estimator"].mapping(["type", "observer_spec", "observer_gains", "thrust_input"], ["type"])
        est = e["type"].string(ESTIMATORS)
        if e.has("thrust_input"):
            if est != "observer":
                raise e["thrust_input"].fail("no thrust_input for estimator type 'perfect' (it reads no force)",
                                             f"thrust_input with type '{est}'")
            thrust_in = e["thrust_input"].string(THRUST_INPUTS)
        if est == "observer":
            if e.has("observer_spec") == e.has("observer_gains"):
                raise e.fail("exactly one of observer_spec or observer_gains for estimator type 'observer'")
            if e.has("observer_spec"):
                ospec = _path(e["observer_spec"], f)
            else:
                ogains = _path(e["observer_gains"], f)

    acc_in, ff = "estimate", False
    if root.has("controller"):
        c = root["controller"].mapping(["acceleration_input", "feedforward"])
        acc_in = c["acceleration_input"].string(("estimate", "imu")) if c.has("acceleration_input") else acc_in
        ff = c["feedforward"].boolean() if c.has("feedforward") else ff

    cor, sps = (0.0, 0.0), ()
    if root.has("reference"):
        r = root["reference"].mapping(["centre_of_rotation_m", "setpoints"])
        if r.has("centre_of_rotation_m"):
            v = r["centre_of_rotation_m"].vector(2, "m")
            cor = (float(v[0]), float(v[1]))
        if r.has("setpoints"):
            out = []
            for n in r["setpoints"].list():
                n.mapping(["time_s", "eta", "ramp_s"], ["time_s", "eta"])
                e3 = n["eta"].vector(3, "m, m, deg")
                out.append(SetPoint(n["time_s"].number(nonnegative=True, units="s"),
                                    (float(e3[0]), float(e3[1]), float(np.deg2rad(e3[2]))),
                                    n["ramp_s"].number(nonnegative=True, units="s") if n.has("ramp_s") else 0.0))
            sps = tuple(out)

    atype, alphas, r_o, layout, limits = "thrusters", (None,), 1.5, "inward", RateLimits()
    if root.has("allocation"):
        a = root["allocation"].mapping(["type", "alpha_max_deg", "r_o_mN", "layout", "rate_limits"])
        atype = a["type"].string(ALLOCATION_TYPES) if a.has("type") else atype
        if a.has("alpha_max_deg"):
            node = a["alpha_max_deg"]
            vals = node.vector() if isinstance(node.value, list) else np.array([node.number()])
            if vals.size == 0 or np.any(vals < 0) or np.any(vals >= 90):
                raise node.fail("sector half-widths in [0, 90) deg", f"{vals.tolist()}")
            alphas = tuple(float(x) for x in vals)
        r_o = a["r_o_mN"].number(nonnegative=True, units="mN") if a.has("r_o_mN") else r_o
        layout = a["layout"].string(SECTOR_LAYOUTS) if a.has("layout") else layout
        if a.has("rate_limits"):
            rl = a["rate_limits"].mapping(["shaft_hz_per_s", "rudder_deg_s"])
            limits = RateLimits(rl["shaft_hz_per_s"].number(positive=True) if rl.has("shaft_hz_per_s") else np.inf,
                                float(np.deg2rad(rl["rudder_deg_s"].number(positive=True)))
                                if rl.has("rudder_deg_s") else np.inf)
    if atype == "thrusters" and not vessel.thrusters:
        raise root["allocation"].fail("allocation type 'ideal' for a vessel without thrusters", "type thrusters") \
            if root.has("allocation") else SpecError(f, "allocation.type", "'ideal' (the vessel has no thrusters)",
                                                     "the default 'thrusters'")

    baseline, every = None, 1
    if root.has("output"):
        o = root["output"].mapping(["baseline", "csv_every"])
        baseline = o["baseline"].string() if o.has("baseline") else None
        every = int(o["csv_every"].number(minimum=1)) if o.has("csv_every") else 1

    return Scenario(name, Path(path), vessel, kind, nonlinear, coriolis, T, t0, h, int(round(ratio)), sea, ncomp,
                    resp, drift, current, wind, pos, imu, est, ospec, ogains, acc_in, ff, cor, sps, atype, alphas,
                    r_o, layout, limits, baseline, every,
                    root["description"].string() if root.has("description") else "", loaded.sha256, thrust_in)
