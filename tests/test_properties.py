"""Property-based tests of the hostile-input contract (docs/reliability.md), with Hypothesis.

Malformed controller specs, vessel specs, gain files, scenarios and demand CSVs are generated
from the shipped Cybership II files by random edits (a value replaced by a hostile one, a key
deleted or added, a number scaled, the text cut short or given junk) and handed to the command
that reads them.  Whatever the input, the command must

* end with one of its promised exit codes (0, 1 for a failed check, 2 for bad input, 4 for a
  proven infeasibility; 3 for a stated numerical refusal or a diverged simulation, never for
  allocate), with no traceback and no internal error;
* write nothing outside its ``-o`` folder (or ``--output`` file), remove no file it did not
  write, and leave no temporary file;
* write nothing at all when it refuses.

Profiles (registered in conftest.py): ``ci``, the default, 30 cases per property, and ``long``,
2,000 per property (10,000 in all), run by ``python benchmarks/fuzz_long.py`` or selected with
``pytest --hypothesis-profile=long``.
"""

from __future__ import annotations

import copy
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import event, given
from hypothesis import strategies as st
from shipped import GOLDEN, PD, PID, SWAY, TRUTH, VESSEL, nominal_vessel_text
from typer.testing import CliRunner

from dpdesign.cli import app
from dpdesign.core.atomic import TMP_PREFIX

runner = CliRunner()

HOSTILE = [None, "", " ", "\x00", "a\x07b", "../../escape", "/", "/dev/zero", "x" * 300, "nan", "1e3",
           -1, 0, 1, 2.7, -1e-9, 1e-300, 1e300, 1e12, math.nan, math.inf, -math.inf, True, False,
           [], [1], [1.0, 2.0, 3.0, 4.0], [[1e9, 0, 0], [0, 1e9, 0], [0, 0, 1e9]], [[1, 2], [3, 4]],
           {}, {"k": 1}, [[[[[[1]]]]]], {"a": {"b": {"c": [None]}}}]
FACTORS = [-1.0, 0.0, 1e-8, 1e-3, 0.5, 2.0, 1e3, 1e8]
JUNK = ["\t", ": :", "&a [*a, *a]", "!!python/object/apply:os.system ['true']", "\x00", "{", "- -",
        "*undefined", "key: value\nkey: value", "? complex\n: key", "%TAG ! x", "\ufeff", "]]]"]


# -- edits --------------------------------------------------------------------------------------
def paths_of(doc, skip=("certificate", "poles", "P")) -> list[tuple]:
    """Every key path of a parsed document (the certificate and pole lists collapsed)."""
    out: list[tuple] = []

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                out.append(path + (k,))
                if k not in skip:
                    walk(v, path + (k,))
        elif isinstance(node, list):
            for i, v in enumerate(node):
                out.append(path + (i,))
                walk(v, path + (i,))
    walk(doc, ())
    return out


def _parent(doc, path):
    node = doc
    for k in path[:-1]:
        node = node[k]
    return node


def apply_edit(doc, edit) -> None:
    op, path, arg = edit
    parent = _parent(doc, path)
    key = path[-1]
    if op == "set":
        parent[key] = copy.deepcopy(arg)   # the HOSTILE values are shared: never edit them
    elif op == "delete":
        del parent[key]
    elif op == "add" and isinstance(parent[key], dict):
        parent[key]["unexpected_" + str(arg)[:8]] = 1.0
    elif op == "scale":
        v = parent[key]
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            parent[key] = v * arg
        elif isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v):
            parent[key] = [x * arg for x in v]


@st.composite
def edited_text(draw, base: dict) -> str:
    """YAML text of ``base`` after one to three random edits and perhaps a text-level change."""
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = paths_of(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["set", "set", "delete", "add", "scale", "scale"]))
        arg = draw(st.sampled_from(FACTORS)) if op == "scale" else draw(st.sampled_from(HOSTILE))
        apply_edit(doc, (op, path, arg))
    text = yaml.safe_dump(doc, allow_unicode=True, sort_keys=False)
    cut = draw(st.sampled_from(["none", "none", "none", "truncate", "junk", "duplicate"]))
    if cut == "truncate":
        text = text[:draw(st.integers(0, max(len(text) - 1, 0)))]
    elif cut == "junk":
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from(JUNK)) + text[at:]
    elif cut == "duplicate":
        lines = text.splitlines(keepends=True)
        i = draw(st.integers(0, len(lines) - 1))
        text = "".join(lines[:i + 1] + lines[i:])
    return text


# -- the contract -------------------------------------------------------------------------------
def _files(root: Path) -> dict[Path, bytes]:
    return {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}


def check_contract(args: list, root: Path, out: Path, allowed: frozenset) -> int:
    """Run ``dpdesign -q ARGS`` and assert the contract; ``out`` is the -o folder or output file."""
    user = (out / "user-notes.png") if out.suffix == "" else out.with_name("user-notes.csv")
    user.parent.mkdir(parents=True, exist_ok=True)
    user.write_bytes(b"not written by dpdesign")
    before = _files(root)
    res = runner.invoke(app, ["-q", *map(str, args)])
    text = res.output
    assert res.exception is None or isinstance(res.exception, SystemExit), (res.exception, text)
    assert "Traceback" not in text and "internal error" not in text, text
    code = res.exit_code
    event(f"exit {code}")
    if code == 3:
        event("exit 3: " + text.strip().splitlines()[0][:90])
    assert code in allowed, (code, text)
    after = _files(root)
    inside = out if out.suffix == "" else None
    for p, content in before.items():
        assert after.get(p) == content, f"{p} changed or removed ({text})"
    for p in set(after) - set(before):
        assert p.name.startswith(TMP_PREFIX) is False, f"temporary file left: {p}"
        assert code == 0, f"{p} written although the command refused ({code}: {text})"
        assert (inside is not None and inside in p.parents) or p == out, f"{p} written outside -o"
    assert not [p for p in root.rglob(TMP_PREFIX + "*")], "temporary file left"
    return code


