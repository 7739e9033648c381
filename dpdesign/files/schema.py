"""What the gain-file section schemas (:class:`~dpdesign.files.gainfile.LmiSection`,
:class:`~dpdesign.files.robust_section.RobustSection`, ...) share to read a section back: a key
that is always written but may be null, a number that may be infinite or NaN, and a record that is
stored as written (the ``as_dict()`` of a result another module defines)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from dpdesign.core.validate import Node

T = TypeVar("T")


def nullable(node: Node, key: str, read: Callable[[Node], T]) -> T | None:
    """``read`` of the value at the required key ``key``, None when it is null."""
    child = node[key]
    return None if child.value is None else read(child)


def real(node: Node) -> float:
    """A number as written, infinite or NaN allowed (a bound or ratio the file only states)."""
    v = node.value
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise node.fail("a number")
    return float(v)


def optional_real(node: Node, key: str) -> float | None:
    """:func:`real` at the required key ``key``, None when it is null."""
    return nullable(node, key, real)


def record(node: Node) -> dict[str, Any]:
    """A mapping kept as written (a record of another module's ``as_dict()``)."""
    if not isinstance(node.value, dict):
        raise node.fail("a mapping")
    return dict(node.value)


def optional_record(node: Node, key: str) -> dict[str, Any] | None:
    """:func:`record` at the required key ``key``, None when it is null."""
    return nullable(node, key, record)


def strings(node: Node) -> tuple[str, ...]:
    """A list of strings."""
    return tuple(x.string() for x in node.list())


__all__ = ["nullable", "real", "optional_real", "record", "optional_record", "strings"]
