"""``dpdesign build``: bring every output of a project (:mod:`dpdesign.files.project`) up to date,
and ``build --check``, the CI gate.

A step (one design's synthesis, one simulation, one report) is current when the files it read
last time (recorded with their SHA-256 in the state file) are unchanged, its options and the
dpdesign version are the same, and its outputs are still the files it wrote; a current step is
skipped without reading its inputs.  Otherwise it runs, writes its outputs atomically and
records what it read and wrote.  Steps run in order: designs, simulations (which use the gain
files), reports (which use both); the state is saved after every step, so an interrupted build
resumes where it stopped.

``--check`` writes nothing: it re-synthesises every design, compares it with the golden files
(:mod:`dpdesign.pipeline.regress`) and checks every certified r_max against the vessel's
physical yaw-rate limit.
"""

from __future__ import annotations

import enum
import hashlib
import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from dpdesign import __version__
from dpdesign.core.atomic import write_text_atomic
from dpdesign.core.errors import InputError, SpecError
from dpdesign.core.validate import display_path
from dpdesign.files.beaufort_spec import SHIPPED_TABLE
from dpdesign.files.project import Project
from dpdesign.files.reader import SpecReader
from dpdesign.files.serialise import dump_gain_document
from dpdesign.files.specs import FileKind, file_kind, read_spec

STATE_SCHEMA = "dpdesign.build-state/1"


class Outcome(str, enum.Enum):
    BUILT = "built"
    CURRENT = "up to date"


@dataclass
class StepResult:
    step: str
    outcome: Outcome
    outputs: list[Path]
    seconds: float = 0.0


@dataclass
class BuildResult:
    steps: list[StepResult] = field(default_factory=list)
    skipped: list[tuple[Path, FileKind]] = field(default_factory=list)


def sha256_file(p: Path) -> str | None:
    try:
        return hashlib.sha256(p.read_bytes()).hexdigest()
    except OSError:
        return None


class BuildState:
    """The state file: per step, the inputs read (path -> SHA-256), the options and the outputs."""

    def __init__(self, path: Path, root: Path):
        self.path, self.root = path, root
        self.steps: dict[str, dict] = {}
        try:
            doc = json.loads(path.read_text())
            if isinstance(doc, dict) and doc.get("schema") == STATE_SCHEMA and isinstance(doc.get("steps"), dict):
                self.steps = doc["steps"]
        except (OSError, ValueError):
            pass   # no state (first build) or an unreadable one: everything is rebuilt

    def _rel(self, p: Path) -> str:
        try:
            return Path(os.path.relpath(p, self.root)).as_posix()
        except ValueError:   # pragma: no cover - another drive
            return str(p)

    def _abs(self, s: str) -> Path:
        return (self.root / s).resolve()

    def current(self, step: str, options: dict) -> bool:
        rec = self.steps.get(step)
        if not rec or rec.get("version") != __version__ or rec.get("options") != options:
            return False
        for files in (rec.get("inputs", {}), rec.get("outputs", {})):
            for f, sha in files.items():
                if sha256_file(self._abs(f)) != sha:
                    return False
        return bool(rec.get("outputs"))

    def record(self, step: str, options: dict, inputs: dict[Path, str], outputs: list[Path]) -> None:
        self.steps[step] = {"version": __version__, "options": options,
                            "inputs": {self._rel(p): s for p, s in sorted(inputs.items())},
                            "outputs": {self._rel(p): sha256_file(p) for p in sorted(outputs)}}
        write_text_atomic(self.path, json.dumps({"schema": STATE_SCHEMA, "steps": self.steps}, indent=1,
                                                sort_keys=True) + "\n")


def project_designs(project: Project, reader: SpecReader) -> tuple[list[Path], list[tuple[Path, FileKind]]]:
    """The design specs the project's ``designs`` patterns match, and the other documents they
    match (skipped and listed); a pattern with no design spec is refused."""
    specs, skipped = [], []
    for pat in project.design_patterns:
        one = replace(project, design_patterns=(pat,)).design_files()
        mine = []
        for f in one:
            kind = file_kind(reader.load(f).data) if f.suffix in (".yaml", ".yml") else FileKind.OTHER
            if kind is FileKind.DESIGN:
                mine.append(f)
            elif (f, kind) not in skipped:
                skipped.append((f, kind))
        if not mine:
            raise SpecError(str(project.path), "designs", "patterns that each match at least one design spec",
                            f"'{pat}' matches {len(one)} file(s), none a design spec")
        specs.extend(f for f in mine if f not in specs)
    return specs, skipped


