"""Observer spec files, ``schema: dpdesign.observer/1`` (thesis chapter 4).

==========================================  ================================================================
``schema``                                  ``dpdesign.observer/1``
``name``                                    design name (gain file stem), no spaces or slashes
``description``                             free text (optional)
``vessel``                                  vessel spec path, relative to this file
``sea_state``                               optional ``{spectrum: jonswap, peak_period_s, significant_height_m,
                                            gamma}``; gives the default w0 = 2 pi / T_p and zeta (fit)
``sensors.velocity``                        measured body velocities, subset of [surge, sway, yaw] (Upsilon2)
``sensors.acceleration``                    measured accelerations, subset of [surge, sway, yaw] (Upsilon3)
``bias.time_constant_s``                    T_b per DOF (list of 3 or one number), s; null = infinite
                                            (pure integrator, allowed for the 4.4 observer)
``wave_models.<kind>``                      kind = position (required), velocity, acceleration (required
                                            when measured): ``order`` 2 or 4; ``omega0_rad_s``, ``zeta``
                                            (default: sea state); ``delta`` (notch width, >= 1) and
                                            ``omega_c_rad_s`` (roll-off) of (4.101); one number or one
                                            per channel.  acceleration also ``weight`` (K_f, 0..1)
``free_gains``                              optional ``{rule: critical-lf, omega_b_rad_s, zeta_b}`` (tuning module;
                                            zeta_b the damping of the low-frequency pole pair, default 1) or
                                            ``{rule: lmi, omega_b_rad_s, objective: rmax | decay | noise, iterations,
                                            gain_bound, yaw_rate_deg_s, min_decay_rate_1_s}`` (lmi_gains, lmi_noise;
                                            omega_b_rad_s gives the critical-lf starting point)
``loop_design``                             optional: choose the searched parameters for the loop
                                            (:mod:`dpdesign.files.loop_design_spec`)
``analysis.rmax_rtol``                      relative width of the observer r_max bracket (default 1e-3)
``consistent_observer``                     optional 4.3 check: ``bias_time_constant_s`` (finite, default the
                                            spec's), ``acceleration_weight`` (K43), ``yaw_rate_range_deg_s``
                                            [min, max] (default +/- the vessel's limit)
==========================================  ================================================================
"""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path

import numpy as np

from dpdesign.certify.rmax import DEFAULT_RTOL
from dpdesign.control.observer_loop import LoopObserverSpec, LoopParameter, observer_spec_at
from dpdesign.core.errors import SpecError
from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, load_yaml, referenced_file
from dpdesign.files.loop_design_spec import box_centre, parse_loop_design, searched_parameters
from dpdesign.files.reader import SpecReader
from dpdesign.modelling.spectra import JonswapFit, fit_jonswap
from dpdesign.observer.assumptions import AssumptionError
from dpdesign.observer.lmi_gains import LmiGainSpec, LmiObjective
from dpdesign.observer.model import DOF, SensorConfig
from dpdesign.observer.spec import ConsistentSpec, ObserverSpec, WaveChannelSpec
from dpdesign.observer.tuning import NotchSpec
from dpdesign.observer.wave import make_wave_model

OBSERVER_SCHEMA = "dpdesign.observer/1"
_WAVE_KEYS = ["order", "omega0_rad_s", "zeta", "delta", "omega_c_rad_s"]
_FREE_GAIN_KEYS = ["rule", "omega_b_rad_s", "zeta_b", "objective", "iterations", "gain_bound", "yaw_rate_deg_s",
                   "min_decay_rate_1_s"]
#: where each key of a wave model would be set by ``loop_design.box`` instead, and its placeholder
_WAVE_CHOSEN = {"delta": (LoopParameter.POSITION_DELTA_ZETA, LoopParameter.ACCELERATION_DELTA_ZETA),
                "omega_c_rad_s": (LoopParameter.POSITION_OMEGA_C, LoopParameter.ACCELERATION_OMEGA_C),
                "weight": (None, LoopParameter.ACCELERATION_WEIGHT)}


def _per_channel(node: Node, n: int, units: str, **kw) -> np.ndarray:
    if isinstance(node.value, list):
        v = node.vector(n, units)
        for i, x in enumerate(v):
            Node(float(x), node.file, f"{node.path}[{i}]", node.error).number(units=units, **kw)
        return v
    return np.full(n, node.number(units=units, **kw))


def _integer(node: Node, lo: int, hi: int) -> int:
    v = node.number(minimum=lo, maximum=hi)
    if v != int(v) or isinstance(node.value, bool):
        raise node.fail(f"an integer in [{lo}, {hi}]")
    return int(v)


