"""Serialising computed results for YAML and JSON: numpy to plain Python, matrices as lists
of rows, the gain-file YAML dialect (one matrix row per line), package versions for
provenance.  No file I/O (writing is :mod:`dpdesign.core.atomic`)."""

from __future__ import annotations

import platform
from enum import Enum

import numpy as np
import yaml

from dpdesign.core.solvers import package_version


def mat(a: np.ndarray) -> list:
    """A matrix as a list of rows of floats ([] for an empty one)."""
    return [[float(x) for x in row] for row in np.atleast_2d(a)] if np.size(a) else []


def software_versions() -> dict[str, str]:
    """Python and the numerical packages a design depends on, for a gain file's provenance."""
    return {"python": platform.python_version(), "numpy": package_version("numpy"),
            "scipy": package_version("scipy"), "cvxpy": package_version("cvxpy"),
            "clarabel": package_version("clarabel")}


def plain(obj):
    """Recursively convert numpy scalars and arrays (and enums) to plain Python for YAML/JSON."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, Enum):
        return obj.value
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


class GainFileDumper(yaml.SafeDumper):
    """Safe YAML with the rows of matrices on one line each (flow style for lists of scalars)."""


def _repr_list(dumper, data):
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


GainFileDumper.add_representer(list, _repr_list)


def dump_gain_document(doc: dict) -> str:
    """YAML text of a gain document, with a two-line comment header naming its schema and law."""
    schema = doc.get("schema", "")
    law = doc.get("control_law") or doc.get("observer_law") or ""
    header = f"# dpdesign gain file ({schema}); format: docs/gain-file-format.md\n# {law}\n"
    return header + yaml.dump(plain(doc), Dumper=GainFileDumper, sort_keys=False, width=120)
