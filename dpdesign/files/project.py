"""Project files, ``dpdesign.yaml`` (``schema: dpdesign.project/1``): the designs, simulations and
reports of a repository, for ``dpdesign build`` (:mod:`dpdesign.pipeline.build`).

Keys (paths relative to the project file; docs/project.md has a worked example):

======================  ================================================================
``schema``, ``name``    ``dpdesign.project/1``; the project's name
``description``         free text (optional)
``designs``             list of design spec paths or glob patterns (``specs/controllers/*.yaml``);
                        documents that are not design specs (vessels, scenarios, gain files) are
                        skipped, a pattern that matches no design spec is refused
``gains``               folder of the gain files ``synth`` writes (default ``out/gains``)
``golden``              folder of the golden gain files that ``build --check`` compares with
                        (optional; ``build --update-golden`` writes them)
``sampled_data``        true: every controller is also certified as the sampled loop the simulator
                        runs (``dpdesign synth --sampled``: the gain file's ``sampled_data``
                        section, T_max at the reported r_max and at the yaw-rate limit; default
                        false)
``simulations``         list of {``scenario`` path, ``designs`` (names of designs above, or gain-file
                        paths), ``seeds`` (default 1), ``output`` folder, ``csv`` (default false),
                        ``plots`` (default true), ``baseline`` (a design name, optional)}
``reports``             list of {``output`` folder, ``designs`` (``all`` or a list of names or
                        gain-file paths), ``simulations`` (scenario names of the simulations above),
                        ``baseline``, ``sweep`` (T_f sweep, default true), ``observer_loading``
                        (``first`` or ``all``: each observer over the loading set with the first /
                        every controller of its model; default none)}
``capabilities``        list of {``vessel`` path, ``output`` folder, ``failures`` (``all``, default, or a
                        list of group / thruster names), ``directions_deg`` (step, default 10),
                        ``beaufort`` (table path, default the shipped WMO table), ``margin``
                        (default 0), ``campaigns`` (campaign folders over the table's Beaufort
                        environments for the static-vs-dynamic figure)}: quasi-static capability
                        analyses (``dpdesign capability``); ``build --check`` re-runs them and holds
                        each limiting wind speed to the committed ``capability.json``
``state``               where ``build`` records the content hashes of what it built (default
                        ``.dpdesign/build-state.json``)
======================  ================================================================
"""

from __future__ import annotations

import glob
from dataclasses import dataclass
from pathlib import Path

from dpdesign.core.errors import SpecError
from dpdesign.core.validate import Loaded, Node, description_of, design_name, expect_schema, load_yaml, safe_name

PROJECT_SCHEMA = "dpdesign.project/1"
PROJECT_FILE = "dpdesign.yaml"
ALL = "all"


@dataclass(frozen=True)
class DesignRef:
    """A design in a simulation or report: a design of the project by ``name``, or a gain file."""

    name: str | None = None
    gain_file: Path | None = None


@dataclass(frozen=True)
class SimulationStep:
    scenario: Path
    designs: tuple[DesignRef, ...]
    seeds: int
    output: Path
    csv: bool = False
    plots: bool = True
    baseline: str | None = None


@dataclass(frozen=True)
class ReportStep:
    output: Path
    designs: tuple[DesignRef, ...] | None      # None: every design of the project
    simulations: tuple[str, ...] = ()
    baseline: str | None = None
    sweep: bool = True
    #: ``dpdesign campaign -o DIR`` folders whose capability summary the report includes
    campaigns: tuple[Path, ...] = ()
    #: the observers over the loading set: each observer with the ``first`` or ``all`` controllers of its
    #: model that have one (None: not in the report)
    observer_loading: str | None = None


#: the values of ``reports[].observer_loading``
OBSERVER_LOADING = ("first", "all")


@dataclass(frozen=True)
class CapabilityStep:
    """A quasi-static capability analysis of the project (``dpdesign capability``)."""

    vessel: Path
    output: Path
    failures: tuple[str, ...] | None = None       # None: every redundancy group
    directions_deg: float = 10.0
    beaufort: Path | None = None
    margin: float = 0.0
    campaigns: tuple[Path, ...] = ()


@dataclass(frozen=True)
class Project:
    name: str
    root: Path
    path: Path
    description: str
    design_patterns: tuple[str, ...]
    gains: Path
    golden: Path | None
    simulations: tuple[SimulationStep, ...]
    reports: tuple[ReportStep, ...]
    state: Path
    capabilities: tuple[CapabilityStep, ...] = ()
    #: certify every controller's sampled-data loop too (``synth --sampled``)
    sampled_data: bool = False

    def design_files(self) -> list[Path]:
        """Every file the ``designs`` patterns match, in order, each once."""
        out: list[Path] = []
        for pat in self.design_patterns:
            for f in sorted(glob.glob(str(self.root / pat), recursive=True)):
                p = Path(f)
                if p.is_file() and p not in out:
                    out.append(p)
        return out


def _folder(node: Node, root: Path) -> Path:
    s = node.string()
    if not s.strip() or any(ord(c) < 32 for c in s):
        raise node.fail("a folder path relative to the project file")
    return (root / s).resolve() if not Path(s).is_absolute() else Path(s)


def _existing_folder(node: Node, root: Path) -> Path:
    p = _folder(node, root)
    if not (p / "results.parquet").is_file():
        raise node.fail("a 'dpdesign campaign -o DIR' output folder (with results.parquet), relative to the "
                        "project file", f"'{node.value}' (resolved to {p})")
    return p


def _existing_file(node: Node, root: Path, what: str) -> Path:
    p = (root / node.string()).resolve()
    if not p.is_file():
        raise node.fail(f"the path of an existing {what} (relative to the project file)",
                        f"'{node.value}' (resolved to {p}, which does not exist)")
    return p


