"""Each spec file read and validated once: :class:`SpecReader` caches, by resolved path, the
YAML documents it has read and what was parsed from them, so a vessel spec shared by
several designs, or a PID spec that a backstepping spec matches (``match.pid_spec``), is
read from disk once however many specs name it.  It also collects the warnings of everything it
parsed (:attr:`SpecReader.warnings`: a vessel's, a spec's; each once), for the command to print."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from dpdesign.core.diagnostics import SpecWarning, unique
from dpdesign.core.errors import InputError, SpecError
from dpdesign.core.validate import Loaded, Node, load_yaml
from dpdesign.modelling.vessel import Vessel

T = TypeVar("T")


class SpecReader:
    """The files one command reads (module docstring)."""

    def __init__(self) -> None:
        self._loaded: dict[Path, Loaded] = {}
        self._parsed: dict[tuple[Path, str], object] = {}
        self._warnings: list[SpecWarning] = []

    @property
    def warnings(self) -> tuple[SpecWarning, ...]:
        """The warnings of every vessel and spec parsed so far, in the order they were parsed, each once."""
        return unique(self._warnings)

    def note(self, warnings) -> None:
        """Collect ``warnings`` (of something parsed through this reader)."""
        self._warnings.extend(warnings)

    def load(self, path: str | Path, kind: str = "spec", error: type[InputError] = SpecError) -> Loaded:
        """The parsed YAML mapping of ``path`` (``kind`` names the file in error messages, ``error``
        is the class of a read or YAML error)."""
        key = Path(path).resolve()
        if key not in self._loaded:
            self._loaded[key] = load_yaml(path, error=error, kind=kind)
        return self._loaded[key]

    def sources(self) -> dict[Path, str]:
        """Every file read so far (resolved path -> SHA-256 of its bytes): the inputs of what was
        parsed, for ``dpdesign build``'s up-to-date check."""
        return {p: ld.sha256 for p, ld in self._loaded.items()}

    def parsed(self, path: str | Path, parse: Callable[[Loaded], T], role: str, kind: str = "spec",
               error: type[InputError] = SpecError) -> T:
        """``parse`` of the document at ``path``, parsed once for its ``role`` ("vessel" or
        "design": a file named as a vessel is parsed as one even when a design spec of the same
        command is that file, and the other way round, so each is refused by its own parser)."""
        key = (Path(path).resolve(), role)
        if key not in self._parsed:
            res = self._parsed[key] = parse(self.load(path, kind, error))
            vessel = getattr(res, "vessel", None)
            self.note(getattr(vessel, "warnings", ()))
            self.note(getattr(res, "warnings", ()))
        return self._parsed[key]  # type: ignore[return-value]

    def vessel(self, path: str | Path) -> Vessel:
        """The vessel spec at ``path``."""
        from dpdesign.files.vessel_spec import vessel_from_node

        return self.parsed(path, lambda loaded: vessel_from_node(Node(loaded.data, str(path)), loaded),
                           role="vessel", kind="vessel spec")
