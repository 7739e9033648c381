"""docs/spec-reference.md cannot drift from the spec validators.

(a) The shipped specs and the coverage corpus (tests/data/spec-coverage/, the parser branches
    the shipped specs do not take) are parsed with the key recorder of
    :func:`dpdesign.core.validate.recording_keys` on; per kind, the key paths the validators
    accepted must equal the key paths documented in the reference, in both directions, and
    the "required" column must agree with the keys the validators require.
(b) Independently of the corpus, every key name given to ``Node.mapping`` as a literal list or a
    module-level constant in ``dpdesign/files/*.py`` (and in ``dpdesign/core/validate.py``, the
    ``{diag}`` form) must be the last component of some documented key path.  Key lists built
    in local variables are left to (a).

Adding a key to a validator without documenting it therefore fails (a) as soon as a spec of
the corpus reaches that ``mapping`` call (the corpus takes every branch), and (b) if the key
is written in the call or in a module constant even when no spec reaches it;
``test_an_undocumented_key_fails`` shows both with a key added to a module constant.
"""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

from dpdesign.files import vessel_spec
from dpdesign.files.keys import KINDS, accepted_keys

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "docs" / "spec-reference.md"
CORPUS = ROOT / "tests" / "data" / "spec-coverage"
SHIPPED = sorted(p for p in (ROOT / "specs").rglob("*.yaml") if not p.name.endswith(".gains.yaml"))
SPECS = sorted(CORPUS.glob("*.yaml")) + SHIPPED + [ROOT / "dpdesign.yaml"]
HINT = "update docs/spec-reference.md (or the validator)"

_MARKER = re.compile(r"<!--\s*spec-kind:\s*([^>]*?)\s*-->")
_CELL_SPLIT = re.compile(r"(?<!\\)\|")


def documented(text: str | None = None) -> dict[str, dict[str, str]]:
    """Per kind, the documented key paths with the first word of their "required" cell
    ("yes", "no" or a condition)."""
    text = REFERENCE.read_text(encoding="utf-8") if text is None else text
    lines = text.splitlines()
    out: dict[str, dict[str, str]] = {}
    for i, line in enumerate(lines):
        m = _MARKER.search(line)
        if not m:
            continue
        kinds = [k.strip() for k in m.group(1).split(",") if k.strip()]
        unknown = set(kinds) - set(KINDS)
        assert not unknown, f"docs/spec-reference.md line {i + 1}: unknown spec kind(s) {sorted(unknown)}"
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        rows = []
        while j < len(lines) and lines[j].lstrip().startswith("|"):
            rows.append(lines[j])
            j += 1
        assert len(rows) > 2, f"docs/spec-reference.md line {i + 1}: no table after the spec-kind marker"
        header = [c.strip() for c in _CELL_SPLIT.split(rows[0].strip().strip("|"))]
        assert header[:3] == ["key", "type and unit", "required"], f"table header at line {i + 2}: {header}"
        for row in rows[2:]:
            cells = [c.strip() for c in _CELL_SPLIT.split(row.strip().strip("|"))]
            keys = re.findall(r"`([^`]+)`", cells[0])
            assert keys, f"docs/spec-reference.md: a row without a key path: {row}"
            word = re.split(r"[\s,(]", cells[2].lower(), maxsplit=1)[0]
            for kind in kinds:
                for key in keys:
                    assert key not in out.setdefault(kind, {}), f"{kind}: `{key}` documented twice"
                    out[kind][key] = word if word in ("yes", "no") else "conditional"
    return out


def accepted(specs=SPECS) -> dict[str, dict[str, tuple[bool, bool]]]:
    """Per kind, the key paths the validators accepted over ``specs`` with (required in some
    call, required in every call)."""
    out: dict[str, dict[str, tuple[bool, bool]]] = {}
    for spec in specs:
        _, per_kind = accepted_keys(spec)
        for kind, paths in per_kind.items():
            have = out.setdefault(kind, {})
            for p, (some, every) in paths.items():
                s0, e0 = have.get(p, (False, True))
                have[p] = (s0 or some, e0 and every)
    return out


def key_mismatch(kind: str, got: dict[str, tuple[bool, bool]], doc: dict[str, str]) -> str:
    """"" when the key paths of ``kind`` agree, else what is missing, extra or wrongly marked."""
    problems = []
    missing = sorted(set(got) - set(doc))
    extra = sorted(set(doc) - set(got))
    if missing:
        problems.append(f"accepted by the validator but not documented: {missing}")
    if extra:
        problems.append(f"documented but not accepted by the validator (or not reached by the corpus "
                        f"tests/data/spec-coverage/): {extra}")
    for p in sorted(set(got) & set(doc)):
        some, every = got[p]
        if every and doc[p] != "yes":
            problems.append(f"`{p}` is always required by the validator but documented as '{doc[p]}'")
        if doc[p] == "yes" and not every:
            problems.append(f"`{p}` is documented as required but the validator does not always require it")
        if doc[p] == "no" and some:
            problems.append(f"`{p}` is documented as not required but the validator requires it in some case")
    if not problems:
        return ""
    return f"spec kind '{kind}': " + "; ".join(problems) + f"; {HINT}"


@pytest.fixture(scope="module")
def doc_keys():
    return documented()


@pytest.fixture(scope="module")
def got_keys():
    return accepted()


