"""The ``loop_design`` section of an observer spec (:mod:`dpdesign.control.observer_loop`): the
controllers of the loop, the targets and the search box.

==========================================  ================================================================
``loop_design.controllers``                 controller spec paths (pole-placement or lmi, relative to this
                                            file), one or more: the cost is the largest in-loop
                                            ||w1 -> x||_inf over them
``loop_design.lf_gain_max``                 bound on |y_i -> i^| (i = x, y, psi) below ``lf_band_fraction``
                                            w0 (default 1.05)
``loop_design.lf_band_fraction``            top of that band as a fraction of w0 (default 0.2)
``loop_design.notch_depth_max``             bound on |y_i -> i^(j w0)| (default 1e-3)
``loop_design.acceleration_leak_max``       optional bound on |y_a -> a^| over the wave band for each
                                            measured acceleration
``loop_design.wave_band``                   [lo, hi] multiples of w0 (default [0.5, 3.0])
``loop_design.acceleration_error_gain_max`` optional bound on the in-loop ||e_a -> eta_i||_inf (an error of
                                            a measured acceleration to the position), m/(m/s^2)
``loop_design.thrust_noise_max``            optional bound on the in-loop H2 norm from white noise on the North
                                            (East) position measurement to tau1 (tau2)
``loop_design.yaw_rate_deg_s``              r_max target (default the vessel's yaw-rate limit)
``loop_design.box.<parameter>``             [min, max] of a searched parameter: ``acceleration_weight``,
                                            ``omega_b_rad_s``, ``zeta_b``, ``position_omega_c_rad_s``,
                                            ``position_delta_zeta``, ``acceleration_omega_c_rad_s``,
                                            ``acceleration_delta_zeta``; a searched parameter is not given
                                            under wave_models / free_gains
``loop_design.search``                      ``grid_points`` (1..5, default 3), ``local_iterations``
                                            (default 40), ``step_min`` (default 1/64), ``tradeoff_points``
                                            (default 7), ``tradeoff_rtol`` (default 2e-2), ``screen_rtol``
                                            (default 0.1)
==========================================  ================================================================
"""

from __future__ import annotations

import numpy as np

from dpdesign.control.backstepping import METHOD as BACKSTEPPING_METHOD
from dpdesign.control.law import ControlLaw
from dpdesign.control.lmi.design import METHOD as LMI_METHOD
from dpdesign.control.lmi.design import design_dp_lmi
from dpdesign.control.observer_loop import LoopParameter, LoopTargets
from dpdesign.control.pole_placement import design_pole_placement
from dpdesign.core.validate import Node, referenced_path
from dpdesign.files.controller_spec import parse_pole_placement
from dpdesign.files.lmi_spec import parse_dp_lmi_spec
from dpdesign.files.reader import SpecReader
from dpdesign.modelling.vessel import Vessel

LOOP_KEYS = ["controllers", "lf_gain_max", "lf_band_fraction", "notch_depth_max", "acceleration_leak_max",
             "wave_band", "acceleration_error_gain_max", "thrust_noise_max", "yaw_rate_deg_s", "box", "search"]
SEARCH_KEYS = ["grid_points", "local_iterations", "step_min", "tradeoff_points", "tradeoff_rtol", "screen_rtol"]
#: where a searched parameter would otherwise be given (key path under the observer spec)
GIVEN_AT = {LoopParameter.ACCELERATION_WEIGHT: ("wave_models.acceleration", "weight"),
            LoopParameter.OMEGA_B: ("free_gains", "omega_b_rad_s"),
            LoopParameter.ZETA_B: ("free_gains", "zeta_b"),
            LoopParameter.POSITION_OMEGA_C: ("wave_models.position", "omega_c_rad_s"),
            LoopParameter.POSITION_DELTA_ZETA: ("wave_models.position", "delta"),
            LoopParameter.ACCELERATION_OMEGA_C: ("wave_models.acceleration", "omega_c_rad_s"),
            LoopParameter.ACCELERATION_DELTA_ZETA: ("wave_models.acceleration", "delta")}