def _rel(project: Project, p: Path) -> str:
    """``p`` relative to the project's folder, with forward slashes (step names, options)."""
    return Path(os.path.relpath(p, project.root)).as_posix()


def _skip_current(state: BuildState, force: bool, result: BuildResult, step: str, opts: dict, outputs: list[Path],
                  label: str, progress: Callable[[str], None]) -> bool:
    """Record and announce a current step (True), or say it must run (False)."""
    if force or not state.current(step, opts):
        return False
    result.steps.append(StepResult(step, Outcome.CURRENT, outputs))
    progress(f"build: {label}: up to date")
    return True


def _gain_path(project: Project, name: str) -> Path:
    return project.gains / f"{name}.gains.yaml"


def _resolve(project: Project, refs, names: list[str], where: str) -> list[Path]:
    out = []
    for r in refs:
        if r.gain_file is not None:
            out.append(r.gain_file)
        elif r.name in names:
            out.append(_gain_path(project, r.name))
        else:
            raise SpecError(str(project.path), where, f"a design name of the project {names} or a gain-file path",
                            f"'{r.name}'")
    return out


def build(project: Project, progress: Callable[[str], None], workers: int | None = None,
          force: bool = False) -> BuildResult:
    """Bring every output of ``project`` up to date (module docstring); ``force`` rebuilds all."""
    from dpdesign.pipeline.report import report_to_folder
    from dpdesign.pipeline.simulate import simulate_to_folder
    from dpdesign.pipeline.synth import synthesise

    state = BuildState(project.state, project.root)
    result = BuildResult()
    listing = SpecReader()     # reads each matched file once: the kind here, the name below
    specs, result.skipped = project_designs(project, listing)
    for f, kind in result.skipped:
        progress(f"build: skipping {f} ({kind.value}, not a design spec)")
    names: list[str] = []
    by_spec: dict[Path, str] = {}
    for f in specs:   # names first (cheap: the name key), so that duplicates are refused before any work
        data = listing.load(f).data
        name = data.get("name") if isinstance(data, dict) else None
        if isinstance(name, str) and name in names:
            raise SpecError(str(f), "name", "a design name not used by another spec of the project", f"'{name}'")
        names.append(str(name))
        by_spec[f] = str(name)
    for f in specs:
        name, out, step = by_spec[f], _gain_path(project, by_spec[f]), f"synth:{by_spec[f]}"
        opts = {"sampled_data": True} if project.sampled_data else {}
        if _skip_current(state, force, result, step, opts, [out], name, progress):
            continue
        t0 = time.perf_counter()
        progress(f"build: {name}: synthesising {f}")
        reader = SpecReader()
        res = synthesise(read_spec(f, reader), project.sampled_data)
        write_text_atomic(out, dump_gain_document(res.document))
        state.record(step, opts, reader.sources(), [out])
        result.steps.append(StepResult(step, Outcome.BUILT, [out], time.perf_counter() - t0))
        progress(f"build: {name}: {res.progress_line()}, wrote {out}")
    scenario_names: dict[str, Path] = {}
    for i, sim in enumerate(project.simulations):
        gains = _resolve(project, sim.designs, names, f"simulations[{i}].designs")
        opts = {"seeds": sim.seeds, "csv": sim.csv, "plots": sim.plots, "baseline": sim.baseline,
                "designs": [_rel(project, g) for g in gains]}
        scn_name = SpecReader().load(sim.scenario, kind="scenario").data.get("name")
        scenario_names[str(scn_name)] = sim.output
        step = f"simulate:{_rel(project, sim.output)}"
        if _skip_current(state, force, result, step, opts, [sim.output], f"simulation {scn_name}", progress):
            continue
        t0 = time.perf_counter()
        reader = SpecReader()
        # the scenario as the user would name it (relative to the working folder): metrics.json and
        # the report quote it
        s, files = simulate_to_folder(Path(display_path(sim.scenario)), gains, sim.seeds, sim.output,
                                      workers or os.cpu_count() or 1, sim.baseline, sim.plots, sim.csv, progress,
                                      reader=reader,
                                      on_warnings=lambda ws: [progress(f"build: WARNING: {w.file}: {w.message}")
                                                              for w in ws])
        inputs = {**reader.sources(), sim.scenario.resolve(): sha256_file(sim.scenario)}
        est = s.scenario.estimator
        if est.source is not None:
            inputs[Path(est.source).resolve()] = sha256_file(Path(est.source))
        inputs.update({g.resolve(): sha256_file(g) for g in gains})
        state.record(step, opts, inputs, files)
        result.steps.append(StepResult(step, Outcome.BUILT, files, time.perf_counter() - t0))
        progress(f"build: simulation {scn_name}: wrote {len(files)} file(s) to {sim.output}")
    for i, rep in enumerate(project.reports):
        gains = ([_gain_path(project, n) for n in names] if rep.designs is None
                 else _resolve(project, rep.designs, names, f"reports[{i}].designs"))
        sim_dirs = []
        for sname in rep.simulations:
            if sname not in scenario_names:
                raise SpecError(str(project.path), f"reports[{i}].simulations",
                                f"names of the project's simulated scenarios {sorted(scenario_names)}", f"'{sname}'")
            sim_dirs.append(scenario_names[sname])
        opts = {"baseline": rep.baseline, "sweep": rep.sweep, "designs": [_rel(project, g) for g in gains],
                "simulations": list(rep.simulations), "campaigns": [_rel(project, c) for c in rep.campaigns],
                **({"observer_loading": rep.observer_loading} if rep.observer_loading else {})}
        step = f"report:{_rel(project, rep.output)}"
        if _skip_current(state, force, result, step, opts, [rep.output], f"report {rep.output}", progress):
            continue
        t0 = time.perf_counter()
        inputs = {g.resolve(): sha256_file(g) for g in gains}
        for d in sim_dirs:
            inputs.update({f.resolve(): sha256_file(f) for f in sorted(d.rglob("*")) if f.is_file()
                           and not f.name.startswith(".")})
        for c in rep.campaigns:
            inputs[(c / "results.parquet").resolve()] = sha256_file(c / "results.parquet")
        files = report_to_folder(gains, rep.output, rep.baseline, rep.sweep, sim_dirs, progress, list(rep.campaigns),
                                 observer_loading=rep.observer_loading)
        state.record(step, opts, inputs, files)
        result.steps.append(StepResult(step, Outcome.BUILT, files, time.perf_counter() - t0))
        progress(f"build: report: wrote {len(files)} file(s) to {rep.output}")
    for cs in project.capabilities:
        from dpdesign.pipeline.capability import run_capability

        opts = {"failures": list(cs.failures) if cs.failures else "all", "directions_deg": cs.directions_deg,
                "margin": cs.margin, "campaigns": [_rel(project, c) for c in cs.campaigns]}
        step = f"capability:{_rel(project, cs.output)}"
        if _skip_current(state, force, result, step, opts, [cs.output], f"capability {cs.output}", progress):
            continue
        t0 = time.perf_counter()
        res = run_capability(cs.vessel, cs.output, cs.beaufort, cs.failures, cs.directions_deg, cs.margin,
                             campaigns=cs.campaigns)
        inputs = {cs.vessel: sha256_file(cs.vessel)}
        table = cs.beaufort or SHIPPED_TABLE
        inputs[table] = sha256_file(table)
        for c in cs.campaigns:
            inputs[(c / "results.parquet").resolve()] = sha256_file(c / "results.parquet")
        state.record(step, opts, inputs, list(res.files))
        result.steps.append(StepResult(step, Outcome.BUILT, list(res.files), time.perf_counter() - t0))
        progress(f"build: capability: {len(res.analysis.cases)} case(s) in {res.wall_s:.1f} s, wrote "
                 f"{len(res.files)} file(s) to {cs.output}")
    return result


