"""Hand-off to python-control and MATLAB (docs/handoff.md): ``import dpdesign`` and its lazy API,
the named StateSpace systems, and ``dpdesign export`` to .mat / JSON.

The numbers are checked against independent sources: the gain files parsed here with PyYAML,
the .mat files read back with :func:`scipy.io.loadmat`, the closed loop assembled here from
(5.50), the H-inf norms recomputed by python-control (``control.norm``, its own Hamiltonian
bisection) and compared with the norms the gain files store.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import control
import numpy as np
import pytest
import yaml
from scipy.io import loadmat
from shipped import nominal_spec
from typer.testing import CliRunner

import dpdesign
from dpdesign.cli import app

ROOT = Path(__file__).resolve().parents[1]
#: every shipped gain file: the golden ones and the scenarios' own (the loop-designed observers are
#: in both, with the same design: the golden copy is taken)
_GOLDEN = sorted((ROOT / "tests" / "golden").glob("*.gains.yaml"))
SHIPPED = _GOLDEN + [p for p in sorted((ROOT / "specs" / "scenarios" / "gains").glob("*.gains.yaml"))
                     if p.name not in {g.name for g in _GOLDEN}]
TAU = ["tau_surge", "tau_sway", "tau_yaw"]
W = ["w_surge", "w_sway", "w_yaw"]
HINF_RTOL = 1e-6


@functools.cache
def _parsed(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def _doc(path: Path) -> dict:
    """The gain file's document, parsed once per path (the loop observers' files are 130-160 kB of YAML:
    about a second each); a copy, so a test may edit it."""
    return copy.deepcopy(_parsed(path))


def _is_observer(path: Path) -> bool:
    return _doc(path)["schema"] == "dpdesign.observer-gains/1"


CONTROLLERS = [p for p in SHIPPED if not _is_observer(p)]
OBSERVERS = [p for p in SHIPPED if _is_observer(p)]


def _same(stored, exported) -> bool:
    """Bit for bit: the gain file's list of rows and the exported array (empty: both empty)."""
    a = np.array(stored, dtype=float)
    b = np.asarray(exported)
    if a.size == 0:
        return b.size == 0
    return a.shape == b.shape and b.dtype == np.float64 and np.array_equal(a, b)


