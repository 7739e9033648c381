"""Campaign files, ``schema: dpdesign.campaign/1``, parsed and validated into a
:class:`dpdesign.sim.campaign.Campaign` (every error names file, key, expected and found; keys in
docs/spec-reference.md, the ``campaign`` table).

The base scenario is read once (its observer designed or its gain file verified, as for
``dpdesign simulate``); every design is a controller gain file, checked against the scenario's
vessel.  The axes replace the base scenario's wave direction, H_s, T_p, current and wind; the
seeds are a count (0..N-1) or a list.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, referenced_path
from dpdesign.files.beaufort_spec import SHIPPED_TABLE, load_beaufort
from dpdesign.files.gainfile import load_gain_file
from dpdesign.files.reader import SpecReader
from dpdesign.files.scenario_spec import load_scenario
from dpdesign.modelling.waves import WAVE_BAND
from dpdesign.sim.campaign import Axes, Campaign, Criteria, Design, FailureSettings
from dpdesign.sim.failures import FailureMode
from dpdesign.sim.kernel import check_gains_match

CAMPAIGN_SCHEMA = "dpdesign.campaign/1"

_TOP = ["schema", "name", "description", "scenario", "designs", "duration_s", "analysis_start_s", "batch_size",
        "axes", "criteria", "drift_by_direction", "failure", "beaufort_table", "output"]
_AXES = ["direction_deg", "Hs_m", "Tp_s", "current_speed_m_s", "current_direction_deg", "wind_speed_m_s",
         "wind_direction_deg", "collinear", "failures", "beaufort", "seeds"]
#: the axes a Beaufort axis sets from its table
_BEAUFORT_SETS = ("Hs_m", "Tp_s", "current_speed_m_s", "wind_speed_m_s", "current_direction_deg", "wind_direction_deg",
                  "collinear")
_CRITERIA = ["footprint_radius_m", "thrust_utilisation", "heading_deg", "saturated_fraction", "lost_offset_m"]
#: at most this many runs in one campaign
MAX_RUNS = 1_000_000


def _values(node: Node, **checks) -> tuple[float, ...]:
    items = node.list(min_len=1, max_len=10_000)
    vals = tuple(i.number(**checks) for i in items)
    if len(set(vals)) != len(vals):
        raise node.fail("distinct values", f"{list(vals)}")
    return vals


def _seeds(node: Node) -> tuple[int, ...]:
    if isinstance(node.value, list):
        seeds = tuple(i.integer(minimum=0) for i in node.list(min_len=1, max_len=100_000))
        if len(set(seeds)) != len(seeds):
            raise node.fail("distinct seeds", f"{list(seeds)}")
        return seeds
    return tuple(range(node.integer(minimum=1, maximum=100_000)))


def _axes(a: Node, table_node: Node | None, base: str) -> Axes:
    if a.has("beaufort"):
        a.mapping(_AXES, ["direction_deg", "beaufort"])
        clash = [k for k in _BEAUFORT_SETS if a.has(k)]
        if clash:
            raise a[clash[0]].fail("no sea-state, wind or current axis beside 'beaufort' (its table sets them, "
                                   "collinear)", f"'{clash[0]}'")
        table = load_beaufort(referenced_path(table_node, base, "Beaufort table") if table_node is not None
                              else SHIPPED_TABLE)
        rows = {r.beaufort: r for r in table.rows}
        nums = []
        for n in a["beaufort"].list(min_len=1, max_len=64):
            b = n.integer(minimum=0)
            if b not in rows or rows[b].Hs_m <= 0.0:
                raise n.fail(f"a Beaufort number of the table {table.name} with waves "
                             f"({[r.beaufort for r in table.rows if r.Hs_m > 0]})", str(b))
            if b in nums:
                raise n.fail("distinct Beaufort numbers", f"a second {b}")
            nums.append(b)
        sel = [rows[b] for b in sorted(nums)]
        return Axes(direction_deg=_values(a["direction_deg"], minimum=-360.0, maximum=360.0, units="deg"),
                    Hs_m=tuple(r.Hs_m for r in sel), seeds=_seeds(a["seeds"]) if a.has("seeds") else (0,),
                    collinear=True, beaufort=tuple(sel), beaufort_table=table.name)
    if table_node is not None:
        raise table_node.fail("an 'axes.beaufort' list for the table to apply to", "none")
    a.mapping(_AXES, ["direction_deg", "Hs_m"])

    def opt(key, **checks):
        return _values(a[key], **checks) if a.has(key) else None

    collinear = a["collinear"].boolean() if a.has("collinear") else False
    if collinear:
        for k in ("current_direction_deg", "wind_direction_deg"):
            if a.has(k):
                raise a[k].fail("no wind or current direction with 'collinear: true' (they follow the waves)",
                                f"'{k}'")
    return Axes(direction_deg=_values(a["direction_deg"], minimum=-360.0, maximum=360.0, units="deg"),
                Hs_m=_values(a["Hs_m"], positive=True, units="m"),
                seeds=_seeds(a["seeds"]) if a.has("seeds") else (0,),
                Tp_s=opt("Tp_s", positive=True, units="s"),
                current_speed_m_s=opt("current_speed_m_s", nonnegative=True, units="m/s"),
                current_direction_deg=opt("current_direction_deg", units="deg"),
                wind_speed_m_s=opt("wind_speed_m_s", nonnegative=True, units="m/s"),
                wind_direction_deg=opt("wind_direction_deg", units="deg"),
                collinear=collinear)


def _failures(a: Node, scn) -> tuple[str, ...] | None:
    """``axes.failures``: ``intact``, redundancy-group and thruster names of the scenario's vessel."""
    if not a.has("failures"):
        return None
    v = scn.vessel
    node = a["failures"]
    if not (v.thrusters and all(t.thrust_level for t in v.thrusters)):
        raise node.fail("a vessel whose thrusters are all thrust-level devices (azimuth, tunnel in thrust, "
                        "propeller)", f"{v.source}")
    names = ["intact"] + [g.name for g in v.redundancy_groups] + [t.name for t in v.thrusters]
    out = []
    for n in node.list(min_len=1, max_len=64):
        x = n.string(names)
        if x in out:
            raise n.fail("distinct failure cases", f"a second '{x}'")
        out.append(x)
    return tuple(out)


