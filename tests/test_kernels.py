"""The numerical kernels pinned before numpy loads (dpdesign.core.kernels): the rules, and that a
process which imports dpdesign first really runs OpenBLAS's Haswell kernel (asked from OpenBLAS
itself, so the test fails where the pin does not take effect)."""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import pytest

from dpdesign.core.kernels import BLAS_CORE, NUMPY_DISABLED, OPT_OUT, PIN_VARIABLES, PinOutcome, cpu_flags, decide_pin

AVX2 = frozenset({"avx2", "fma", "sse2"})


def test_rules_of_the_pin():
    linux = ("x86_64", "Linux", AVX2, (2, 4))
    pin = decide_pin({}, {}, *linux)
    assert pin.outcome is PinOutcome.PINNED
    assert dict(pin.variables) == {"OPENBLAS_CORETYPE": BLAS_CORE, "MKL_CBWR": "AVX2",
                                   "NPY_DISABLE_CPU_FEATURES": NUMPY_DISABLED}
    # numpy before 2.4 has other dispatch names: its SIMD paths are left alone, the BLAS kernel is pinned
    assert dict(decide_pin({}, {}, "x86_64", "Linux", AVX2, (2, 2)).variables).keys() == {"OPENBLAS_CORETYPE",
                                                                                           "MKL_CBWR"}
    for var in PIN_VARIABLES:
        assert decide_pin({var: "x"}, {}, *linux).outcome is PinOutcome.USER_SET
    assert decide_pin({OPT_OUT: "1"}, {}, *linux).outcome is PinOutcome.OPTED_OUT
    assert decide_pin({OPT_OUT: "0"}, {}, *linux).outcome is PinOutcome.PINNED
    assert decide_pin({}, {"numpy": object()}, *linux).outcome is PinOutcome.NUMPY_LOADED
    assert decide_pin({}, {}, "arm64", "Darwin", frozenset(), (2, 4)).outcome is PinOutcome.UNSUPPORTED_PLATFORM
    assert decide_pin({}, {}, "x86_64", "Windows", AVX2, (2, 4)).outcome is PinOutcome.UNSUPPORTED_PLATFORM
    assert decide_pin({}, {}, "x86_64", "Linux", frozenset({"avx", "sse2"}), (2, 4)).outcome is PinOutcome.NO_AVX2
    assert not decide_pin({OPT_OUT: "1"}, {}, *linux).variables


def test_cpu_flags_of_a_cpuinfo_file(tmp_path):
    f = tmp_path / "cpuinfo"
    f.write_text("processor\t: 0\nflags\t\t: fpu sse2 avx avx2 fma\nprocessor\t: 1\nflags\t\t: fpu\n")
    assert cpu_flags(str(f)) == {"fpu", "sse2", "avx", "avx2", "fma"}
    assert cpu_flags(str(tmp_path / "none")) == frozenset()


PROBE = ("import dpdesign, numpy, json; from dpdesign.core.kernels import kernel_state; "
         "import os; s = kernel_state(); print(json.dumps({**s.as_dict(), "
         "'npy': os.environ.get('NPY_DISABLE_CPU_FEATURES')}))")


def _probe(**env) -> dict:
    clean = {k: v for k, v in os.environ.items() if k not in (*PIN_VARIABLES, OPT_OUT)}
    out = subprocess.run([sys.executable, "-c", PROBE], env={**clean, **env}, capture_output=True, text=True,
                         check=True, timeout=120)
    return json.loads(out.stdout)


@pytest.mark.skipif(platform.system() != "Linux" or platform.machine() != "x86_64"
                    or not {"avx2", "fma"} <= cpu_flags(), reason="the pin applies to x86-64 Linux with AVX2")
def test_a_process_importing_dpdesign_first_runs_the_pinned_kernels():
    pinned = _probe()
    assert pinned["pin"] == "pinned" and pinned["blas_core"] == BLAS_CORE
    assert pinned["npy"] == NUMPY_DISABLED
    # a kernel the user chooses is kept, and the probe sees it (so the check above can fail)
    chosen = _probe(OPENBLAS_CORETYPE="Sandybridge")
    assert chosen["pin"] == "user_set" and chosen["blas_core"] == "Sandybridge"
    assert _probe(**{OPT_OUT: "1"})["pin"] == "opted_out"


@pytest.mark.skipif(platform.system() != "Linux" or platform.machine() != "x86_64"
                    or not {"avx2", "fma"} <= cpu_flags(), reason="the pin applies to x86-64 Linux with AVX2")
def test_the_test_processes_compute_with_the_pinned_kernels():
    """conftest.py imports dpdesign before numpy: the suite's numbers are the command line's."""
    from dpdesign.core.kernels import kernel_state

    state = kernel_state()
    assert state.pin.outcome in (PinOutcome.PINNED, PinOutcome.USER_SET), state.describe()
    if state.pin.outcome is PinOutcome.PINNED:
        assert state.blas_core == BLAS_CORE
