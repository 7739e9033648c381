"""The design spec in a file, of the kind its parsed document says; each file is read once
(:class:`~dpdesign.files.reader.SpecReader`).

Kinds: ``schema: dpdesign.observer/1`` -> an :class:`~dpdesign.observer.spec.ObserverSpec`;
``kind: lti-plant`` or ``method: lmi`` -> an :class:`~dpdesign.control.lmi.design.LtiPlantSpec`
or a :class:`~dpdesign.control.lmi.design.DpLmiSpec`; ``method: backstepping`` -> a
:class:`~dpdesign.control.backstepping.BacksteppingSpec`; any other controller spec -> a
:class:`~dpdesign.control.pole_placement.PolePlacementSpec` (its parser names what is wrong).
"""

from __future__ import annotations

import enum
from dataclasses import replace
from pathlib import Path

from dpdesign.control.backstepping import METHOD as BACKSTEPPING_METHOD
from dpdesign.control.backstepping import BacksteppingSpec
from dpdesign.control.lmi.design import LTI_KIND, DpLmiSpec, LtiPlantSpec
from dpdesign.control.lmi.design import METHOD as LMI_METHOD
from dpdesign.control.observer_loop import LoopObserverSpec
from dpdesign.control.pole_placement import PolePlacementSpec
from dpdesign.core.diagnostics import unique
from dpdesign.core.validate import Loaded
from dpdesign.files.campaign_spec import CAMPAIGN_SCHEMA
from dpdesign.files.controller_spec import CONTROLLER_SCHEMA, parse_backstepping, parse_pole_placement
from dpdesign.files.gainfile import GAINS_SCHEMA
from dpdesign.files.lmi_spec import parse_dp_lmi_spec, parse_lti_plant_spec
from dpdesign.files.observer_gains import OBSERVER_GAINS_SCHEMA
from dpdesign.files.observer_spec import OBSERVER_SCHEMA, parse_observer_spec
from dpdesign.files.reader import SpecReader
from dpdesign.files.scenario_spec import SCENARIO_SCHEMA
from dpdesign.files.vessel_spec import VESSEL_SCHEMA
from dpdesign.observer.spec import ObserverSpec

#: a design spec of any kind
DesignSpec = PolePlacementSpec | BacksteppingSpec | DpLmiSpec | LtiPlantSpec | ObserverSpec | LoopObserverSpec


def read_spec(path: str | Path, reader: SpecReader | None = None) -> DesignSpec:
    """The typed design spec of the file at ``path`` (through ``reader``'s cache if given)."""
    reader = reader or SpecReader()

    def parse(loaded: Loaded) -> DesignSpec:
        spec = parse_kind(loaded)
        vessel = getattr(spec, "vessel", None)   # the vessel's warnings are the spec's too
        if vessel is not None and vessel.warnings:
            spec = replace(spec, warnings=unique(vessel.warnings + spec.warnings))
        return spec

    def parse_kind(loaded: Loaded) -> DesignSpec:
        data = loaded.data
        if data.get("schema") == OBSERVER_SCHEMA:
            return parse_observer_spec(loaded, reader)
        if data.get("kind") == LTI_KIND or data.get("method") == LMI_METHOD:
            return parse_lti_plant_spec(loaded) if "kind" in data else parse_dp_lmi_spec(loaded, reader)
        if data.get("method") == BACKSTEPPING_METHOD:
            return parse_backstepping(loaded, reader)
        return parse_pole_placement(loaded, reader)

    return reader.parsed(path, parse, role="design")


class FileKind(str, enum.Enum):
    """What a YAML document in a project folder is, by its ``schema`` (or ``kind``) key."""

    DESIGN = "design spec"             # controller (any method), observer, kind: lti-plant
    VESSEL = "vessel spec"
    SCENARIO = "scenario spec"
    GAINS = "gain file"                # controller or observer gain file (an output)
    PROJECT = "project file"
    CAMPAIGN = "campaign file"
    BEAUFORT = "Beaufort table"
    OTHER = "other document"           # another schema, or none


#: schemas of the documents that are not design specs
_OTHER_KINDS = {VESSEL_SCHEMA: FileKind.VESSEL, SCENARIO_SCHEMA: FileKind.SCENARIO,
                GAINS_SCHEMA: FileKind.GAINS, OBSERVER_GAINS_SCHEMA: FileKind.GAINS,
                "dpdesign.project/1": FileKind.PROJECT, CAMPAIGN_SCHEMA: FileKind.CAMPAIGN,
                "dpdesign.beaufort/1": FileKind.BEAUFORT}


def file_kind(data: object) -> FileKind:
    """The :class:`FileKind` of a parsed YAML document (a design spec is a
    ``schema: dpdesign.controller/1`` or ``dpdesign.observer/1`` document, or one with
    ``kind: lti-plant``); the design parsers then validate everything else."""
    if not isinstance(data, dict):
        return FileKind.OTHER
    schema = data.get("schema")
    if schema in (CONTROLLER_SCHEMA, OBSERVER_SCHEMA) or (schema is None and data.get("kind") == LTI_KIND):
        return FileKind.DESIGN
    if isinstance(schema, str) and schema in _OTHER_KINDS:
        return _OTHER_KINDS[schema]
    return FileKind.OTHER