def _design_refs(node: Node, root: Path) -> tuple[DesignRef, ...]:
    refs = []
    for item in node.list(min_len=1):
        s = item.string()
        if s.endswith(".yaml") or "/" in s:
            p = (root / s).resolve()
            if not p.is_file():
                raise item.fail("a design name of the project or the path of an existing gain file",
                                f"'{s}' (resolved to {p}, which does not exist)")
            refs.append(DesignRef(gain_file=p))
        else:
            refs.append(DesignRef(name=safe_name(item, "design name")))
    return tuple(refs)


def parse_project(loaded: Loaded) -> Project:
    """A project document (keys in the module docstring)."""
    root_node = Node(loaded.data, str(loaded.path))
    root_node.mapping(["schema", "name", "description", "designs", "gains", "golden", "simulations", "reports",
                       "capabilities", "state", "sampled_data"], ["schema", "name", "designs"])
    expect_schema(root_node, PROJECT_SCHEMA)
    name = design_name(root_node, "project")
    root = Path(loaded.path).resolve().parent
    patterns = tuple(n.string() for n in root_node["designs"].list(min_len=1))
    gains = _folder(root_node["gains"], root) if root_node.has("gains") else (root / "out" / "gains").resolve()
    golden = _folder(root_node["golden"], root) if root_node.has("golden") else None
    sims = []
    for n in (root_node["simulations"].list() if root_node.has("simulations") else []):
        n.mapping(["scenario", "designs", "seeds", "output", "csv", "plots", "baseline"],
                  ["scenario", "designs", "output"])
        scen = (root / n["scenario"].string()).resolve()
        if not scen.is_file():
            raise n["scenario"].fail("the path of an existing scenario spec (relative to the project file)",
                                     f"'{n['scenario'].value}' (resolved to {scen}, which does not exist)")
        sims.append(SimulationStep(
            scenario=scen, designs=_design_refs(n["designs"], root),
            seeds=n["seeds"].integer(minimum=1, maximum=1000) if n.has("seeds") else 1,
            output=_folder(n["output"], root), csv=n["csv"].boolean() if n.has("csv") else False,
            plots=n["plots"].boolean() if n.has("plots") else True,
            baseline=safe_name(n["baseline"], "design name") if n.has("baseline") else None))
    reports = []
    for n in (root_node["reports"].list() if root_node.has("reports") else []):
        n.mapping(["output", "designs", "simulations", "baseline", "sweep", "campaigns", "observer_loading"],
                  ["output"])
        designs = None
        if n.has("designs") and n["designs"].value != ALL:
            designs = _design_refs(n["designs"], root)
        reports.append(ReportStep(
            output=_folder(n["output"], root), designs=designs,
            simulations=tuple(safe_name(s, "scenario name") for s in n["simulations"].list())
            if n.has("simulations") else (),
            baseline=safe_name(n["baseline"], "design name") if n.has("baseline") else None,
            sweep=n["sweep"].boolean() if n.has("sweep") else True,
            campaigns=tuple(_existing_folder(c, root) for c in n["campaigns"].list()) if n.has("campaigns") else (),
            observer_loading=n["observer_loading"].string(list(OBSERVER_LOADING)) if n.has("observer_loading")
            else None))
    caps = []
    for n in (root_node["capabilities"].list() if root_node.has("capabilities") else []):
        n.mapping(["vessel", "output", "failures", "directions_deg", "beaufort", "margin", "campaigns"],
                  ["vessel", "output"])
        vessel = _existing_file(n["vessel"], root, "vessel spec")
        fails = None
        if n.has("failures") and n["failures"].value != ALL:
            fails = tuple(x.string() for x in n["failures"].list(min_len=1))
        caps.append(CapabilityStep(
            vessel=vessel, output=_folder(n["output"], root), failures=fails,
            directions_deg=n["directions_deg"].number(positive=True, maximum=90.0, units="deg")
            if n.has("directions_deg") else 10.0,
            beaufort=_existing_file(n["beaufort"], root, "Beaufort table") if n.has("beaufort") else None,
            margin=n["margin"].number(nonnegative=True, maximum=0.99) if n.has("margin") else 0.0,
            campaigns=tuple(_existing_folder(c, root) for c in n["campaigns"].list()) if n.has("campaigns") else ()))
    outputs = [s.output for s in sims] + [r.output for r in reports] + [c.output for c in caps]
    if len(set(outputs)) != len(outputs):
        raise root_node.fail("a distinct output folder per simulation and report", f"{[str(o) for o in outputs]}",
                             key="simulations")
    state = (root / root_node["state"].string()).resolve() if root_node.has("state") else \
        (root / ".dpdesign" / "build-state.json").resolve()
    return Project(name=name, root=root, path=Path(loaded.path).resolve(), description=description_of(root_node),
                   design_patterns=patterns, gains=gains, golden=golden, simulations=tuple(sims),
                   reports=tuple(reports), state=state, capabilities=tuple(caps),
                   sampled_data=root_node["sampled_data"].boolean() if root_node.has("sampled_data") else False)


def load_project(path: str | Path) -> Project:
    """The project file at ``path`` (a folder means its ``dpdesign.yaml``)."""
    p = Path(path)
    if p.is_dir():
        p = p / PROJECT_FILE
    if not p.is_file():
        raise SpecError(str(p), None, f"a project file ({PROJECT_FILE}; `dpdesign new project NAME` writes one)",
                        "no such file")
    return parse_project(load_yaml(p, kind="project file"))


__all__ = ["Project", "SimulationStep", "ReportStep", "CapabilityStep", "DesignRef", "parse_project", "load_project",
           "PROJECT_SCHEMA", "PROJECT_FILE"]