def _dofs(node: Node) -> tuple[int, ...]:
    items = node.list(0, 3)
    idx = [DOF.index(n.string(DOF)) for n in items]
    if len(set(idx)) != len(idx):
        raise node.fail("distinct degrees of freedom", f"{node.value}")
    return tuple(sorted(idx))


def _tb_inv(node: Node | None) -> np.ndarray:
    if node is None or node.value is None:
        return np.zeros(3)
    return 1.0 / _per_channel(node, 3, "s", positive=True)


def _wave(node: Node, n: int, sea: JonswapFit | None, accel: bool,
          searched: Collection[LoopParameter] = frozenset()) -> WaveChannelSpec:
    """One wave model; a key that ``loop_design.box`` searches must be absent (a placeholder is
    used until the box centre replaces it)."""
    side = 1 if accel else 0
    chosen = {k: p for k, pair in _WAVE_CHOSEN.items() if (p := pair[side]) is not None and p in searched}
    node.mapping(_WAVE_KEYS + (["weight"] if accel else []),
                 [k for k in ("order", "delta", "omega_c_rad_s") if k not in chosen])
    for k in sorted(chosen):
        if node.has(k):
            raise node[k].fail(f"no '{k}': loop_design.box chooses it "
                               f"(loop_design.box.{chosen[k].value})")
    order = int(node["order"].number())
    if order not in (2, 4) or node["order"].value != order:
        raise node["order"].fail("2 or 4 (a cascade of one or two second-order sections, (4.98)-(4.104))")
    for key in ("omega0_rad_s", "zeta"):
        if not node.has(key) and sea is None:
            raise node.fail(f"'{key}' (or a sea_state to derive it from)", "neither", key=f"{node.path}.{key}")
    if sea is None:     # then both keys are given (refused above if not)
        w0 = _per_channel(node["omega0_rad_s"], n, "rad/s", positive=True)
        zeta = _per_channel(node["zeta"], n, "", nonnegative=True)
    else:
        w0 = _per_channel(node["omega0_rad_s"], n, "rad/s", positive=True) if node.has("omega0_rad_s") \
            else np.full(n, sea.omega0_rad_s)
        zeta = _per_channel(node["zeta"], n, "", nonnegative=True) if node.has("zeta") else np.full(n, sea.zeta)
    delta = _per_channel(node["delta"], n, "", minimum=1.0) if "delta" not in chosen \
        else np.where(zeta > 0, 1.0 / np.where(zeta > 0, zeta, 1.0), 1.0)
    if "delta" not in chosen and np.any(delta * zeta <= 0):
        raise node["delta"].fail("delta * zeta > 0 (a damped notch denominator, a stable observer)",
                                 f"delta {delta.tolist()}, zeta {zeta.tolist()}")
    wc = _per_channel(node["omega_c_rad_s"], n, "rad/s", positive=True) if "omega_c_rad_s" not in chosen \
        else np.ones(n)
    weight = None
    if accel:
        weight = _per_channel(node["weight"], n, "", minimum=0.0, maximum=1.0) if node.has("weight") else \
            np.full(n, 0.5 if "weight" in chosen else 1.0)
    return WaveChannelSpec(make_wave_model(w0, zeta, order, n), NotchSpec(delta, wc), weight)


def load_observer_spec(path: str | Path) -> ObserverSpec | LoopObserverSpec:
    """Load and validate the observer spec at ``path``."""
    return parse_observer_spec(load_yaml(path, kind="observer spec"), SpecReader())


