"""Validation of YAML input at the edge, with errors that name file, key path,
expected and found (house style: python-control's ``_ssmatrix``).

A :class:`Node` wraps a parsed YAML value together with the file it came from
and its key path (``controller.acceleration_feedback.filter.T_f``).  Every
accessor raises :class:`~dpdesign.core.errors.SpecError` (or the error class given)
on a mismatch; nothing is guessed (a 1-D list is never taken for a matrix).
"""

from __future__ import annotations

import difflib
import hashlib
import math
import re
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from dpdesign.core.documents import DocumentLimitError, DuplicateKeyError, safe_yaml
from dpdesign.core.errors import InputError, SpecError
from dpdesign.core.limits import MAX_FILE_BYTES, MAX_NAME_LENGTH, MAX_PATH_LENGTH


def _describe(value: Any) -> str:
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"boolean {value}"
    if isinstance(value, (int, float)):
        return f"number {value!r}"
    if isinstance(value, str):
        v = value if len(value) <= 40 else value[:37] + "..."
        return f"string {v!r}"
    if isinstance(value, list):
        return f"a list of {len(value)} item(s)"
    if isinstance(value, dict):
        return f"a mapping with keys {sorted(map(str, value))}"
    return type(value).__name__


def _shape_of(value: Any) -> str:
    if isinstance(value, list):
        if value and all(isinstance(r, list) for r in value):
            lens = sorted({len(r) for r in value})
            cols = str(lens[0]) if len(lens) == 1 else "/".join(map(str, lens))
            return f"{len(value)} x {cols} nested list"
        return f"flat list of length {len(value)}"
    return _describe(value)


@dataclass(frozen=True)
class Loaded:
    """A parsed YAML document and facts about its source."""

    path: Path
    data: Any
    sha256: str
    text: str


