"""Shared fixtures: the shipped Cybership II designs, synthesised once per session."""

from __future__ import annotations

import os

# One BLAS/OpenMP thread per test process, set before numpy is first imported: the suite runs in
# pytest-xdist workers (pyproject.toml addopts), one per core, and OpenBLAS's own threads on top of
# them oversubscribe the cores (its spinning threads made an 80-state Riccati test 15x slower on a
# loaded 2-core machine).  An explicit setting in the environment is kept.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

# The kernels the command line computes with (dpdesign.core.kernels: OpenBLAS's Haswell kernel, numpy's
# SIMD up to x86-64-v3 on x86-64 Linux with AVX2), pinned before numpy loads, so that the tests' numbers
# are those of `dpdesign` on any such machine.
import dpdesign  # noqa: E402, F401, I001  (before numpy: the pin)

from pathlib import Path  # noqa: E402

import pytest  # noqa: E402
from hypothesis import HealthCheck, settings  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
CS2_CONTROLLERS = [SPECS / "controllers" / f"cs2-{n}.yaml" for n in ("pid", "afb-low", "afb-high")]

# Hypothesis profiles of tests/test_properties.py: "ci" by default, "long" for
# benchmarks/fuzz_long.py (``--hypothesis-profile=NAME`` chooses).  No deadline: a case's
# time is that of a whole command, and the suite's speed is watched as a whole.  "ci" is
# derandomised (the same 30 cases on every run and machine: a failing CI run fails again when
# rerun, and a passing one does not depend on luck); "long" explores new cases each time.
_PROFILE = dict(deadline=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("ci", max_examples=30, derandomize=True, **_PROFILE)
settings.register_profile("long", max_examples=2000, **_PROFILE)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def cs2_results(tmp_path_factory):
    """The three thesis designs (cs2-pid, cs2-afb-low, cs2-afb-high), synthesised on the nominal
    vessel (:func:`nominal_vessel`: the gain files without their ``robust`` section)."""
    from shipped import nominal_spec

    from dpdesign.pipeline.synth import synthesise_file

    folder = tmp_path_factory.mktemp("nominal-specs")
    return {p.stem: synthesise_file(nominal_spec(p, folder)) for p in CS2_CONTROLLERS}


@pytest.fixture(scope="session")
def cs2_gainfiles(tmp_path_factory, cs2_results):
    from dpdesign.files.gainfile import write_gain_file

    d = tmp_path_factory.mktemp("gains")
    paths = {}
    for name, res in cs2_results.items():
        paths[name] = write_gain_file(d / f"{name}.gains.yaml", res.document)
    return paths


def _shared(tmp_path_factory, which: str):
    from shared_synthesis import shared_synthesis

    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent          # the run's folder, shared by the workers (gw0, gw1, ...)
    s = shared_synthesis(base, which)
    assert s.exit_code == 0, s.output
    return s


@pytest.fixture(scope="session")
def shipped_synthesis(tmp_path_factory):
    """Every shipped controller spec and hand-tuned observer spec synthesised once for the whole
    run, all xdist workers together (tests/shared_synthesis.py; about 100 s: slow-tier tests only)."""
    return _shared(tmp_path_factory, "all")


@pytest.fixture(scope="session")
def quick_synthesis(tmp_path_factory):
    """The fast tier's shared synthesis (tests/shared_synthesis.py ``QUICK_SPECS``): cs2-pid,
    cs2-afb-high, cs2-backstepping and the hand-tuned observers, once for all workers."""
    return _shared(tmp_path_factory, "quick")


@pytest.fixture(scope="session")
def shipped_gains(quick_synthesis):
    """The folder of the quick set's gain files (``dpdesign regress --gains`` input); a regress of
    shipped controller specs against it takes :func:`quick_controllers` as its spec folder."""
    return quick_synthesis.gains


@pytest.fixture(scope="session")
def quick_controllers(tmp_path_factory):
    """A spec folder with links to the shipped cs2-pid and cs2-afb-high controller specs (their
    text, hence their SHA-256, unchanged), beside a link to the shipped vessels."""
    from shared_synthesis import QUICK_CONTROLLERS

    root = tmp_path_factory.mktemp("quick-specs")
    (root / "vessels").symlink_to(SPECS / "vessels")
    folder = root / "controllers"
    folder.mkdir()
    for p in QUICK_CONTROLLERS:
        (folder / p.name).symlink_to(p)
    return folder