def run_case(files: dict[str, str], command, allowed: frozenset) -> int:
    """Write ``files`` (name -> text) into a fresh folder ``root`` and check the contract for
    ``command(root)``, which returns the arguments; the output location is ``root/a/b/out``
    (``root/a/b/setpoints.csv`` for an ``--output`` file), two levels down so that a name
    like ``../../x`` would land inside ``root`` and be seen."""
    with tempfile.TemporaryDirectory(prefix="dpdesign-prop-") as tmp:
        root = Path(tmp)
        for name, text in files.items():
            (root / name).write_text(text)
        args, out = command(root)
        return check_contract(args, root, out, allowed)


def _load(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


# the controller spec's vessel: the shipped one without its loading set, written beside the spec by
# each case (a design that validates is then synthesised in ~1 s instead of ~10 s: the loading-set
# analysis is not what these cases probe; the vessel property below keeps the loading set)
PID_BASE = {**_load(PID), "vessel": "vessel.yaml"}
NOMINAL_VESSEL = nominal_vessel_text()
VESSEL_BASE = _load(VESSEL)
SCENARIO_BASE = {**_load(SWAY), "vessel": str(TRUTH), "duration_s": 1.0, "output": {}}
SCENARIO_BASE["allocation"] = {**SCENARIO_BASE["allocation"], "alpha_max_deg": [10.0]}


@pytest.fixture(scope="module")
def pid_gain_doc() -> dict:
    """The committed cs2-pid gain file, with its robust section (its P_i tampered with too), without the
    hull bounds' certificates and the sampled-data section: 6 x 8 more matrices that make every drawn
    text four times longer (the hull certificate's reader is the P(lambda) one's; tests/test_hull_certificate.py)."""
    doc = _load(GOLDEN / "cs2-pid.gains.yaml")
    doc.pop("sampled_data", None)
    for w in doc["robust"]["worst_case_norms"].values():
        w.pop("hinf_upper_certificate", None)
    return doc


# -- properties ---------------------------------------------------------------------------------
# Exit 3 is in every set as the stated numerical refusal of docs/reliability.md (check_contract
# refuses a traceback or an internal error whatever the code).
def _synth(root: Path):
    out = root / "a" / "b" / "out"
    return ["synth", root / "spec.yaml", "-o", out], out


@given(text=edited_text(PID_BASE))
def test_malformed_controller_specs(text):
    run_case({"spec.yaml": text, "vessel.yaml": NOMINAL_VESSEL}, _synth, frozenset({0, 2, 3, 4}))


@pytest.mark.slow      # 31 s: each valid vessel runs the robust analysis over its loading set (the slow tier runs it)
@given(text=edited_text(VESSEL_BASE))
def test_malformed_vessel_specs(text):
    spec = yaml.safe_dump(PID_BASE)
    run_case({"vessel.yaml": text, "spec.yaml": spec}, _synth, frozenset({0, 2, 3, 4}))


@pytest.mark.slow      # 10-12 s: CI's slow tier runs it
@given(data=st.data())
def test_tampered_gain_files(pid_gain_doc, data):
    text = data.draw(edited_text(pid_gain_doc))
    run_case({"g.gains.yaml": text},
             lambda root: (["rmax", "check", root / "g.gains.yaml", "--json"], root / "a" / "b" / "out"),
             frozenset({0, 1, 2, 3}))


@given(text=edited_text(SCENARIO_BASE))
def test_malformed_scenarios(text):
    def command(root: Path):
        out = root / "a" / "b" / "out"
        return ["simulate", root / "scenario.yaml", "--design", PD, "-o", out, "--no-plots", "--workers", "1",
                "--run-timeout", "60"], out
    run_case({"scenario.yaml": text}, command, frozenset({0, 2, 3}))


NUMBER = st.floats(-1e6, 1e6, allow_nan=False).map(repr)
FIELD = st.one_of(NUMBER, st.sampled_from(["0", "1.5", "-3", "1e3", "nan", "inf", "-inf", "", "abc", "1e400",
                                           "0x10", "1_0", " 2 ", "\x00", "x" * 200, "1,5", '"1"']),
                  st.floats(allow_nan=True, allow_infinity=True).map(repr))
ROW = st.one_of(st.lists(NUMBER, min_size=4, max_size=4), st.lists(FIELD, min_size=4, max_size=4),
                st.lists(FIELD, min_size=0, max_size=6))
HEADERS = ["t,tau_surge,tau_sway,tau_yaw"] * 4 + [
    "t,tau_surge,tau_sway", "t,tau_surge,tau_sway,tau_yaw,extra", "tau_surge,t,tau_sway,tau_yaw", "", "# comment",
    "t;tau_surge;tau_sway;tau_yaw"]


@given(header=st.sampled_from(HEADERS),
       rows=st.lists(ROW, min_size=0, max_size=12),
       ending=st.sampled_from(["\n", "\r\n", ""]), timed=st.booleans())
def test_malformed_demand_csvs(header, rows, ending, timed):
    if timed:   # an increasing time column, as in a real demand file
        rows = [[f"{0.1 * i:g}", *r[1:]] if r else r for i, r in enumerate(rows)]
    text = ending.join([header, *(",".join(r) for r in rows)]) + ending
    run_case({"demand.csv": text},
             lambda root: (["allocate", "--vessel", TRUTH, "--input", root / "demand.csv", "--output",
                            root / "a" / "b" / "setpoints.csv"], root / "a" / "b" / "setpoints.csv"),
             frozenset({0, 2}))