def test_every_kind_is_documented(doc_keys, got_keys):
    assert set(doc_keys) == set(KINDS), f"kinds with a table: {sorted(doc_keys)}; expected {KINDS}"
    assert set(got_keys) == set(KINDS), f"kinds the corpus covers: {sorted(got_keys)}"


@pytest.mark.parametrize("kind", KINDS)
def test_documented_keys_equal_accepted_keys(kind, doc_keys, got_keys):
    msg = key_mismatch(kind, got_keys.get(kind, {}), doc_keys.get(kind, {}))
    assert not msg, msg


# -- (b) static scan ---------------------------------------------------------------------------

SCANNED = sorted((ROOT / "dpdesign" / "files").glob("*.py")) + [ROOT / "dpdesign" / "core" / "validate.py"]


def _names(node: ast.AST, env: dict) -> set[str] | None:
    """The key names a ``mapping`` argument can hold, or None when it is not a literal, a
    module-level constant or a ``+``/conditional/``sorted``/``list``/``tuple`` of them."""
    if isinstance(node, (ast.List, ast.Tuple, ast.Set)):
        out: set[str] = set()
        for elt in node.elts:
            if not (isinstance(elt, ast.Constant) and isinstance(elt.value, str)):
                return None
            out.add(elt.value)
        return out
    if isinstance(node, ast.Name):
        if node.id not in env:   # a local variable or parameter
            return None
        value = env[node.id]
        if isinstance(value, (list, tuple, set, frozenset, dict)) and all(isinstance(v, str) for v in value):
            return set(value)
        return None
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _names(node.left, env), _names(node.right, env)
        return None if left is None or right is None else left | right
    if isinstance(node, ast.IfExp):
        body, orelse = _names(node.body, env), _names(node.orelse, env)
        return None if body is None or orelse is None else body | orelse
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("sorted", "list", "tuple")
            and len(node.args) == 1):
        return _names(node.args[0], env)
    return None


def static_mapping_keys(files=SCANNED) -> dict[str, set[str]]:
    """Per ``file:line``, the key names of every ``.mapping(...)`` call whose first argument
    resolves against the module's globals (at the time of the call: a monkeypatched constant
    counts)."""
    out: dict[str, set[str]] = {}
    for f in files:
        rel = f.relative_to(ROOT)
        module = importlib.import_module(".".join(rel.with_suffix("").parts))
        tree = ast.parse(f.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "mapping"
                    and node.args):
                names = _names(node.args[0], vars(module))
                if names is not None:
                    out[f"{rel}:{node.lineno}"] = names
    return out


def undocumented_names(static: dict[str, set[str]], doc: dict[str, dict[str, str]]) -> dict[str, list[str]]:
    last = {p.rsplit(".", 1)[-1] for paths in doc.values() for p in paths}
    bad = {where: sorted(names - last) for where, names in static.items()}
    return {where: names for where, names in bad.items() if names}


def test_static_mapping_keys_are_documented(doc_keys):
    static = static_mapping_keys()
    assert len(static) >= 40, f"only {len(static)} resolvable mapping calls found: is the scan broken?"
    bad = undocumented_names(static, doc_keys)
    assert not bad, f"keys given to Node.mapping that no documented key path ends with: {bad}; {HINT}"


# -- the check fails for an undocumented key ---------------------------------------------------

def test_an_undocumented_key_fails(monkeypatch, doc_keys):
    """A key added to a validator's module constant (here the truth model's top-level keys,
    :data:`dpdesign.modelling.vessel.TRUTH_KEYS` as the vessel parser sees it) without
    documentation is reported by (a), naming the key and the file to update, and by (b)."""
    monkeypatch.setattr(vessel_spec, "TRUTH_KEYS", (*vessel_spec.TRUTH_KEYS, "hull_colour"))
    got = accepted([ROOT / "specs" / "vessels" / "cybership2-truth.yaml"])["truth-model"]
    assert "truth_model.hull_colour" in got
    msg = key_mismatch("truth-model", got, {k: v for k, v in doc_keys["truth-model"].items() if k in got})
    assert "not documented: ['truth_model.hull_colour']" in msg and "docs/spec-reference.md" in msg
    bad = undocumented_names(static_mapping_keys([ROOT / "dpdesign" / "files" / "vessel_spec.py"]), doc_keys)
    assert any(names == ["hull_colour"] for names in bad.values()), bad


def test_a_documented_key_the_validator_refuses_fails(doc_keys, got_keys):
    """The other direction: a documented key no validator accepts (a stale row) is reported."""
    doc = dict(doc_keys["scenario"], **{"waves.height_m": "no"})
    msg = key_mismatch("scenario", got_keys["scenario"], doc)
    assert "not accepted by the validator" in msg and "waves.height_m" in msg


def test_a_wrong_required_mark_fails(doc_keys, got_keys):
    doc = dict(doc_keys["vessel"], yaw_rate_limit_deg_s="no")
    msg = key_mismatch("vessel", got_keys["vessel"], doc)
    assert "`yaw_rate_limit_deg_s` is always required" in msg


def test_the_reference_parser_reads_shared_and_multi_key_rows():
    text = ("<!-- spec-kind: lmi, lti-plant -->\n\n| key | type and unit | required | default | meaning |\n"
            "|---|---|---|---|---|\n| `a.b`, `a.c` | number | if `x` \\| y | — | m |\n")
    assert documented(text) == {"lmi": {"a.b": "conditional", "a.c": "conditional"},
                                "lti-plant": {"a.b": "conditional", "a.c": "conditional"}}
