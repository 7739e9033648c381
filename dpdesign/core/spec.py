"""What every validated design spec carries, whatever its kind: its name (the stem of the
gain file it gives), a free-text description, and the file it was read from with the
SHA-256 of its bytes (the gain file's provenance), and the warnings its parameters raised
(:class:`dpdesign.core.diagnostics.SpecWarning`: a thesis condition broken)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dpdesign.core.diagnostics import SpecWarning


@dataclass(frozen=True, kw_only=True)
class TypedSpec:
    name: str
    description: str = ""
    path: Path | None = None
    sha256: str = ""
    warnings: tuple[SpecWarning, ...] = ()