def parse_observer_spec(loaded: Loaded, reader: SpecReader) -> ObserverSpec | LoopObserverSpec:
    """An observer spec (keys in the module docstring); structural assumptions A2b / A3b are
    checked here.  With ``loop_design`` (:mod:`dpdesign.files.loop_design_spec`) the result is a
    :class:`~dpdesign.control.observer_loop.LoopObserverSpec` whose observer spec holds the
    searched parameters at their box centre."""
    path = loaded.path
    f = str(path)
    root = Node(loaded.data, f)
    root.mapping(["schema", "name", "description", "vessel", "sea_state", "sensors", "bias", "wave_models",
                  "free_gains", "analysis", "consistent_observer", "loop_design"],
                 ["schema", "name", "vessel", "wave_models"])
    searched = searched_parameters(root)
    expect_schema(root, OBSERVER_SCHEMA)
    name = design_name(root)
    vessel = reader.vessel(referenced_file(root, "vessel", path, "vessel spec"))
    sea = None
    if root.has("sea_state"):
        ss = root["sea_state"].mapping(["spectrum", "peak_period_s", "significant_height_m", "gamma"],
                                       ["spectrum", "peak_period_s", "significant_height_m"])
        ss["spectrum"].string(["jonswap"])
        sea = fit_jonswap(ss["peak_period_s"].number(positive=True, units="s"),
                          ss["significant_height_m"].number(positive=True, units="m"),
                          ss["gamma"].number(minimum=1.0) if ss.has("gamma") else 3.3)
    vel: tuple[int, ...] = ()
    acc: tuple[int, ...] = ()
    if root.has("sensors"):
        sn = root["sensors"].mapping(["velocity", "acceleration"])
        vel = _dofs(sn["velocity"]) if sn.has("velocity") else ()
        acc = _dofs(sn["acceleration"]) if sn.has("acceleration") else ()
    sensors = SensorConfig(vel, acc)
    Tb_inv = np.zeros(3)
    if root.has("bias"):
        bn = root["bias"].mapping(["time_constant_s"])
        Tb_inv = _tb_inv(bn.get("time_constant_s"))
    wm = root["wave_models"].mapping(["position", "velocity", "acceleration"], ["position"])
    position = _wave(wm["position"], 3, sea, False, searched)
    wp = position.wave
    if wp.omega0_rad_s[0] != wp.omega0_rad_s[1] or wp.zeta[0] != wp.zeta[1] or Tb_inv[0] != Tb_inv[1]:
        raise AssumptionError("A2b", "North and East differ in w0, zeta or T_b "
                              f"(w0 {wp.omega0_rad_s[:2].tolist()}, zeta {wp.zeta[:2].tolist()}, "
                              f"1/T_b {Tb_inv[:2].tolist()})", f, "wave_models.position")
    nt = position.notch
    if nt.delta[0] != nt.delta[1] or nt.omega_c_rad_s[0] != nt.omega_c_rad_s[1]:
        raise AssumptionError("A3b", "North and East notch parameters differ, so K11 and K21 would not "
                              f"commute with R (delta {nt.delta[:2].tolist()}, w_c {nt.omega_c_rad_s[:2].tolist()})",
                              f, "wave_models.position")
    velocity = acceleration = None
    for kind, n in (("velocity", sensors.n_y2), ("acceleration", sensors.n_y3)):
        if n and not wm.has(kind):
            raise wm.fail(f"a '{kind}' wave model (the spec measures {kind})", "it missing", key=f"wave_models.{kind}")
        if not n and wm.has(kind):
            raise wm[kind].fail(f"no '{kind}' wave model (no {kind} is measured under 'sensors')")
    if sensors.n_y2:
        velocity = _wave(wm["velocity"], sensors.n_y2, sea, False)
    if sensors.n_y3:
        acceleration = _wave(wm["acceleration"], sensors.n_y3, sea, True, searched)
    omega_b = None
    zeta_b = 1.0
    lmi = None
    if root.has("free_gains"):
        fgn = root["free_gains"].mapping(_FREE_GAIN_KEYS, ["rule"])
        rule = fgn["rule"].string(["critical-lf", "lmi"])
        for key, k in (("omega_b_rad_s", LoopParameter.OMEGA_B), ("zeta_b", LoopParameter.ZETA_B)):
            if k in searched and fgn.has(key):
                raise fgn[key].fail(f"no '{key}': loop_design.box chooses it (loop_design.box.{k.value})")
        if fgn.has("omega_b_rad_s"):
            omega_b = _per_channel(fgn["omega_b_rad_s"], 3, "rad/s", positive=True)
        if fgn.has("zeta_b"):
            zeta_b = fgn["zeta_b"].number(positive=True, maximum=10.0)
        if rule == "lmi" and root.has("loop_design"):
            raise fgn["rule"].fail("rule critical-lf with loop_design (the loop design places the free gains)")
        lmi_only = [k for k in _FREE_GAIN_KEYS[3:] if fgn.has(k)]
        if rule == "critical-lf" and lmi_only:
            raise fgn[lmi_only[0]].fail("no LMI setting with rule critical-lf (it belongs to rule lmi)")
        if rule == "lmi":
            lmi = LmiGainSpec(
                objective=LmiObjective(fgn["objective"].string([o.value for o in LmiObjective]))
                if fgn.has("objective") else LmiObjective.RMAX,
                iterations=_integer(fgn["iterations"], 1, 20) if fgn.has("iterations") else 4,
                gain_bound=fgn["gain_bound"].number(minimum=1.0, maximum=1e3) if fgn.has("gain_bound") else 10.0,
                yaw_rate_rad_s=float(np.deg2rad(fgn["yaw_rate_deg_s"].number(positive=True, units="deg/s")))
                if fgn.has("yaw_rate_deg_s") else None,
                min_decay_rate_1_s=fgn["min_decay_rate_1_s"].number(positive=True, units="1/s")
                if fgn.has("min_decay_rate_1_s") else None)
            if lmi.min_decay_rate_1_s is not None and lmi.objective is not LmiObjective.NOISE:
                raise fgn["min_decay_rate_1_s"].fail("no min_decay_rate_1_s with this objective (it belongs to "
                                                     "objective noise)")
    elif LoopParameter.OMEGA_B not in searched and np.any(np.diag(np.linalg.inv(vessel.M) @ vessel.D) + Tb_inv <= 0):
        raise root.fail("free_gains.omega_b_rad_s (the default w_b = (d + 1/T_b)/2 is zero for a DOF without "
                        "damping and with an infinite bias time constant)", "no free_gains", key="free_gains")
    rtol = DEFAULT_RTOL
    if root.has("analysis"):
        an = root["analysis"].mapping(["rmax_rtol"])
        if an.has("rmax_rtol"):
            rtol = an["rmax_rtol"].number(minimum=1e-6, maximum=0.1)
    consistent = None
    if root.has("consistent_observer"):
        co = root["consistent_observer"].mapping(["bias_time_constant_s", "acceleration_weight",
                                                  "yaw_rate_range_deg_s"])
        tbi = _tb_inv(co.get("bias_time_constant_s")) if co.has("bias_time_constant_s") else Tb_inv
        aw = None
        if co.has("acceleration_weight"):
            aw = _per_channel(co["acceleration_weight"], sensors.n_y3, "", minimum=0.0, maximum=1.0)
        lim = vessel.yaw_rate_limit_rad_s
        rng = (-lim, lim)
        if co.has("yaw_rate_range_deg_s"):
            rr = co["yaw_rate_range_deg_s"].vector(2, "deg/s")
            if rr[0] > rr[1]:
                raise co["yaw_rate_range_deg_s"].fail("[min, max] with min <= max", f"{rr.tolist()}")
            rng = (float(np.deg2rad(rr[0])), float(np.deg2rad(rr[1])))
        consistent = ConsistentSpec(tbi, aw, rng)
    if LoopParameter.OMEGA_B in searched:
        omega_b = np.ones(3)
    spec = ObserverSpec(name=name, description=description_of(root),
                        path=Path(path), sha256=loaded.sha256, vessel=vessel, sea_state=sea, sensors=sensors,
                        Tb_inv=Tb_inv, position=position, velocity=velocity, acceleration=acceleration,
                        omega_b=omega_b, rmax_rtol=rtol, consistent=consistent, lmi=lmi, zeta_b=zeta_b)
    if not root.has("loop_design"):
        return spec
    if consistent is not None:
        raise root["consistent_observer"].fail("no consistent_observer with loop_design (the loop design "
                                               "chooses the 4.4 observer only)")
    targets, laws, paths = parse_loop_design(root["loop_design"], reader, vessel, sensors.n_y3 > 0,
                                             float(position.wave.zeta[0]),
                                             float(acceleration.wave.zeta[0]) if acceleration else None)
    start = {k.value: box_centre(k, *v) for k, v in targets.box.items()}
    return LoopObserverSpec(name=name, description=description_of(root), path=Path(path), sha256=loaded.sha256,
                            observer=observer_spec_at(spec, start), laws=laws, controller_specs=paths,
                            targets=targets)


def simulated_observer_spec(path, reader: SpecReader | None = None) -> ObserverSpec:
    """The observer spec a scenario's estimator designs from (``estimator.observer_spec``), parsed (through
    ``reader``: once) but not designed: a spec with ``loop_design`` is refused (its search runs in
    ``dpdesign synth``); the design is the pipeline's (:func:`dpdesign.pipeline.inputs.observer_matrices_from_spec`)."""
    reader = reader or SpecReader()
    spec = reader.parsed(path, lambda loaded: parse_observer_spec(loaded, reader), role="design",
                         kind="observer spec")
    if isinstance(spec, LoopObserverSpec):
        raise SpecError(str(path), "loop_design", "an observer spec without loop_design (its search runs in "
                         "'dpdesign synth'): name the gain file it writes with estimator.observer_gains",
                         "a loop_design section")
    return spec