def read_input_bytes(path: str | Path, error: type[InputError], kind: str) -> bytes:
    """The bytes of an input file (at most :data:`~dpdesign.core.limits.MAX_FILE_BYTES`); every
    OS error is refused naming the file (``kind`` says what it should have been)."""
    p = Path(path)
    kind = kind.removesuffix(" file")   # "gain file" -> "an existing gain file", not "gain file file"
    try:
        if p.exists() and not (p.is_file() or p.is_dir()):   # a FIFO or a device would block or never end
            raise error(str(p), None, f"a {kind} file", "a special file (not a regular file)")
        with p.open("rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise error(str(p), None, f"an existing {kind} file", "no such file") from None
    except IsADirectoryError:
        raise error(str(p), None, f"a {kind} file", "a directory") from None
    except OSError as exc:
        raise error(str(p), None, f"a readable {kind} file", exc.strerror or str(exc)) from None
    except ValueError as exc:   # e.g. a path with a NUL byte
        raise error(str(p).replace("\0", "\\0"), None, f"a readable {kind} file", str(exc)) from None
    if len(raw) > MAX_FILE_BYTES:
        raise error(str(p), None, f"a {kind} file of at most {MAX_FILE_BYTES // 2**20} MiB", "a larger file")
    return raw


def load_yaml(path: str | Path, error: type[InputError] = SpecError, kind: str = "spec") -> Loaded:
    """Read and parse a YAML mapping; non-YAML, empty and non-mapping files are refused, and so
    are duplicate keys, recursive aliases and documents beyond the limits of
    :mod:`dpdesign.core.limits` (size, nesting depth, values with aliases expanded)."""
    p = Path(path)
    raw = read_input_bytes(p, error, kind)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise error(str(p), None, "UTF-8 encoded YAML text", "binary data") from None
    if not text.strip():
        raise error(str(p), None, f"a YAML mapping ({kind})", "an empty file")
    try:
        data = safe_yaml(text)
    except DuplicateKeyError as exc:
        mark = exc.problem_mark     # always set: documents.py raises it with the key's mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise error(str(p), None, "every key once in a mapping (YAML would keep the last one silently)",
                    f"{exc.problem}{where}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise error(str(p), None, "valid YAML", f"a syntax error{where}: {problem}") from None
    except DocumentLimitError as exc:
        raise error(str(p), None, exc.expected, exc.found) from None
    if data is None:
        raise error(str(p), None, f"a YAML mapping ({kind})", "an empty document")
    if not isinstance(data, dict):
        raise error(str(p), None, f"a YAML mapping ({kind}) at the top level", _describe(data))
    return Loaded(p, data, hashlib.sha256(raw).hexdigest(), text)


@dataclass(frozen=True)
class MappingKeys:
    """The keys one :meth:`Node.mapping` call accepted: the file, the node's key path with list
    indices written ``[]`` (``thrusters[].k_Tp``; "" for the top level), the allowed and the
    required keys."""

    file: str
    path: str
    allowed: tuple[str, ...]
    required: tuple[str, ...]


_KEY_RECORD: ContextVar[list[MappingKeys] | None] = ContextVar("dpdesign_key_record", default=None)
_INDEX = re.compile(r"\[\d+\]")


def normalised_key_path(path: str) -> str:
    """``path`` with every list index written ``[]`` (``region[2].type`` -> ``region[].type``)."""
    return _INDEX.sub("[]", path)


@contextmanager
def recording_keys() -> Iterator[list[MappingKeys]]:
    """While active, every :meth:`Node.mapping` call appends a :class:`MappingKeys` to the list
    this yields (in this context only: threads and other contexts are not recorded).  Used to
    check docs/spec-reference.md against the validators; inactive, the cost is one lookup."""
    records: list[MappingKeys] = []
    token = _KEY_RECORD.set(records)
    try:
        yield records
    finally:
        _KEY_RECORD.reset(token)


class Node:
    """A YAML value with its provenance (file, key path)."""

    def __init__(self, value: Any, file: str, path: str = "", error: type[InputError] = SpecError):
        self.value = value
        self.file = file
        self.path = path
        self.error = error

    # -- helpers ---------------------------------------------------------
    def fail(self, expected: str, found: str | None = None, key: str | None = None) -> InputError:
        return self.error(self.file, key if key is not None else (self.path or None), expected,
                          found if found is not None else _describe(self.value))

    def _child_path(self, key: str | int) -> str:
        if isinstance(key, int):
            return f"{self.path}[{key}]"
        return f"{self.path}.{key}" if self.path else str(key)

    # -- mappings --------------------------------------------------------
    def mapping(self, allowed: Iterable[str], required: Iterable[str] = ()) -> Node:
        """Check that this node is a mapping with only ``allowed`` keys and all ``required`` ones
        (recorded under :func:`recording_keys`)."""
        allowed = list(allowed)
        required = list(required)
        record = _KEY_RECORD.get()
        if record is not None:
            record.append(MappingKeys(self.file, normalised_key_path(self.path), tuple(allowed), tuple(required)))
        if not isinstance(self.value, dict):
            raise self.fail("a mapping")
        for key in self.value:
            if not isinstance(key, str):
                raise self.fail("string keys", f"key {key!r}")
            if key not in allowed:
                close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise self.error(self.file, self._child_path(key),
                                 f"one of the keys {sorted(allowed)}", f"unknown key '{key}'{hint}")
        for key in required:
            if key not in self.value:
                raise self.error(self.file, self._child_path(key), "this required key", "it missing")
        return self

    def has(self, key: str) -> bool:
        return isinstance(self.value, dict) and key in self.value and self.value[key] is not None

    def __getitem__(self, key: str | int) -> Node:
        if isinstance(key, int):
            return Node(self.value[key], self.file, self._child_path(key), self.error)
        if not isinstance(self.value, dict) or key not in self.value:
            raise self.error(self.file, self._child_path(key), "this required key", "it missing")
        return Node(self.value[key], self.file, self._child_path(key), self.error)

    def get(self, key: str) -> Node | None:
        if self.has(key):
            return self[key]
        return None

    def items(self) -> list[tuple[str, Node]]:
        if not isinstance(self.value, dict):
            raise self.fail("a mapping")
        return [(k, self[k]) for k in self.value]

    def list(self, min_len: int = 0, max_len: int | None = None) -> list[Node]:
        if not isinstance(self.value, list):
            raise self.fail("a list")
        n = len(self.value)
        if n < min_len or (max_len is not None and n > max_len):
            rng = f"{min_len}" if max_len == min_len else f"{min_len}..{max_len if max_len is not None else 'any'}"
            raise self.fail(f"a list of {rng} item(s)", f"{n} item(s)")
        return [self[i] for i in range(n)]

    # -- scalars ---------------------------------------------------------
    def string(self, choices: Iterable[str] | None = None) -> str:
        if not isinstance(self.value, str):
            raise self.fail("a string")
        if choices is not None:
            choices = list(choices)
            if self.value not in choices:
                close = difflib.get_close_matches(self.value, choices, n=1, cutoff=0.6)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise self.fail(f"one of {choices}", f"'{self.value}'{hint}")
        return self.value

    def number(self, *, positive: bool = False, nonnegative: bool = False,
               minimum: float | None = None, maximum: float | None = None, units: str = "",
               allow_nan: bool = False) -> float:
        """A finite number (NaN too with ``allow_nan``: e.g. a ratio to a zero baseline)."""
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            # YAML 1.1 reads "1e-3" as a string; accept strings that are plain numbers.
            if isinstance(v, str):
                try:
                    v = float(v)
                except ValueError:
                    raise self.fail(f"a number{(' in ' + units) if units else ''}") from None
            else:
                raise self.fail(f"a number{(' in ' + units) if units else ''}")
        v = float(v)
        if allow_nan and math.isnan(v):
            return v
        u = f" {units}" if units else ""
        if not math.isfinite(v):
            raise self.fail(f"a finite number{u}", f"{v}")
        if positive and not v > 0:
            raise self.fail(f"a positive number{u}", f"{v}")
        if nonnegative and v < 0:
            raise self.fail(f"a non-negative number{u}", f"{v}")
        if minimum is not None and v < minimum:
            raise self.fail(f"a number >= {minimum}{u}", f"{v}")
        if maximum is not None and v > maximum:
            raise self.fail(f"a number <= {maximum}{u}", f"{v}")
        return v

    def integer(self, *, minimum: int | None = None, maximum: int | None = None) -> int:
        """A whole number (an integral float such as 2.0 is accepted, 2.7 is not)."""
        v = self.value
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (isinstance(v, float) and not v.is_integer()):
            raise self.fail("a whole number")
        v = int(v)
        if minimum is not None and v < minimum:
            raise self.fail(f"a whole number >= {minimum}", f"{v}")
        if maximum is not None and v > maximum:
            raise self.fail(f"a whole number <= {maximum}", f"{v}")
        return v

    def boolean(self) -> bool:
        if not isinstance(self.value, bool):
            raise self.fail("true or false")
        return self.value

    # -- arrays ----------------------------------------------------------
    def _as_float(self, x: Any, where: str) -> float:
        if isinstance(x, bool) or not isinstance(x, (int, float, str)):
            raise self.error(self.file, where, "a number", _describe(x))
        try:
            v = float(x)
        except ValueError:
            raise self.error(self.file, where, "a number", _describe(x)) from None
        if not math.isfinite(v):
            raise self.error(self.file, where, "a finite number", f"{x!r}")
        return v

    def vector(self, length: int | None = None, units: str = "") -> np.ndarray:
        """A flat list of finite numbers of the given length."""
        if not isinstance(self.value, list) or any(isinstance(x, list) for x in self.value):
            raise self.fail(f"a flat list of {length if length else 'some'} numbers{(' in ' + units) if units else ''}",
                            _shape_of(self.value))
        if length is not None and len(self.value) != length:
            raise self.fail(f"a list of {length} numbers", f"{len(self.value)} numbers")
        return np.array([self._as_float(x, f"{self.path}[{i}]") for i, x in enumerate(self.value)])

    def matrix(self, rows: int | None = None, cols: int | None = None, units: str = "",
               allow_diag: bool = False) -> np.ndarray:
        """A matrix as a list of rows.  With ``allow_diag`` a mapping ``{diag: [...]}`` is accepted."""
        if allow_diag and isinstance(self.value, dict):
            self.mapping(["diag"], ["diag"])
            d = self["diag"].vector(rows, units)
            return np.diag(d)
        exp = f"a {rows if rows is not None else 'n'} x {cols if cols is not None else 'm'} matrix (list of rows)"
        if allow_diag:
            exp += " or {diag: [...]}"
        if units:
            exp += f" in {units}"
        v = self.value
        if not isinstance(v, list) or not v or not all(isinstance(r, list) for r in v):
            raise self.fail(exp, _shape_of(v))
        lens = {len(r) for r in v}
        if len(lens) != 1:
            raise self.fail(exp, f"rows of different lengths {sorted(lens)}")
        n_r, n_c = len(v), lens.pop()
        if (rows is not None and n_r != rows) or (cols is not None and n_c != cols):
            what = []
            if rows is not None and n_r != rows:
                what.append(f"{n_r} rows instead of {rows}")
            if cols is not None and n_c != cols:
                what.append(f"{n_c} columns instead of {cols}")
            raise self.fail(exp, f"the wrong shape: {', '.join(what)}")
        return np.array([[self._as_float(x, f"{self.path}[{i}][{j}]") for j, x in enumerate(r)]
                         for i, r in enumerate(v)])


def symmetric_pd_violation(A: np.ndarray, what: str, rtol: float = 1e-9,
                           definite: bool = True) -> tuple[str, str] | None:
    """(expected, found) when ``A`` is not symmetric (to ``rtol``) or not positive (semi)definite,
    else None."""
    scale = max(np.max(np.abs(A)), 1e-300)
    asym = np.max(np.abs(A - A.T)) / scale
    if asym > rtol:
        i, j = np.unravel_index(np.argmax(np.abs(A - A.T)), A.shape)
        return f"{what} to be symmetric", f"entry [{i}][{j}] = {A[i, j]:g} but [{j}][{i}] = {A[j, i]:g}"
    eig = np.linalg.eigvalsh(0.5 * (A + A.T))
    if definite and eig[0] <= 1e-12 * scale:
        return f"{what} to be positive definite", f"smallest eigenvalue {eig[0]:.6g}"
    if not definite and eig[0] < -1e-12 * scale:
        return f"{what} to be positive semidefinite", f"smallest eigenvalue {eig[0]:.6g}"
    return None


def check_symmetric_pd(node: Node, A: np.ndarray, what: str, rtol: float = 1e-9,
                       definite: bool = True) -> None:
    """Refuse (naming ``node``) a matrix that is not symmetric or not positive (semi)definite."""
    violation = symmetric_pd_violation(A, what, rtol, definite)
    if violation is not None:
        raise node.fail(*violation)


def resolve_relative(base_file: str | Path, ref: str) -> Path:
    """Resolve a path written in a spec relative to the spec's own folder."""
    p = Path(ref)
    if p.is_absolute():
        return p
    return (Path(base_file).parent / p).resolve()


def expect_schema(root: Node, schema: str, missing_hint: str | None = None) -> None:
    """Refuse a document whose ``schema`` key is not ``schema``.  With ``missing_hint`` (e.g.
    " (is this a gain file?)") a document without the key gets that hint in its message."""
    if missing_hint is not None and not (isinstance(root.value, dict) and "schema" in root.value):
        raise root.fail(f"a 'schema: {schema}' key{missing_hint}", "no schema key", key="schema")
    found = root["schema"].string()
    if found != schema:
        raise root["schema"].fail(f"'{schema}'", f"'{found}'")


#: a name that becomes (part of) a file name: letters, digits, '.', '_', '+', '-', starting
#: with a letter or digit (so no path, no hidden file, no control character)
SAFE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]*")