def _failure_settings(root: Node, t0: float, T: float) -> FailureSettings:
    if not root.has("failure"):
        return FailureSettings(time_s=t0)
    f = root["failure"].mapping(["time_s", "mode", "detection_delay_s", "return_radius_m"])
    t = f["time_s"].number(nonnegative=True, units="s") if f.has("time_s") else t0
    if t >= T:
        raise f["time_s"].fail(f"a time before the end of the runs ({T:g} s)", f"{t:g} s")
    return FailureSettings(time_s=t,
                           mode=FailureMode(f["mode"].string([m.value for m in FailureMode])) if f.has("mode")
                           else FailureMode.ZERO,
                           detection_delay_s=(f["detection_delay_s"].number(nonnegative=True, units="s")
                                              if f.has("detection_delay_s") else 0.0),
                           return_radius_m=(f["return_radius_m"].number(positive=True, units="m")
                                            if f.has("return_radius_m") else None))


def _criteria(c: Node) -> Criteria:
    c.mapping(_CRITERIA, ["footprint_radius_m", "thrust_utilisation"])
    return Criteria(footprint_radius_m=c["footprint_radius_m"].number(positive=True, units="m"),
                    thrust_utilisation=c["thrust_utilisation"].number(positive=True, maximum=1.0),
                    heading_deg=c["heading_deg"].number(positive=True, units="deg") if c.has("heading_deg") else None,
                    saturated_fraction=(c["saturated_fraction"].number(nonnegative=True, maximum=1.0)
                                        if c.has("saturated_fraction") else None),
                    lost_offset_m=_lost(c))


def _lost(c: Node) -> float | None:
    if not c.has("lost_offset_m"):
        return None
    v = c["lost_offset_m"].number(positive=True, units="m")
    fp = c["footprint_radius_m"].number(positive=True, units="m")
    if v <= fp:
        raise c["lost_offset_m"].fail(f"a distance beyond footprint_radius_m ({fp:g} m)", f"{v:g}")
    return v


def load_campaign(path: str | Path, reader: SpecReader | None = None) -> Campaign:
    """Load and validate a campaign file (SpecError, exit code 2, on any problem); through
    ``reader``, parsed once however often it is loaded."""
    reader = reader or SpecReader()
    return reader.parsed(path, lambda loaded: parse_campaign(loaded, reader), role="campaign", kind="campaign")