#: ``build --check``: a limiting wind speed may differ from the committed one by this much, m/s
#: (the limit search stops within 0.01 m/s; the LP optimum is unique up to its tolerance)
CAPABILITY_TOL_M_S = 0.05


@dataclass
class CapabilityCheck:
    """One limiting wind speed of a capability analysis against the committed ``capability.json``."""

    output: str
    case: str
    direction_deg: float
    committed_m_s: float | None
    current_m_s: float

    @property
    def ok(self) -> bool:
        return self.committed_m_s is not None and abs(self.current_m_s - self.committed_m_s) <= CAPABILITY_TOL_M_S


def check_capabilities(project: Project, progress: Callable[[str], None]) -> list[CapabilityCheck]:
    """Re-run every capability analysis (in memory) and compare its limits with the committed
    ``capability.json`` of its output folder (a missing file or point fails)."""
    import json

    from dpdesign.allocation.static_capability import quasi_static_capability
    from dpdesign.files.beaufort_spec import load_beaufort
    from dpdesign.files.vessel_spec import load_vessel

    out = []
    for cs in project.capabilities:
        progress(f"check: capability {_rel(project, cs.output)}")
        cap = quasi_static_capability(load_vessel(cs.vessel), load_beaufort(cs.beaufort or SHIPPED_TABLE),
                                      np.arange(0.0, 360.0, cs.directions_deg), cs.failures, cs.margin)
        f = cs.output / "capability.json"
        committed = {}
        if f.is_file():
            doc = json.loads(f.read_text())
            committed = {(c["name"], float(p["direction_deg"])): float(p["wind_speed_m_s"])
                         for c in doc.get("cases", []) for p in c.get("points", [])}
        for c in cap.cases:
            for p in c.points:
                out.append(CapabilityCheck(_rel(project, cs.output), c.name, p.direction_deg,
                                           committed.get((c.name, p.direction_deg)), p.wind_speed_m_s))
    return out