def safe_name(node: Node, what: str) -> str:
    """A string usable as a file name on every system (:data:`SAFE_NAME`, at most
    :data:`~dpdesign.core.limits.MAX_NAME_LENGTH` characters)."""
    v = node.string()
    if not (SAFE_NAME.fullmatch(v) and len(v) <= MAX_NAME_LENGTH):
        shown = repr(v[:60]) + ("..." if len(v) > 60 else "")
        raise node.fail(f"a {what} (letters, digits, '.', '_', '+', '-', starting with a letter or digit, at most "
                        f"{MAX_NAME_LENGTH} characters; it becomes a file name)", shown)
    return v


def design_name(root: Node, what: str = "design") -> str:
    """The ``name`` key: a safe file stem (:func:`safe_name`)."""
    return safe_name(root["name"], f"{what} name")


def description_of(root: Node) -> str:
    """The optional free-text ``description`` key ("" when absent)."""
    return root["description"].string() if root.has("description") else ""


def referenced_path(node: Node, base_file: str | Path, what: str, relative_to: str = "this file") -> Path:
    """The path written at ``node``, relative to ``base_file``'s folder, of a file that must
    exist; an empty path, one with control characters (NUL) or one the OS cannot resolve is
    refused by name, like a missing file."""
    ref = node.string()
    expected = f"the path of an existing {what} (relative to {relative_to})"
    control = [c for c in ref if ord(c) < 32 or ord(c) == 127]
    if not ref.strip():
        raise node.fail(expected, "an empty path")
    if control:
        raise node.fail(expected, f"{ref[:80]!r} (a path with the control character {control[0]!r})")
    if len(ref) > MAX_PATH_LENGTH:
        raise node.fail(expected, f"a path of {len(ref)} characters (at most {MAX_PATH_LENGTH})")
    try:
        p = resolve_relative(base_file, ref)
        exists = p.is_file()
    except (OSError, ValueError) as exc:
        raise node.fail(expected, f"'{ref}' ({exc})") from None
    if not exists:
        raise node.fail(expected, f"'{ref}' (resolved to {p}, which does not exist)")
    return p


def referenced_file(root: Node, key: str, base_file: str | Path, what: str) -> Path:
    """Path given under ``key``, relative to ``base_file``'s folder, that must exist."""
    return referenced_path(root[key], base_file, what)


def display_path(p: str | Path | None) -> str | None:
    """A path for provenance records: relative to the working directory when below it,
    so that committed gain files do not carry one machine's absolute paths."""
    if p is None:
        return None
    import os

    ap = os.path.abspath(p)
    try:
        rel = os.path.relpath(ap)
    except ValueError:  # pragma: no cover - another drive
        return ap
    return ap if rel.startswith("..") else rel
