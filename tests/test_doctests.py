"""The docstring examples of the package, run as doctests from the repository root (their paths
are relative to it), and the public docstrings held to the numpydoc sections (Parameters, Returns,
Raises where the function itself raises, Examples) that every function of ``import dpdesign`` and
every public function of a package that declares its public names (``__all__``) carries; a public
class of such a package documents its Parameters (or, an enum, its Attributes) with an example."""

from __future__ import annotations

import ast
import doctest
import importlib
import inspect
import textwrap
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
    _raises_documented(getattr(dpdesign, name), f"dpdesign.{name}")


def _raises_itself(func) -> bool:
    """Whether the body of ``func`` (not of a function nested in it) has a ``raise`` statement."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func))).body[0]
    todo, found = list(ast.iter_child_nodes(tree)), False
    while todo and not found:
        node = todo.pop()
        found = isinstance(node, ast.Raise)
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            todo.extend(ast.iter_child_nodes(node))
    return found


def _raises_documented(func, label: str) -> None:
    if _raises_itself(func):
        assert "Raises\n------" in (inspect.getdoc(func) or ""), f"{label} raises but has no 'Raises' section"


def test_raises_is_seen():
    def plain():
        def inner():
            raise ValueError
        return inner

    def raising(x):
        if x:
            raise ValueError(x)

    assert _raises_itself(raising) and not _raises_itself(plain)


def _package_names(kind) -> list[tuple[str, str]]:
    """The public names of every package that declares them (``__all__``) that are of ``kind``
    (``inspect.isfunction``, ``inspect.isclass``)."""
    out = []
    for init in sorted((ROOT / "dpdesign").glob("*/__init__.py")):
        pkg = importlib.import_module(f"dpdesign.{init.parent.name}")
        for name in getattr(pkg, "__all__", ()):
            if kind(getattr(pkg, name)):
                out.append((pkg.__name__, name))
    return out


def _package_functions() -> list[tuple[str, str]]:
    """The public functions of every package that declares its public names (``__all__``)."""
    return _package_names(inspect.isfunction)


def test_package_functions_are_found():
    found = _package_functions()
    assert {("dpdesign.allocation", "allocate"), ("dpdesign.observer", "design_observer"),
            ("dpdesign.sim", "simulate")} <= set(found)
    assert ("dpdesign.allocation", "ThrustAllocator") in _package_names(inspect.isclass)


@pytest.mark.parametrize("package,name", _package_functions())
def test_package_functions_documented(package, name):
    func = getattr(importlib.import_module(package), name)
    doc = inspect.getdoc(func) or ""
    for section in ("Parameters\n----------", "Returns\n-------", "Examples\n--------"):
        assert section in doc, f"{package}.{name}: no '{section.splitlines()[0]}' section"
    assert ">>>" in doc.split("Examples\n--------", 1)[1]
    _raises_documented(func, f"{package}.{name}")


@pytest.mark.parametrize("package,name", _package_names(inspect.isclass))
def test_package_classes_documented(package, name):
    """A public class's own docstring (not one inherited, e.g. Enum's) names its constructor's
    parameters (an enum: its members as Attributes) and shows it in an example."""
    cls = getattr(importlib.import_module(package), name)
    doc = cls.__doc__ or ""
    doc = inspect.cleandoc(doc) if doc else ""
    assert "Parameters\n----------" in doc or "Attributes\n----------" in doc, f"{package}.{name}: no Parameters"
    assert "Examples\n--------" in doc and ">>>" in doc.split("Examples\n--------", 1)[1], \
        f"{package}.{name}: no example"
