"""The docstring examples of the package, run as doctests from the repository root (their paths
are relative to it), and the public API's docstrings held to the numpydoc sections every public
function of ``import dpdesign`` carries (Parameters, Returns, Examples)."""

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
