"""What the gain-file formats (:mod:`dpdesign.files.gainfile`, :mod:`dpdesign.files.observer_gains`)
share: their schema names, the r_max a document states, the validation of what the regression
compares (:func:`comparable_document`; the typed files it compares are read by
:func:`dpdesign.files.gainfile.compared_gain_file`) and the check that a recorded gain file is
current (:func:`check_current`)."""

from __future__ import annotations

import enum
import math
from pathlib import Path
from typing import Protocol

from dpdesign.certify.bracket import BracketEnd, bracket_end_of
from dpdesign.core.errors import GainFileError
from dpdesign.core.validate import Node

GAINS_SCHEMA = "dpdesign.gains/1"
OBSERVER_GAINS_SCHEMA = "dpdesign.observer-gains/1"


class GainFileKind(str, enum.Enum):
    """Which gain file a reader returned: a DP controller (``dpdesign.gains/1``), an observer
    (``dpdesign.observer-gains/1``) or u = -K x of a general plant (``kind: lti-plant``)."""

    CONTROLLER = "controller"
    OBSERVER = "observer"
    LTI = "lti-plant"


def stored_rmax_deg_s(doc: dict) -> float | None:
    """The r_max a gain document states: its ``rmax.deg_s`` when that is a finite number, else
    None (the section is not trusted: ``rmax check`` shows it beside the recomputed value only)."""
    return _stated(doc, "deg_s")


def stored_rmax_rad_s(doc: dict) -> float | None:
    """:func:`stored_rmax_deg_s` in rad/s (``rmax.rad_s``)."""
    return _stated(doc, "rad_s")


def stated_spec_sha256(doc: dict) -> str | None:
    """The SHA-256 of the spec a gain document says it was written from (``provenance.spec_sha256``),
    None when it states none (compared with the spec by :func:`check_current`)."""
    prov = doc.get("provenance")
    value = prov.get("spec_sha256") if isinstance(prov, dict) else None
    return None if value is None else str(value)


def _stated(doc: dict, key: str) -> float | None:
    section = doc.get("rmax")
    value = section.get(key) if isinstance(section, dict) else None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


def comparable_document(data: dict, path: str | Path) -> dict:
    """``data``, the document of the gain file at ``path``, with every value the regression
    (:mod:`dpdesign.pipeline.regress`) compares validated (exit 2 naming the key): the poles, r_max
    (its bracket end one dpdesign writes), the norms and the gains, or for an observer the gains and
    the state space.  The regression compares the typed file read after this check
    (:func:`dpdesign.files.gainfile.compared_gain_file`, the ``comparable()`` of a file read)."""
    root = Node(data, str(path), error=GainFileError)
    r = root["rmax"]
    r["deg_s"].number(nonnegative=True)
    if root.has("vessel") and root["vessel"].has("yaw_rate_limit_deg_s"):
        # the limit a lower-bound r_max is gated against
        root["vessel"]["yaw_rate_limit_deg_s"].number(nonnegative=True)
    if r.has("rtol"):
        r["rtol"].number(minimum=1e-6, maximum=0.1)
    try:
        bracket_end_of(r.value)
    except ValueError:
        key = "upper_end" if r.has("upper_end") else "upper_reason"
        raise r[key].fail(f"one of {[e.value for e in BracketEnd]} (or its prose)", repr(r[key].value)) from None
    for _, node in root["gains"].items():
        if node.value not in (None, []):
            node.matrix()
    if data.get("schema") == OBSERVER_GAINS_SCHEMA:
        for k in ("A", "B", "C", "D"):
            root["state_space"][k].matrix()
        return data
    for p in root["closed_loop"]["poles"].list():
        p.vector(2)
    for _label, n in (root["norms"].items() if root.has("norms") else []):
        for q in ("hinf", "h2", "energy_to_peak"):
            n[q].number(nonnegative=True)
    return data


class ReadGainFile(Protocol):
    """A gain file as its reader returned it (:class:`~dpdesign.files.gainfile.GainFile`,
    :class:`~dpdesign.files.observer_gains.ObserverGainFile`): its path and the document read."""

    @property
    def path(self) -> Path: ...

    def document(self) -> dict: ...


def check_current(gf: ReadGainFile, spec_path: str | Path, spec_sha256: str,
                  vessel_source: object = "", vessel_sha256: str = "") -> None:
    """Refuse (exit 2, naming the file and the key) the gain file ``gf`` unless it was written from
    the spec at ``spec_path`` as it is now: its ``provenance.spec_sha256`` must be ``spec_sha256``
    and, for a design of a vessel (``vessel_sha256`` given), its ``vessel.spec_sha256`` the vessel
    spec's."""
    root = Node(gf.document(), str(gf.path), error=GainFileError)
    prov = root["provenance"]
    if prov["spec_sha256"].value != spec_sha256:
        raise prov["spec_sha256"].fail(f"the SHA-256 of {spec_path} as it is now ({spec_sha256[:12]}...): the gain "
                                       f"file is stale, re-run dpdesign synth", repr(prov["spec_sha256"].value))
    if vessel_sha256:
        vs = root["vessel"]["spec_sha256"]
        if vs.value != vessel_sha256:
            raise vs.fail(f"the SHA-256 of the vessel spec {vessel_source} as it is now "
                          f"({vessel_sha256[:12]}...): the gain file is stale, re-run dpdesign synth", repr(vs.value))


__all__ = ["GAINS_SCHEMA", "OBSERVER_GAINS_SCHEMA", "GainFileKind", "stored_rmax_deg_s", "stored_rmax_rad_s",
           "stated_spec_sha256", "comparable_document", "ReadGainFile", "check_current"]