def _int(node: Node, lo: int, hi: int) -> int:
    v = node.number(minimum=lo, maximum=hi)
    if v != int(v) or isinstance(node.value, bool):
        raise node.fail(f"an integer in [{lo}, {hi}]")
    return int(v)


def searched_parameters(root: Node) -> set[LoopParameter]:
    """The parameters named under ``loop_design.box`` (validated later by :func:`parse_loop_design`)."""
    if not root.has("loop_design") or not isinstance(root["loop_design"].value, dict):
        return set()
    box = root["loop_design"].get("box")
    if box is None or not isinstance(box.value, dict):
        return set()
    return {LoopParameter(k) for k in box.value if k in {p.value for p in LoopParameter}}


def box_centre(k: LoopParameter, lo: float, hi: float) -> float:
    """The starting value of a searched parameter (the spec is designed there only as a placeholder)."""
    return 0.5 * (lo + hi) if not k.log_scale else float(np.sqrt(lo * hi))


def parse_box(node: Node, has_acceleration: bool, zeta_p: float, zeta_a: float | None) -> dict:
    box: dict[LoopParameter, tuple[float, float]] = {}
    node.mapping([p.value for p in LoopParameter])
    for key, sub in node.items():
        k = LoopParameter(key)
        if k.needs_acceleration and not has_acceleration:
            raise sub.fail(f"no '{key}' (no acceleration is measured under 'sensors')")
        v = sub.vector(2)
        lo, hi = float(v[0]), float(v[1])
        if not lo < hi:
            raise sub.fail("[min, max] with min < max", f"{v.tolist()}")
        if k is LoopParameter.ACCELERATION_WEIGHT:
            if lo < 0 or hi >= 1:
                raise sub.fail("0 <= min < max < 1 (K_f of (4.80); K_f = 1 leaves the bias unobservable)",
                               f"{v.tolist()}")
        elif lo <= 0:
            raise sub.fail("a positive [min, max] (searched on a logarithmic scale)", f"{v.tolist()}")
        z = {LoopParameter.POSITION_DELTA_ZETA: zeta_p, LoopParameter.ACCELERATION_DELTA_ZETA: zeta_a}.get(k)
        if z is not None and z <= 0:
            raise sub.fail(f"no '{key}' for a wave model with zeta = 0 (delta = delta zeta / zeta)")
        if z is not None and lo < z:
            raise sub.fail(f"min >= zeta = {z:g} (delta = delta zeta / zeta >= 1, (4.101))", f"{v.tolist()}")
        box[k] = (lo, hi)
    if not box:
        raise node.fail("at least one searched parameter", "an empty mapping")
    return box


def loop_law(node: Node, reader: SpecReader, vessel: Vessel) -> ControlLaw:
    """The control law of one controller spec of the loop (designed, not analysed further)."""
    p = referenced_path(node, node.file, "controller spec")
    method = reader.load(p, kind="controller spec").data.get("method")
    if method == BACKSTEPPING_METHOD:
        raise node.fail("a pole-placement or lmi controller spec (the backstepping law is not the linear "
                        "one of the output-feedback loop away from r = 0)", "method 'backstepping'")
    if method == LMI_METHOD:
        d = design_dp_lmi(reader.parsed(p, lambda ld: parse_dp_lmi_spec(ld, reader), role="design",
                                        kind="controller spec")).design
    else:
        d = design_pole_placement(reader.parsed(p, lambda ld: parse_pole_placement(ld, reader), role="design",
                                                kind="controller spec"))
    for key, mine, theirs in (("M", vessel.M, d.vessel.M), ("D", vessel.D, d.vessel.D), ("G", vessel.G, d.vessel.G)):
        if not np.allclose(mine, theirs, rtol=1e-12, atol=0.0):
            raise node.fail(f"a controller designed for the observer's vessel model ({key} of {vessel.source})",
                            f"{key} = {np.asarray(theirs).tolist()}")
    return ControlLaw(name=d.name, M=d.vessel.M, D=d.vessel.D, G=d.vessel.G, Ki=d.Ki, Kp=d.Kp, Kd=d.Kd,
                      Ka=d.Ka, filter=d.filter, path=p, method=d.method)


