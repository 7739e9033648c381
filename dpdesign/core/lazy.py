"""Package attributes loaded on first use (PEP 562): a package lists its public names and the module
of each, and importing the package loads none of them (``import dpdesign`` loads no numerics;
importing one module of ``dpdesign.observer`` or ``dpdesign.sim`` loads no other)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping


def lazy_attributes(package: str, homes: Mapping[str, str],
                    namespace: Mapping[str, object]) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The module ``__getattr__`` and ``__dir__`` of ``package`` whose public names ``homes`` maps to
    the submodule defining each (``{"simulate": "loop"}``: ``package.loop.simulate``).

    Parameters
    ----------
    package
        The package's ``__name__``.
    homes
        Public name -> submodule name (relative to ``package``).
    namespace
        The package's ``globals()`` (for ``__dir__``).

    Returns
    -------
    tuple
        ``(__getattr__, __dir__)``, to assign at module level.

    Examples
    --------
    >>> get, names = lazy_attributes("dpdesign.sim", {"simulate": "loop"}, {})
    >>> get("simulate").__module__, names()
    ('dpdesign.sim.loop', ['simulate'])
    """

    def __getattr__(name: str):
        if name in homes:
            return getattr(importlib.import_module(f"{package}.{homes[name]}"), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted([*namespace, *homes])

    return __getattr__, __dir__
