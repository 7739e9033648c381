"""Scenario files, ``schema: dpdesign.scenario/1``, parsed and validated into a
:class:`dpdesign.sim.scenario.Scenario` (every error names file, key, expected and found),
one small parser per section.

Keys (SI units; angles in degrees where the key says ``deg``):

======================  ================================================================
``schema``, ``name``    ``dpdesign.scenario/1``; a name without spaces
``description``         free text (optional)
``reproduces``          optional: ``thesis-table-6.3`` (head seas, 6.3) or ``thesis-fig-7.14``
                        (rudder sectors, 7.4.2): the report puts the thesis's numbers beside
                        the results of the thesis designs; absent, no thesis number is shown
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
                        ``roll_rad_per_m``, ``pitch_rad_per_m``} (:mod:`dpdesign.modelling.waves`)
``drift``               optional: ``coefficient_N_per_m2`` [surge, sway, yaw] (constant) or
                        ``omega_rad_s`` list with ``coefficient_N_per_m2`` rows (:mod:`dpdesign.modelling.environment`)
``current``             optional: ``speed_m_s``, ``direction_deg`` (Earth-fixed, towards) or
                        ``from_deg`` (Earth-fixed, coming from: the waves' convention)
``wind``                optional: keys of :class:`~dpdesign.modelling.environment.Wind` (direction
                        in ``direction_deg``, towards, or ``from_deg``, coming from); with a vessel
                        wind table (``environment.wind``) only the speed and direction are used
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
``events``              optional list of thruster failures (:mod:`dpdesign.sim.failures`):
                        {``time_s``, ``fail`` (a thruster's or a redundancy group's name),
                        ``mode`` (``zero``: thrust lost, default; ``stuck``: thrust and
                        azimuth frozen), ``detection_delay_s`` (default 0: when the allocation
                        learns of it), ``return_radius_m`` (radius of the recovery metric,
                        default 2 % of the vessel's ``length_m``)}; needs ``allocation.type:
                        thrusters``
``output``              ``baseline`` (design name for normalisation), ``csv_every`` (steps)
======================  ================================================================
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dpdesign.allocation.force import SECTOR_LAYOUTS
from dpdesign.control.reference import SetPoint
from dpdesign.core.errors import GainFileError, SpecError
from dpdesign.core.limits import MAX_SIM_STEPS, MAX_TIME_S
from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, referenced_path
from dpdesign.files.observer_gains import ObserverGainFile, observer_gain_file
from dpdesign.files.observer_spec import simulated_observer_spec
from dpdesign.files.reader import SpecReader
from dpdesign.modelling.environment import Current, DriftCoefficient, Wind
from dpdesign.modelling.plant import PLANT_KINDS
from dpdesign.modelling.vessel import Vessel
from dpdesign.modelling.waves import WAVE_BAND, SeaState, WaveResponse
from dpdesign.sim.failures import RETURN_RADIUS_OF_LENGTH, FailureEvent, FailureMode
from dpdesign.sim.scenario import (
    ACCELERATION_INPUTS,
    ALLOCATION_TYPES,
    ESTIMATORS,
    THRUST_INPUTS,
    AllocationConfig,
    ControlSettings,
    EstimatorSettings,
    OutputSettings,
    PlantSettings,
    Reference,
    Scenario,
    Sensors,
    Timing,
    Waves,
)
from dpdesign.sim.sensors import COMPENSATORS, ImuSpec, PositionSensorSpec
from dpdesign.sim.thrusters import RateLimits

SCENARIO_SCHEMA = "dpdesign.scenario/1"
#: thesis results a scenario may declare that it reproduces (its report then shows them beside ours)
REPRODUCES = ("thesis-table-6.3", "thesis-fig-7.14")

_TOP = ["schema", "name", "description", "reproduces", "vessel", "plant", "duration_s", "analysis_start_s", "timing",
        "waves", "drift", "current", "wind", "sensors", "estimator", "controller", "reference", "allocation", "events",
        "output"]


def _path(node: Node, base: str) -> Path:
    return referenced_path(node, base, "file", relative_to="the scenario")


def _plant(pl: Node | None, vessel: Vessel, f: str) -> PlantSettings:
    kind, nonlinear, coriolis = "truth", True, True
    if pl is not None:
        pl.mapping(["model", "nonlinear", "coriolis"])
        kind = pl["model"].string(PLANT_KINDS) if pl.has("model") else kind
        nonlinear = pl["nonlinear"].boolean() if pl.has("nonlinear") else nonlinear
        coriolis = pl["coriolis"].boolean() if pl.has("coriolis") else coriolis
    if kind == "truth" and vessel.truth_model is None:
        raise SpecError(f, "plant.model", "a vessel spec with a truth_model for plant model 'truth' "
                        "(or plant.model: design)", f"{vessel.source} without truth_model")
    return PlantSettings(kind=kind, nonlinear=nonlinear, coriolis=coriolis)


def _timing(tm: Node) -> Timing:
    tm.mapping(["step_s", "control_rate_hz"], ["step_s"])
    h = tm["step_s"].number(positive=True, maximum=0.5, units="s")
    rate = tm["control_rate_hz"].number(positive=True, units="Hz") if tm.has("control_rate_hz") else 1.0 / h
    ratio = 1.0 / (rate * h)
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise tm["control_rate_hz"].fail(f"a rate whose period is a whole number of steps of {h:g} s",
                                         f"{rate:g} Hz (period = {ratio:g} steps)")
    return Timing(step_s=h, control_every=int(round(ratio)))


def _waves(w: Node | None) -> Waves:
    if w is None:
        return Waves()
    w.mapping(["Hs_m", "Tp_s", "gamma", "direction_deg", "components", "response"], ["Hs_m", "Tp_s"])
    sea = SeaState(w["Hs_m"].number(positive=True, units="m"), w["Tp_s"].number(positive=True, units="s"),
                   w["gamma"].number(minimum=1.0) if w.has("gamma") else 3.3,
                   np.deg2rad(w["direction_deg"].number(units="deg")) if w.has("direction_deg") else 0.0)
    ncomp = w["components"].integer(minimum=2, maximum=5000) if w.has("components") else 200
    resp = WaveResponse()
    if w.has("response"):
        keys = ["surge_m_per_m", "sway_m_per_m", "yaw_rad_per_m", "roll_rad_per_m", "pitch_rad_per_m"]
        r = w["response"].mapping(keys)
        vals = {k: r[k].number() if r.has(k) else 0.0 for k in keys}
        resp = WaveResponse(*[vals[k] for k in keys])
    return Waves(sea=sea, n_components=ncomp, response=resp)


def _drift(d: Node | None, waves: Waves) -> DriftCoefficient | None:
    if d is None:
        return None
    d.mapping(["coefficient_N_per_m2", "omega_rad_s"], ["coefficient_N_per_m2"])
    if waves.sea is None:
        raise d.fail("no drift without waves (Newman's approximation needs the wave components)")
    if d.has("omega_rad_s"):
        om = d["omega_rad_s"].vector()
        if om.size < 2 or np.any(np.diff(om) <= 0):
            raise d["omega_rad_s"].fail("at least 2 increasing frequencies", f"{om.tolist()}")
        return DriftCoefficient(om, d["coefficient_N_per_m2"].matrix(om.size, 3, "N/m^2"))
    return DriftCoefficient(np.zeros(0), d["coefficient_N_per_m2"].vector(3, "N/m^2"))


def _current(c: Node | None) -> Current:
    if c is None:
        return Current()
    c.mapping(["speed_m_s", "direction_deg", "from_deg"], ["speed_m_s"])
    return Current(c["speed_m_s"].number(nonnegative=True, units="m/s"), _towards_rad(c))


def _towards_rad(n: Node) -> float:
    """The Earth-fixed direction a flow runs TOWARDS (rad) from ``direction_deg`` (towards) or
    ``from_deg`` (where it comes from: the waves' convention, ``direction_deg`` + 180), not both."""
    if n.has("direction_deg") and n.has("from_deg"):
        raise n.fail("one of 'direction_deg' (towards) and 'from_deg' (coming from)", "both")
    if n.has("from_deg"):
        return float(np.deg2rad(n["from_deg"].number(units="deg") + 180.0))
    return float(np.deg2rad(n["direction_deg"].number(units="deg"))) if n.has("direction_deg") else 0.0


def _wind(wn: Node | None) -> Wind:
    if wn is None:
        return Wind()
    keys = ["speed_m_s", "direction_deg", "from_deg", "rho_a", "A_T_m2", "A_L_m2", "length_m", "c_x", "c_y", "c_n"]
    wn.mapping(keys, ["speed_m_s"])
    ranges: dict[str, dict[str, Any]]
    ranges = {"speed_m_s": dict(nonnegative=True, units="m/s"), "rho_a": dict(positive=True, units="kg/m^3"),
              "A_T_m2": dict(nonnegative=True, units="m^2"), "A_L_m2": dict(nonnegative=True, units="m^2"),
              "length_m": dict(nonnegative=True, units="m")}
    kw = {k: wn[k].number(**ranges.get(k, {})) for k in keys if wn.has(k) and k not in ("direction_deg", "from_deg")}
    kw["direction_rad"] = _towards_rad(wn)
    return Wind(**kw)


def _position(p: Node, h: float, T: float) -> PositionSensorSpec:
    p.mapping(["rate_hz", "noise_std", "delay_s"])
    ns = p["noise_std"].vector(3, "m, m, deg") if p.has("noise_std") else np.zeros(3)
    if np.any(ns < 0):
        raise p["noise_std"].fail("non-negative standard deviations", f"{ns.tolist()}")
    return PositionSensorSpec(p["rate_hz"].number(positive=True, maximum=1.0 / h, units="Hz")
                              if p.has("rate_hz") else 10.0,
                              (float(ns[0]), float(ns[1]), float(np.deg2rad(ns[2]))),
                              p["delay_s"].number(nonnegative=True, maximum=T, units="s") if p.has("delay_s") else 0.0)


def _imu(i: Node, T: float) -> ImuSpec:
    keys = ["acc_noise_std", "acc_bias", "gyro_noise_std_deg_s", "compensator", "T_lp_s", "k_c", "delay_s"]
    i.mapping(keys)
    bias = i["acc_bias"].vector(2, "m/s^2") if i.has("acc_bias") else np.zeros(2)
    return ImuSpec(i["acc_noise_std"].number(nonnegative=True) if i.has("acc_noise_std") else 0.0,
                   (float(bias[0]), float(bias[1])),
                   float(np.deg2rad(i["gyro_noise_std_deg_s"].number(nonnegative=True)))
                   if i.has("gyro_noise_std_deg_s") else 0.0,
                   i["compensator"].string(COMPENSATORS) if i.has("compensator") else "dynamic",
                   i["T_lp_s"].number(positive=True) if i.has("T_lp_s") else 20.0,
                   i["k_c"].number(positive=True) if i.has("k_c") else 0.05,
                   i["delay_s"].number(nonnegative=True, maximum=T, units="s") if i.has("delay_s") else 0.0)


def _sensors(s: Node | None, h: float, T: float) -> Sensors:
    if s is None:
        return Sensors()
    s.mapping(["position", "imu"])
    return Sensors(position=_position(s["position"], h, T) if s.has("position") else PositionSensorSpec(),
                   imu=_imu(s["imu"], T) if s.has("imu") else ImuSpec())


def _estimator(e: Node | None, f: str, reader: SpecReader) -> EstimatorSettings:
    """The observer: its spec parsed (the pipeline designs it: :func:`dpdesign.pipeline.inputs.read_scenario`)
    or its gain file read (its certificates re-verified by the pipeline), once for every run of the scenario."""
    if e is None:
        return EstimatorSettings()
    e.mapping(["type", "observer_spec", "observer_gains", "thrust_input"], ["type"])
    est = e["type"].string(ESTIMATORS)
    thrust_in = "commanded"
    if e.has("thrust_input"):
        if est != "observer":
            raise e["thrust_input"].fail("no thrust_input for estimator type 'perfect' (it reads no force)",
                                         f"thrust_input with type '{est}'")
        thrust_in = e["thrust_input"].string(THRUST_INPUTS)
    if est != "observer":
        return EstimatorSettings(kind=est, thrust_input=thrust_in)
    if e.has("observer_spec") == e.has("observer_gains"):
        raise e.fail("exactly one of observer_spec or observer_gains for estimator type 'observer'")
    if e.has("observer_spec"):
        ospec = _path(e["observer_spec"], f)
        return EstimatorSettings(kind=est, observer_spec=ospec, observer_design=simulated_observer_spec(ospec, reader),
                                 thrust_input=thrust_in)
    ogains = _path(e["observer_gains"], f)
    return EstimatorSettings(kind=est, observer=_observer_gains(ogains, reader).state_space, observer_gains=ogains,
                             thrust_input=thrust_in)


def _observer_gains(path: Path, reader: SpecReader) -> ObserverGainFile:
    return reader.parsed(path, observer_gain_file, role="observer gains", kind="observer gain file",
                         error=GainFileError)


def scenario_observer_gains(scn: Scenario, reader: SpecReader) -> ObserverGainFile | None:
    """The observer gain file a scenario's estimator reads (``estimator.observer_gains``), as the
    scenario's parse read it through ``reader`` (not read again), None for any other estimator;
    its stored certificates are data (:func:`dpdesign.pipeline.inputs.verify_observer_gains`)."""
    path = scn.estimator.observer_gains
    return None if path is None else _observer_gains(path, reader)


def _controller(c: Node | None) -> ControlSettings:
    if c is None:
        return ControlSettings()
    c.mapping(["acceleration_input", "feedforward"])
    return ControlSettings(
        acceleration_input=c["acceleration_input"].string(ACCELERATION_INPUTS) if c.has("acceleration_input")
        else "estimate",
        feedforward=c["feedforward"].boolean() if c.has("feedforward") else False)


def _reference(r: Node | None) -> Reference:
    if r is None:
        return Reference()
    r.mapping(["centre_of_rotation_m", "setpoints"])
    cor = (0.0, 0.0)
    sps: tuple[SetPoint, ...] = ()
    if r.has("centre_of_rotation_m"):
        v = r["centre_of_rotation_m"].vector(2, "m")
        cor = (float(v[0]), float(v[1]))
    if r.has("setpoints"):
        out = []
        for n in r["setpoints"].list():
            n.mapping(["time_s", "eta", "ramp_s"], ["time_s", "eta"])
            e3 = n["eta"].vector(3, "m, m, deg")
            out.append(SetPoint(n["time_s"].number(nonnegative=True, maximum=MAX_TIME_S, units="s"),
                                (float(e3[0]), float(e3[1]), float(np.deg2rad(e3[2]))),
                                n["ramp_s"].number(nonnegative=True, maximum=MAX_TIME_S, units="s")
                                if n.has("ramp_s") else 0.0))
        sps = tuple(out)
    return Reference(cor_m=cor, setpoints=sps)


def _allocation(a: Node | None, vessel: Vessel, f: str) -> AllocationConfig:
    cfg = AllocationConfig()
    if a is not None:
        a.mapping(["type", "alpha_max_deg", "r_o_mN", "layout", "rate_limits"])
        alphas = cfg.alpha_max_deg
        if a.has("alpha_max_deg"):
            node = a["alpha_max_deg"]
            vals = node.vector() if isinstance(node.value, list) else np.array([node.number()])
            if vals.size == 0 or np.any(vals < 0) or np.any(vals >= 90):
                raise node.fail("sector half-widths in [0, 90) deg", f"{vals.tolist()}")
            alphas = tuple(float(x) for x in vals)
        limits = cfg.rate_limits
        if a.has("rate_limits"):
            rl = a["rate_limits"].mapping(["shaft_hz_per_s", "rudder_deg_s"])
            limits = RateLimits(rl["shaft_hz_per_s"].number(positive=True) if rl.has("shaft_hz_per_s") else np.inf,
                                float(np.deg2rad(rl["rudder_deg_s"].number(positive=True)))
                                if rl.has("rudder_deg_s") else np.inf)
        cfg = AllocationConfig(
            kind=a["type"].string(ALLOCATION_TYPES) if a.has("type") else cfg.kind,
            alpha_max_deg=alphas,
            r_o_mN=a["r_o_mN"].number(nonnegative=True, units="mN") if a.has("r_o_mN") else cfg.r_o_mN,
            layout=a["layout"].string(SECTOR_LAYOUTS) if a.has("layout") else cfg.layout,
            rate_limits=limits)
    if cfg.kind == "thrusters" and not vessel.thrusters:
        raise a.fail("allocation type 'ideal' for a vessel without thrusters", "type thrusters") \
            if a is not None else SpecError(f, "allocation.type", "'ideal' (the vessel has no thrusters)",
                                            "the default 'thrusters'")
    return cfg


def _events(ev: Node | None, vessel: Vessel, alloc: AllocationConfig, T: float) -> tuple[FailureEvent, ...]:
    """The ``events`` list: failures of thrusters or redundancy groups (module docstring)."""
    if ev is None:
        return ()
    if alloc.kind != "thrusters":
        raise ev.fail("no failure events with 'allocation.type: ideal' (there is no thruster to fail)",
                      f"{len(ev.value) if isinstance(ev.value, list) else 1} event(s)")
    if not all(t.thrust_level for t in vessel.thrusters):
        raise ev.fail("a vessel whose thrusters are all thrust-level devices (azimuth, tunnel in thrust, "
                      "propeller): the chapter-7 rudder allocation has no failure handling",
                      f"{vessel.source}: " + ", ".join(f"{t.name} ({t.type})" for t in vessel.thrusters
                                                      if not t.thrust_level))
    thr = [t.name for t in vessel.thrusters]
    groups = [g.name for g in vessel.redundancy_groups]
    out = []
    for n in ev.list(1, 100):
        n.mapping(["time_s", "fail", "mode", "detection_delay_s", "return_radius_m"], ["time_s", "fail"])
        t = n["time_s"].number(nonnegative=True, units="s")
        if t >= T:
            raise n["time_s"].fail(f"a time before the end of the run ({T:g} s)", f"{t:g} s")
        target = n["fail"].string(thr + groups)
        names = vessel.lost_with(target)
        if names is None:   # not reached: string() accepted only thruster and group names
            raise n["fail"].fail("a thruster or redundancy group of the vessel", f"'{target}'")
        if target in groups and target in thr:
            raise n["fail"].fail("a name that is not both a thruster and a redundancy group", f"'{target}'")
        mode = FailureMode(n["mode"].string([m.value for m in FailureMode])) if n.has("mode") else FailureMode.ZERO
        delay = n["detection_delay_s"].number(nonnegative=True, maximum=MAX_TIME_S, units="s") \
            if n.has("detection_delay_s") else 0.0
        if n.has("return_radius_m"):
            radius = n["return_radius_m"].number(positive=True, units="m")
        elif vessel.length_m is not None:
            radius = RETURN_RADIUS_OF_LENGTH * vessel.length_m
        else:
            raise n.fail(f"'return_radius_m' (the vessel {vessel.name!r} has no length_m for the default "
                         f"{RETURN_RADIUS_OF_LENGTH:g} L)", "no return_radius_m")
        out.append(FailureEvent(t, target, names, mode, delay, radius))
    return tuple(sorted(out, key=lambda e: e.time_s))


def _output(o: Node | None) -> OutputSettings:
    if o is None:
        return OutputSettings()
    o.mapping(["baseline", "csv_every"])
    return OutputSettings(baseline=o["baseline"].string() if o.has("baseline") else None,
                          csv_every=o["csv_every"].integer(minimum=1) if o.has("csv_every") else 1)


def load_scenario(path: str | Path, reader: SpecReader | None = None) -> Scenario:
    """Load and validate a scenario file (SpecError, exit code 2, on any problem); through
    ``reader``, parsed once however often it is loaded."""
    reader = reader or SpecReader()
    return reader.parsed(path, lambda loaded: parse_scenario(loaded, reader), role="scenario", kind="scenario")


def parse_scenario(loaded: Loaded, reader: SpecReader) -> Scenario:
    """A scenario document (keys in the module docstring), section by section."""
    f = str(loaded.path)
    root = Node(loaded.data, f)
    root.mapping(_TOP, ["schema", "name", "vessel", "duration_s", "timing"])
    expect_schema(root, SCENARIO_SCHEMA)
    name = design_name(root, "scenario")
    vessel = reader.vessel(_path(root["vessel"], f))
    plant = _plant(root.get("plant"), vessel, f)
    T = root["duration_s"].number(positive=True, units="s")
    t0 = root["analysis_start_s"].number(nonnegative=True, units="s") if root.has("analysis_start_s") else 0.0
    if t0 >= T:
        raise root["analysis_start_s"].fail(f"a start before the end of the run ({T:g} s)", f"{t0:g}")
    timing = _timing(root["timing"])
    h = timing.step_s
    if not round(T / h) >= 2:
        raise root["duration_s"].fail(f"a run of at least two steps of {h:g} s", f"{T:g} s")
    if round(T / h) > MAX_SIM_STEPS:
        raise root["duration_s"].fail(f"at most {MAX_SIM_STEPS} steps of {h:g} s ({MAX_SIM_STEPS * h:g} s)",
                                      f"{T:g} s ({T / h:.3g} steps)")
    if T - t0 < 2 * h:
        raise root["analysis_start_s"].fail(f"a start at least two steps ({2 * h:g} s) before the end ({T:g} s)",
                                            f"{t0:g}")
    waves = _waves(root.get("waves"))
    if waves.sea is not None and h > waves.sea.Tp_s / (2 * WAVE_BAND[1]):
        raise root["timing"]["step_s"].fail(
            f"a step of at most T_p / {2 * WAVE_BAND[1]:g} = {waves.sea.Tp_s / (2 * WAVE_BAND[1]):.4g} s, so that the "
            f"highest wave component ({WAVE_BAND[1]:g} w_p) is sampled above its Nyquist rate", f"{h:g} s")
    alloc = _allocation(root.get("allocation"), vessel, f)
    return Scenario(
        name=name, path=Path(loaded.path), vessel=vessel, duration_s=T, analysis_start_s=t0, timing=timing,
        plant=plant, waves=waves, drift=_drift(root.get("drift"), waves), current=_current(root.get("current")),
        wind=_wind(root.get("wind")), sensors=_sensors(root.get("sensors"), timing.step_s, T),
        estimator=_estimator(root.get("estimator"), f, reader), controller=_controller(root.get("controller")),
        reference=_reference(root.get("reference")), allocation=alloc,
        events=_events(root.get("events"), vessel, alloc, T), output=_output(root.get("output")),
        description=description_of(root), sha256=loaded.sha256,
        reproduces=root["reproduces"].string(REPRODUCES) if root.has("reproduces") else None)