def parse_loop_design(node: Node, reader: SpecReader, vessel: Vessel, has_acceleration: bool, zeta_p: float,
                      zeta_a: float | None) -> tuple[LoopTargets, tuple[ControlLaw, ...], tuple[str, ...]]:
    """Targets, laws and controller paths (as written) of ``loop_design`` (module docstring)."""
    node.mapping(LOOP_KEYS, ["controllers", "box"])
    items = node["controllers"].list(1, 8)
    laws = tuple(loop_law(c, reader, vessel) for c in items)
    names = [g.name for g in laws]
    if len(set(names)) != len(names):
        raise node["controllers"].fail("controllers of distinct names", f"{names}")
    kw: dict = {}
    if node.has("lf_gain_max"):
        kw["lf_gain_max"] = node["lf_gain_max"].number(minimum=1.0, maximum=10.0)
    if node.has("lf_band_fraction"):
        kw["lf_band_fraction"] = node["lf_band_fraction"].number(positive=True, maximum=0.9)
    if node.has("notch_depth_max"):
        kw["notch_depth_max"] = node["notch_depth_max"].number(positive=True, maximum=1.0)
    if node.has("acceleration_leak_max"):
        if not has_acceleration:
            raise node["acceleration_leak_max"].fail("no acceleration_leak_max (no acceleration is measured)")
        kw["acceleration_leak_max"] = node["acceleration_leak_max"].number(positive=True)
    if node.has("acceleration_error_gain_max"):
        if not has_acceleration:
            raise node["acceleration_error_gain_max"].fail("no acceleration_error_gain_max (no acceleration is "
                                                           "measured)")
        kw["acceleration_error_gain_max"] = node["acceleration_error_gain_max"].number(positive=True,
                                                                                    units="m/(m/s^2)")
    if node.has("thrust_noise_max"):
        kw["thrust_noise_max"] = node["thrust_noise_max"].number(positive=True)
    if node.has("wave_band"):
        b = node["wave_band"].vector(2)
        if not 0 < b[0] < b[1]:
            raise node["wave_band"].fail("[lo, hi] multiples of w0 with 0 < lo < hi", f"{b.tolist()}")
        kw["wave_band"] = (float(b[0]), float(b[1]))
    if node.has("yaw_rate_deg_s"):
        kw["yaw_rate_rad_s"] = float(np.deg2rad(node["yaw_rate_deg_s"].number(positive=True, units="deg/s")))
    kw["box"] = parse_box(node["box"], has_acceleration, zeta_p, zeta_a)
    if node.has("search"):
        sn = node["search"].mapping(SEARCH_KEYS)
        if sn.has("grid_points"):
            kw["grid_points"] = _int(sn["grid_points"], 1, 5)
        if sn.has("local_iterations"):
            kw["local_iterations"] = _int(sn["local_iterations"], 0, 500)
        if sn.has("step_min"):
            kw["step_min"] = sn["step_min"].number(positive=True, maximum=0.5)
        if sn.has("tradeoff_points"):
            kw["tradeoff_points"] = _int(sn["tradeoff_points"], 0, 25)
        if sn.has("tradeoff_rtol"):
            kw["tradeoff_rtol"] = sn["tradeoff_rtol"].number(minimum=1e-4, maximum=0.5)
        if sn.has("screen_rtol"):
            kw["screen_rtol"] = sn["screen_rtol"].number(minimum=1e-4, maximum=0.5)
    if kw.get("grid_points", 3) ** len(kw["box"]) > 4096:
        raise node.fail("at most 4096 grid points (grid_points ** number of searched parameters)",
                                  f"{kw.get('grid_points', 3)} ** {len(kw['box'])}",
                                  key=f"{node.path}.search.grid_points")
    return LoopTargets(**kw), laws, tuple(c.string() for c in items)
