"""The docstring examples of the package, run as doctests from the repository root (their paths
are relative to it), and the public docstrings held to the numpydoc sections (Parameters, Returns,
Examples) that every function of ``import dpdesign`` and every public function of a package that
declares its public names (``__all__``) carries."""

from __future__ import annotations

import doctest
import importlib
import inspect
from pathlib import Path

import pytest

import dpdesign

ROOT = Path(__file__).resolve().parents[1]
#: every module of the package with an example in a docstring
MODULES = sorted(".".join(p.relative_to(ROOT).with_suffix("").parts)
                 for p in (ROOT / "dpdesign").rglob("*.py") if ">>>" in p.read_text())


def test_modules_with_examples_are_found():
    assert "dpdesign.api" in MODULES and "dpdesign.files.export" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    tests = [t for t in finder.find(module) if t.examples]
    assert tests, f"{name} has '>>>' in its source but no doctest was found"
    for t in tests:
        runner.run(t)
    res = runner.summarize(verbose=False)
    assert res.failed == 0, f"{res.failed} of {res.attempted} examples of {name} failed (output above)"


@pytest.mark.parametrize("name", dpdesign.API)
def test_public_api_documented(name):
    doc = inspect.getdoc(getattr(dpdesign, name)) or ""
    for section in ("Parameters\n----------", "Returns\n-------", "Examples\n--------"):
        assert section in doc, f"dpdesign.{name}: no '{section.splitlines()[0]}' section"
    assert ">>>" in doc.split("Examples\n--------", 1)[1]


def _package_functions() -> list[tuple[str, str]]:
    """The public functions of every package that declares its public names (``__all__``)."""
    out = []
    for init in sorted((ROOT / "dpdesign").glob("*/__init__.py")):
        pkg = importlib.import_module(f"dpdesign.{init.parent.name}")
        for name in getattr(pkg, "__all__", ()):
            if inspect.isfunction(getattr(pkg, name)):
                out.append((pkg.__name__, name))
    return out


def test_package_functions_are_found():
    assert ("dpdesign.allocation", "allocate") in _package_functions()


@pytest.mark.parametrize("package,name", _package_functions())
def test_package_functions_documented(package, name):
    doc = inspect.getdoc(getattr(importlib.import_module(package), name)) or ""
    for section in ("Parameters\n----------", "Returns\n-------", "Examples\n--------"):
        assert section in doc, f"{package}.{name}: no '{section.splitlines()[0]}' section"