def parse_campaign(loaded: Loaded, reader: SpecReader) -> Campaign:
    f = str(loaded.path)
    root = Node(loaded.data, f)
    root.mapping(_TOP, ["schema", "name", "scenario", "designs", "axes", "criteria"])
    expect_schema(root, CAMPAIGN_SCHEMA)
    name = design_name(root, "campaign")
    scn = load_scenario(referenced_path(root["scenario"], f, "scenario file"), reader)
    if scn.waves.sea is None:
        raise root["scenario"].fail("a scenario with a waves section (the campaign sweeps its sea state)",
                                    f"{scn.path} (calm water)")
    T = root["duration_s"].number(positive=True, units="s") if root.has("duration_s") else scn.duration_s
    t0 = root["analysis_start_s"].number(nonnegative=True, units="s") if root.has("analysis_start_s") else \
        min(scn.analysis_start_s, T / 3)
    if not T - t0 >= 2 * scn.step_s:
        raise root["analysis_start_s"].fail(f"a start at least two steps before the end of the run ({T:g} s)",
                                            f"{t0:g}")
    scn = replace(scn, duration_s=T, analysis_start_s=t0)
    designs: list[Design] = []
    for node in root["designs"].list(min_len=1, max_len=100):
        gpath = referenced_path(node, f, "gain file")
        law = load_gain_file(gpath)
        check_gains_match(scn, law)
        if law.name in [d.law.name for d in designs]:
            raise node.fail("gain files of distinct design names", f"a second '{law.name}'")
        designs.append(Design(law, law.sha256))
    axes = replace(_axes(root["axes"], root.get("beaufort_table"), f), failures=_failures(root["axes"], scn))
    failure = _failure_settings(root, t0, T)
    if root.has("failure") and axes.failures is None:
        raise root["failure"].fail("an 'axes.failures' list for the failure settings to apply to", "none")
    if axes.failures is not None and failure.return_radius_m is None and scn.vessel.length_m is None:
        raise root["axes"]["failures"].fail("'failure.return_radius_m' (the vessel has no length_m for the default "
                                            "recovery radius)", "no return_radius_m")
    for r in axes.beaufort or ():
        if scn.step_s > r.Tp_s / (2 * WAVE_BAND[1]):
            raise root["axes"]["beaufort"].fail("Beaufort numbers whose T_p is at least "
                                                f"{2 * WAVE_BAND[1] * scn.step_s:g} s "
                                                "(the scenario's step must sample the highest wave component)",
                                                f"{r.beaufort} (T_p {r.Tp_s:g} s)")
    if axes.Tp_s is not None:
        for tp in axes.Tp_s:
            if scn.step_s > tp / (2 * WAVE_BAND[1]):
                raise root["axes"]["Tp_s"].fail(f"periods of at least {2 * WAVE_BAND[1] * scn.step_s:g} s (the "
                                                "scenario's step must sample the highest wave component)", f"{tp:g}")
    wind_table = scn.vessel.environment is not None and scn.vessel.environment.wind is not None
    if axes.wind_speed_m_s is not None and any(axes.wind_speed_m_s) and not (scn.wind.A_T_m2 or scn.wind.A_L_m2
                                                                             or wind_table):
        raise root["axes"]["wind_speed_m_s"].fail("a scenario whose wind section gives the areas and coefficients",
                                                  f"{scn.path} without them (and no vessel wind table)")
    n = len(designs)
    for v in (axes.direction_deg, axes.Hs_m, axes.seeds, axes.Tp_s, axes.current_speed_m_s,
              axes.current_direction_deg, axes.wind_speed_m_s, axes.wind_direction_deg, axes.failures):
        n *= len(v) if v is not None else 1
    if n > MAX_RUNS:
        raise root["axes"].fail(f"at most {MAX_RUNS} runs", f"{n}")
    drift = None
    if root.has("drift_by_direction"):
        dd = root["drift_by_direction"].mapping(["surge_N_per_m2", "sway_N_per_m2", "yaw_N_per_m"],
                                                ["surge_N_per_m2", "sway_N_per_m2"])
        drift = (dd["surge_N_per_m2"].number(units="N/m^2"), dd["sway_N_per_m2"].number(units="N/m^2"),
                 dd["yaw_N_per_m"].number(units="N m/m^2") if dd.has("yaw_N_per_m") else 0.0)
    batch = root["batch_size"].integer(minimum=1, maximum=4096) if root.has("batch_size") else 64
    timeseries = False
    if root.has("output"):
        o = root["output"].mapping(["timeseries"])
        timeseries = o["timeseries"].boolean() if o.has("timeseries") else False
    return Campaign(name=name, path=Path(loaded.path), sha256=loaded.sha256, scenario=scn, designs=tuple(designs),
                    axes=axes, criteria=_criteria(root["criteria"]), batch_size=batch, timeseries=timeseries,
                    description=description_of(root), drift_by_direction=drift, failure=failure)