@dataclass
class LimitCheck:
    design: str
    rmax_deg_s: float
    limit_deg_s: float

    @property
    def ok(self) -> bool:
        return bool(self.rmax_deg_s >= self.limit_deg_s)


@dataclass
class CheckResult:
    comparisons: list
    missing: list[Path]
    limits: list[LimitCheck]
    skipped: list[tuple[Path, FileKind]]
    capabilities: list[CapabilityCheck] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return (not self.missing and all(c.ok for c in self.comparisons) and all(c.ok for c in self.limits)
                and all(c.ok for c in self.capabilities))


def check(project: Project, progress: Callable[[str], None], update_golden: bool = False) -> CheckResult:
    """Re-synthesise every design, compare with the golden files and check each certified r_max
    against the vessel's yaw-rate limit; writes nothing (``update_golden``: rewrite the golden files
    instead of comparing)."""
    from dpdesign.pipeline.regress import compare_any, load_golden, synthesised_gain_file
    from dpdesign.pipeline.synth import synthesise

    if project.golden is None:
        raise SpecError(str(project.path), "golden", "a folder of golden gain files for build --check", "no key")
    reader = SpecReader()
    specs, skipped = project_designs(project, reader)
    results = []
    for f in specs:
        progress(f"check: synthesising {f}")
        results.append(synthesise(read_spec(f, reader), project.sampled_data))
    docs = [res.document for res in results]
    if update_golden:
        for res, d in zip(results, docs):
            write_text_atomic(project.golden / f"{res.name}.gains.yaml", dump_gain_document(d))
        return CheckResult([], [], [], skipped)
    comps, missing, limits = [], [], []
    for res in results:
        d = res.document
        g = project.golden / f"{res.name}.gains.yaml"
        if not g.is_file():
            missing.append(g)
        else:
            comps.extend(compare_any(load_golden(g), synthesised_gain_file(d)))
        rm, limit = res.rmax, res.yaw_rate_limit_deg_s   # the r_max the design reports (its gain file's rmax)
        if rm is not None and limit is not None:
            limits.append(LimitCheck(res.name, float(rm.rmax_deg_s), float(limit)))
        else:
            raise InputError(res.name, "rmax", "a certified r_max and the vessel's yaw-rate limit", "none")
    return CheckResult(comps, missing, limits, skipped, check_capabilities(project, progress))


__all__ = ["build", "check", "BuildResult", "StepResult", "Outcome", "CheckResult", "LimitCheck", "BuildState"]