def _cells(x) -> list[str]:
    return [str(np.asarray(c).item()) for c in np.asarray(x).ravel()]


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Every shipped gain file through one ``dpdesign export`` per format."""
    out = {}
    for fmt in ("mat", "json"):
        d = tmp_path_factory.mktemp(fmt)
        res = CliRunner().invoke(app, ["-q", "export", *map(str, SHIPPED), "--format", fmt, "-o", str(d), "--json"])
        assert res.exit_code == 0, res.output
        listed = json.loads(res.stdout)
        assert [Path(r["file"]).name for r in listed] == [f"{_doc(p)['name']}.{fmt}" for p in SHIPPED]
        out[fmt] = d
    return out


def _mat(exported, path: Path) -> dict:
    return loadmat(exported["mat"] / f"{_doc(path)['name']}.mat")


def _mat_cells(exported, path: Path) -> dict:
    return loadmat(exported["mat"] / f"{_doc(path)['name']}.mat", simplify_cells=True)


# -- import dpdesign ---------------------------------------------------------------------


def test_import_dpdesign_loads_no_numerics():
    code = ("import sys, dpdesign; heavy = [m for m in ('numpy', 'scipy', 'control', 'cvxpy', 'dpdesign.api') "
            "if m in sys.modules]; print(heavy); print(callable(dpdesign.load_gains), 'numpy' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert r.stdout.split("\n")[:2] == ["[]", "True True"]
    assert {"load_gains", "load_spec", "synthesise", "closed_loop_ss", "observer_ss", "export"} <= set(dir(dpdesign))
    with pytest.raises(AttributeError):
        dpdesign.no_such_function  # noqa: B018


def test_load_gains_and_spec_dispatch():
    from dpdesign.files.gainfile import GainFile
    from dpdesign.files.observer_gains import ObserverGainFile

    assert isinstance(dpdesign.load_gains(ROOT / "tests/golden/cs2-pid.gains.yaml"), GainFile)
    assert isinstance(dpdesign.load_gains(ROOT / "tests/golden/cs2-imu.gains.yaml"), ObserverGainFile)
    spec = dpdesign.load_spec(ROOT / "specs/controllers/cs2-pid.yaml")
    assert type(spec).__name__ == "PolePlacementSpec"


def test_synthesise_gives_the_golden_closed_loop(tmp_path):
    """synthesise(spec) is what synth writes: its closed loop is the golden file's (regress tolerance);
    the spec on its vessel without the loading set (the same gains; no robust analysis to wait for)."""
    res = dpdesign.synthesise(dpdesign.load_spec(nominal_spec(ROOT / "specs/controllers/cs2-pid.yaml", tmp_path)))
    assert res.name == "cs2-pid" and res.document["schema"] == "dpdesign.gains/1"
    fresh = dpdesign.closed_loop_ss(res)
    gold = dpdesign.closed_loop_ss(ROOT / "tests/golden/cs2-pid.gains.yaml")
    np.testing.assert_allclose(fresh.A, gold.A, rtol=1e-9, atol=0)
    assert fresh.state_labels == gold.state_labels and fresh.output_labels == gold.output_labels


# -- StateSpace objects ------------------------------------------------------------------


@pytest.mark.parametrize("path", CONTROLLERS, ids=lambda p: p.name)
def test_closed_loop_ss_names_and_matrices(path):
    doc = _doc(path)
    sys_ = dpdesign.closed_loop_ss(path)
    n_a = doc["acceleration_filter"]["n_a"]
    states = ["xi_x", "xi_y", "xi_psi", "x", "y", "psi", "u", "v", "r"] + [f"a_f{i + 1}" for i in range(n_a)]
    if "closed_loop" in doc:
        assert doc["closed_loop"]["states"] == states
    assert sys_.name == doc["name"]
    assert sys_.state_labels == states and sys_.input_labels == W and sys_.output_labels == states + TAU
    # (5.50) assembled here from the gain file's numbers
    g = doc["gains"]
    M, D = np.array(doc["vessel"]["M"]), np.array(doc["vessel"]["D"])
    G = np.array(doc["vessel"].get("G", np.zeros((3, 3))))
    Ki, Kp, Kd = (np.array(g[k]) for k in ("Ki", "Kp", "Kd"))
    Ka = np.array(g["Ka"]) if n_a else np.zeros((3, 0))
    Minv = np.linalg.inv(M)
    n = 9 + n_a
    A = np.zeros((n, n))
    A[0:3, 3:6] = A[3:6, 6:9] = np.eye(3)
    rows = np.hstack([Ki, Kp + G, D + Kd, Ka])
    A[6:9, :] -= Minv @ rows
    E = np.zeros((n, 3))
    E[6:9] = Minv
    if n_a:
        af = doc["acceleration_filter"]
        BM = np.array(af["B_f"]) @ np.array(af["Pi"]) @ Minv
        A[9:, :] -= BM @ rows
        A[9:, 9:] += np.array(af["A_f"])
        E[9:] = BM
    np.testing.assert_allclose(sys_.A, A, rtol=1e-12, atol=1e-12 * np.abs(A).max())
    np.testing.assert_allclose(sys_.B, E, rtol=1e-12, atol=0)
    assert np.array_equal(sys_.C, np.vstack([np.eye(n), -np.hstack([Ki, Kp, Kd, Ka])]))
    assert np.array_equal(sys_.D, np.zeros((n + 3, 3)))


@pytest.mark.parametrize("path", OBSERVERS, ids=lambda p: p.name)
def test_observer_ss_names_and_matrices(path):
    ss = _doc(path)["state_space"]
    o = dpdesign.observer_ss(path)
    assert o.name == _doc(path)["name"]
    assert o.state_labels == ss["states"] and o.input_labels == ss["inputs"] and o.output_labels == ss["outputs"]
    for k in "ABCD":
        assert _same(ss[k], getattr(o, k)), k


def test_wrong_kind_of_gain_file_for_the_system_is_refused():
    from dpdesign.core.errors import InputError

    with pytest.raises(InputError, match="observer gain file"):
        dpdesign.closed_loop_ss(ROOT / "tests/golden/cs2-imu.gains.yaml")
    with pytest.raises(InputError, match="controller gain file"):
        dpdesign.observer_ss(ROOT / "tests/golden/cs2-pid.gains.yaml")


def test_api_refuses_a_bad_format_and_a_non_spec_with_the_typed_error(tmp_path):
    """A bad argument of an api function is an InputError naming it (exit 2 on the command line), not an
    internal KeyError."""
    from dpdesign.core.errors import InputError

    with pytest.raises(InputError, match="--format.*'xls'") as ei:
        dpdesign.export([ROOT / "tests/golden/cs2-pid.gains.yaml"], tmp_path / "x", fmt="xls")
    assert ei.value.exit_code == 2 and not (tmp_path / "x").exists()
    with pytest.raises(InputError, match="at 'spec'.*found a int") as ei:
        dpdesign.synthesise(42)
    assert ei.value.key == "spec" and ei.value.exit_code == 2


# -- H-inf by python-control against the stored norms --------------------------------------


def _hinf_pairs(exported):
    """(file, channel, python-control's H-inf of the exported .mat system, stored H-inf)."""
    out = []
    for path in CONTROLLERS:
        norms = _doc(path).get("norms") or {}
        if not norms:
            continue
        S = _mat_cells(exported, path)
        sys_ = control.ss(S["A"], S["B"], S["C"], S["D"])   # as MATLAB would: ss(S.A, S.B, S.C, S.D)
        outs, ins = list(S["outputs"]), list(S["inputs"])
        named = dpdesign.closed_loop_ss(path)
        for label, ch in norms.items():
            sub = sys_[outs.index(ch["output"]), ins.index(ch["input"])]
            h = control.norm(sub, p="inf", tol=1e-10, method="scipy")
            # the named system's sub-system of the same signals is the same channel
            assert np.array_equal(named[[ch["output"]], [ch["input"]]].C, np.atleast_2d(sub.C))
            out.append((path.name, label, h, ch["hinf"]))
    return out


def test_exported_closed_loop_reproduces_the_stored_hinf_norms(exported):
    pairs = _hinf_pairs(exported)
    assert len(pairs) >= 6 * 6
    rel = {(f, lab): abs(h - stored) / stored for f, lab, h, stored in pairs}
    worst = max(rel, key=rel.get)
    assert rel[worst] <= HINF_RTOL, (worst, rel[worst])


# -- .mat: bit for bit ---------------------------------------------------------------------


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_mat_export_is_bit_exact(exported, path):
    doc = _doc(path)
    S = _mat(exported, path)
    C = _mat_cells(exported, path)
    assert C["schema"] == "dpdesign.export/1" and C["name"] == doc["name"]
    assert C["source_schema"] == doc["schema"]
    assert C["source_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    v = doc["vessel"]
    assert _same(v["M"], S["vessel_M"]) and _same(v["D"], S["vessel_D"])
    assert _same(v.get("G", np.zeros((3, 3))), S["vessel_G"])
    if "rmax" in doc:
        assert C["rmax_rad_s"] == doc["rmax"]["rad_s"] and C["rmax_deg_s"] == doc["rmax"]["deg_s"]
    else:
        assert "rmax_rad_s" not in C
    if _is_observer(path):
        ss = doc["state_space"]
        assert C["kind"] == "observer"
        for k in ("A", "B", "C", "D", "S_z"):
            assert _same(ss[k], S[k]), k
        for k, val in doc["gains"].items():
            assert _same(val, S[k]), k
        assert _cells(S["states"]) == ss["states"] and _cells(S["inputs"]) == ss["inputs"]
        assert _cells(S["outputs"]) == ss["outputs"]
        return
    g, af = doc["gains"], doc["acceleration_filter"]
    assert C["kind"] == "controller" and C["n_a"] == af["n_a"]
    for k in ("Ki", "Kp", "Kd", "Ka"):
        assert _same(g[k], S[k]), k
    for k in ("A_f", "B_f", "Pi"):
        assert _same(af[k], S[k]), k
    Ka = np.array(g["Ka"]) if af["n_a"] else np.zeros((3, 0))
    K = np.hstack([np.array(g["Ki"]), np.array(g["Kp"]), np.array(g["Kd"]), Ka])
    assert np.array_equal(S["K"], K)
    named = dpdesign.closed_loop_ss(path)
    for k in "ABCD":
        assert np.array_equal(S[k], getattr(named, k)), k
    assert _cells(S["states"]) == named.state_labels and _cells(S["inputs"]) == W
    assert _cells(S["outputs"]) == named.state_labels + TAU
    stored = doc.get("norms") or {}
    assert len(C.get("norms", {})) == len(stored)
    for entry in C.get("norms", {}).values():
        ref = stored[entry["channel"]]
        assert entry["input"] == ref["input"] and entry["output"] == ref["output"]
        for k in ("hinf", "hinf_lmi", "h2", "energy_to_peak", "hinf_peak_frequency_rad_s"):
            assert entry[k] == ref[k], k


def test_mat_norm_fields_are_matlab_names(exported):
    C = _mat_cells(exported, ROOT / "tests/golden/cs2-afb-high.gains.yaml")
    assert sorted(C["norms"]) == sorted(["w_surge_to_x", "w_surge_to_tau_surge", "w_sway_to_y", "w_sway_to_tau_sway",
                                         "w_yaw_to_psi", "w_yaw_to_tau_yaw"])


# -- JSON: the same numbers ------------------------------------------------------------------


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_json_export_reproduces_the_numbers(exported, path):
    name = _doc(path)["name"]
    J = json.loads((exported["json"] / f"{name}.json").read_text())
    S = _mat(exported, path)
    C = _mat_cells(exported, path)
    for k, val in J.items():
        if isinstance(val, list) and val and all(isinstance(x, str) for x in val):
            assert val == _cells(S[k]), k
        elif isinstance(val, list):
            assert _same(val, S[k]), k
        elif k == "norms":
            assert val == C["norms"]
        else:
            assert val == C[k], k
    assert set(J) == {k for k in S if not k.startswith("__")}


def test_export_is_reproducible(exported, tmp_path):
    path = ROOT / "tests/golden/cs2-imu.gains.yaml"
    res = CliRunner().invoke(app, ["-q", "export", str(path), "-o", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "cs2-imu.mat").read_bytes() == (exported["mat"] / "cs2-imu.mat").read_bytes()


# -- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize("bad", ["specs/controllers/cs2-pid.yaml", "README.md", "tests/golden"])
def test_export_of_a_non_gain_file_exits_2_naming_it(tmp_path, bad):
    out = tmp_path / "out"
    good = str(ROOT / "tests/golden/cs2-pid.gains.yaml")
    res = CliRunner().invoke(app, ["export", good, str(ROOT / bad), "-o", str(out)])
    assert res.exit_code == 2, res.output
    assert str(ROOT / bad) in res.stderr and "Traceback" not in res.output
    assert not out.exists()      # all or nothing: the good file was not written either


def test_export_refuses_a_bad_format_and_duplicate_names(tmp_path):
    good = str(ROOT / "tests/golden/cs2-pid.gains.yaml")
    res = CliRunner().invoke(app, ["export", good, "--format", "xls", "-o", str(tmp_path / "a")])
    assert res.exit_code == 2 and "--format" in res.stderr
    res = CliRunner().invoke(app, ["export", good, good, "-o", str(tmp_path / "b")])
    assert res.exit_code == 2 and "duplicates" in res.stderr
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_export_help_shows_no_placeholder_for_the_json_flag():
    res = CliRunner().invoke(app, ["export", "--help"], env={"COLUMNS": "120"})
    line = next(x for x in res.output.splitlines() if "--json" in x)
    assert "<bool>" not in line and "mat|json" in res.output
