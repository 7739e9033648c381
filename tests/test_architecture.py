"""The layout of docs/architecture.md: the layer contract itself is checked by import-linter
in .ci/run (``lint-imports``, contract in pyproject.toml); here the properties it does not
cover: no import cycle between modules, no private name imported from another module, no raw
gain-file document read outside dpdesign/files (nor a mapping read by a string key in the
regression), and one read per spec file on the way through ``synth``."""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import grimp
import pytest

# the shipped specs (loop_design ones are parsed only) and the fast tier's set
from shared_synthesis import ALL_SPECS, LOOP_SPECS, QUICK_SPECS, SPECS
from shared_synthesis import count_opens as _count_opens

ROOT = Path(__file__).resolve().parents[1]


def _strongly_connected(adj: dict[str, set[str]]) -> list[list[str]]:
    """Components with more than one module (Tarjan), i.e. the import cycles."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in adj[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 10_000))
    try:
        for m in sorted(adj):
            if m not in index:
                visit(m)
    finally:
        sys.setrecursionlimit(old)
    return out


def test_no_import_cycles():
    g = grimp.build_graph("dpdesign")
    adj = {m: set(g.find_modules_directly_imported_by(m)) for m in g.modules}
    assert _strongly_connected(adj) == []
    # the detector finds a planted cycle (so the empty list above means something)
    assert _strongly_connected({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def _private_names_defined_in_dpdesign() -> set[str]:
    """Every ``_name`` dpdesign defines: module-level functions, classes and variables, methods,
    and attributes it assigns as ``self._name``."""
    names = set()
    for p in (ROOT / "dpdesign").rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                names.add(node.name)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                names.add(node.attr)
    return {n for n in names if n.startswith("_") and not n.startswith("__")}


def test_no_private_name_crosses_a_module_boundary():
    """No ``from dpdesign.x import _y``, and no ``obj._y`` of a private name dpdesign defines on
    anything but ``self`` / ``cls``."""
    private = _private_names_defined_in_dpdesign()
    assert {"_describe", "_staged"} <= private        # the collector sees module functions and attributes
    bad = []
    for folder in ("dpdesign", "tests", "benchmarks"):
        for p in sorted((ROOT / folder).rglob("*.py")):
            for node in ast.walk(ast.parse(p.read_text())):
                if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("dpdesign")):
                    bad += [f"{p.relative_to(ROOT)}:{node.lineno} {a.name}" for a in node.names
                            if a.name.startswith("_") and a.name != "__version__"]
                if (isinstance(node, ast.Attribute) and node.attr in private
                        and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"))):
                    bad.append(f"{p.relative_to(ROOT)}:{node.lineno} {ast.unparse(node)}")
    assert bad == []


def test_a_gain_files_document_is_read_only_in_dpdesign_files():
    """The document a gain file was read from (``GainFile.document()``, ``ObserverGainFile.document()``)
    is called only in dpdesign/files (export, the observer's stored certificates): every other
    reader, tests included, reads the reader's typed attributes."""
    bad = []
    for folder in ("dpdesign", "tests", "benchmarks"):
        for p in sorted((ROOT / folder).rglob("*.py")):
            if p.is_relative_to(ROOT / "dpdesign" / "files"):
                continue
            for node in ast.walk(ast.parse(p.read_text())):
                if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                        and node.func.attr == "document" and not node.args and not node.keywords):
                    bad.append(f"{p.relative_to(ROOT)}:{node.lineno} {ast.unparse(node)}")
    assert bad == []


def _string_key_reads(tree: ast.AST) -> list[ast.AST]:
    """Every read of a mapping by a literal string key in ``tree``: ``x["key"]`` (not as an
    assignment target) and ``x.get("key", ...)``."""
    def literal(node: ast.AST) -> bool:
        return isinstance(node, ast.Constant) and isinstance(node.value, str)

    def read(node: ast.AST) -> bool:
        if isinstance(node, ast.Subscript):
            return isinstance(node.ctx, ast.Load) and literal(node.slice)
        return (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "get"
                and bool(node.args) and literal(node.args[0]))

    return [node for node in ast.walk(tree) if read(node)]


def test_the_regression_reads_no_gain_file_mapping():
    """The regression (dpdesign/pipeline/regress.py, the ``regress`` command) compares the typed gain
    files of dpdesign/files (``load_golden``, ``synthesised_gain_file``, ``comparable()``) by their
    attributes: it reads no mapping by a literal string key (``doc["rmax"]``, ``doc.get("lmi")``)."""
    bad = []
    for rel in ("dpdesign/pipeline/regress.py", "dpdesign/cli/regress.py"):
        for node in _string_key_reads(ast.parse((ROOT / rel).read_text())):
            bad.append(f"{rel}:{node.lineno} {ast.unparse(node)}")
    assert bad == []
    # the detector sees both forms of a raw read (so the empty list above means something)
    planted = ast.parse('doc["rmax"]["deg_s"]\ndoc.get("lmi")\nout["x"] = 1\nnorms.get(label)')
    assert sorted(ast.unparse(n) for n in _string_key_reads(planted)) == ["doc.get('lmi')", "doc['rmax']",
                                                                        "doc['rmax']['deg_s']"]


def test_reading_every_spec_with_loop_designs_opens_each_file_once():
    """The loop_design specs read the controller specs of their loop through the same reader:
    reading every shipped spec (what synth does first) opens each file once."""
    from dpdesign.files.reader import SpecReader
    from dpdesign.files.specs import read_spec

    reader = SpecReader()
    counts = _count_opens(lambda: [read_spec(p, reader) for p in ALL_SPECS])
    assert LOOP_SPECS and set(ALL_SPECS) <= set(counts)
    assert max(counts.values()) == 1, {str(p.relative_to(ROOT)): n for p, n in counts.items() if n > 1}


def test_synth_opens_every_spec_file_once(quick_synthesis):
    """Shipped specs in one ``synth`` (the run's quick shared synthesis, tests/shared_synthesis.py):
    each file (specs, the vessel they share, the PID spec the backstepping spec matches and that is
    also synthesised itself) is opened once (a counting audit hook)."""
    assert quick_synthesis.exit_code == 0, quick_synthesis.output
    counts = quick_synthesis.opens
    assert {p for p in counts if p.parent.name == "vessels"} == {(ROOT / "specs/vessels/cybership2.yaml").resolve()}
    assert set(QUICK_SPECS) <= set(counts) and (ROOT / "specs/controllers/cs2-backstepping.yaml") in counts
    assert max(counts.values()) == 1, {str(p.relative_to(ROOT)): n for p, n in counts.items() if n > 1}


@pytest.mark.slow
def test_synth_of_all_shipped_specs_opens_every_spec_file_once(shipped_synthesis):
    """The same for every shipped spec at once (the slow tier's shared synthesis: both vessels)."""
    assert shipped_synthesis.exit_code == 0, shipped_synthesis.output
    counts = shipped_synthesis.opens
    assert {p for p in counts if p.parent.name == "vessels"} == {(ROOT / "specs/vessels/cybership2.yaml").resolve(),
                                                                (ROOT / "specs/vessels/supply-vessel.yaml").resolve()}
    assert set(SPECS) <= set(counts)
    assert max(counts.values()) == 1, {str(p.relative_to(ROOT)): n for p, n in counts.items() if n > 1}
