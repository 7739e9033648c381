"""Reproducible numerical kernels: the same BLAS kernel and numpy SIMD paths on every x86-64 machine.

Why.  A certificate is decided at fixed points (a margin SDP at a grid rate, a float64 eigenvalue
test), and near the boundary of what a design can prove the SDP's answer depends on the last bits of
its linear algebra: Clarabel's interior-point method and numpy's ``linalg`` call the BLAS / LAPACK of
the OpenBLAS that numpy and scipy ship, and OpenBLAS picks a CPU-specific kernel at load time (its
Haswell kernel on an AVX2 machine, SkylakeX on an AVX512 one, Sandybridge on an AVX-only one), whose
sums are ordered differently.  Measured on the shipped Cybership II designs: the same build with
OpenBLAS's Sandybridge kernel instead of Haswell moved the robust r_max values by 0.1-1 deg/s and the
second-stage gain of ``cs2-lmi-robust`` in its 4th digit, so ten committed report files differed.
Every one of those numbers is certified either way; they are not *reproducible* unless every machine
computes with the same kernels.

What.  :func:`pin_kernels`, called by ``import dpdesign`` before numpy or scipy is loaded, fixes
(through the variables the libraries read when they load):

* ``OPENBLAS_CORETYPE=Haswell``: OpenBLAS's AVX2 + FMA kernel, which every x86-64 CPU with AVX2 and FMA
  runs (Intel since 2013, AMD since 2015), so an AVX512 machine computes what an AVX2 machine does;
* ``MKL_CBWR=AVX2``: the same for an MKL build of numpy (MKL's conditional numerical reproducibility);
* ``NPY_DISABLE_CPU_FEATURES=X86_V4 AVX512_ICL AVX512_SPR`` (numpy >= 2.4, whose dispatch groups these
  are): numpy's AVX512 loops (its own exp, log, sin, ...) are not used, so its ufuncs take the x86-64-v3
  paths an AVX2 machine takes.

Nothing is pinned where the user has set any of these variables (theirs win), where
``DPDESIGN_NATIVE_KERNELS=1``, where numpy was imported before dpdesign (the kernels are chosen; a
notebook that imports numpy first computes with the native ones), on anything but x86-64 Linux (the
CPU's features are read from ``/proc/cpuinfo``), or on a CPU without AVX2 and FMA (the Haswell kernel
would not run).  :func:`kernel_state` says which case holds and which OpenBLAS kernel is running;
``dpdesign build --check`` prints it, because a committed report can only be compared on the same
kernels.  The cost: OpenBLAS's Haswell kernel instead of SkylakeX's AVX512 one on large matrix
products; dpdesign's matrices are at most a few hundred states, where the difference is small.

This module imports nothing but the standard library: it must run before numpy loads.
"""

from __future__ import annotations

import enum
import os
import platform
import sys
from dataclasses import dataclass
from importlib import metadata

#: the OpenBLAS kernel pinned (OpenBLAS's name for its AVX2 + FMA kernel)
BLAS_CORE = "Haswell"
#: numpy's dispatch groups above x86-64-v3 (numpy >= 2.4)
NUMPY_DISABLED = "X86_V4 AVX512_ICL AVX512_SPR"
#: the first numpy whose dispatch groups are :data:`NUMPY_DISABLED`'s names
NUMPY_GROUPS_SINCE = (2, 4)
#: the variables a pin sets; a user who set any of them keeps them all as they are
PIN_VARIABLES = ("OPENBLAS_CORETYPE", "MKL_CBWR", "NPY_DISABLE_CPU_FEATURES")
#: set to 1 to compute with the machine's native kernels
OPT_OUT = "DPDESIGN_NATIVE_KERNELS"


class PinOutcome(enum.Enum):
    """Whether the kernels were pinned, and why not."""

    PINNED = "pinned"
    USER_SET = "user_set"                   # the user set one of PIN_VARIABLES
    OPTED_OUT = "opted_out"                 # DPDESIGN_NATIVE_KERNELS=1
    NUMPY_LOADED = "numpy_loaded"           # numpy or scipy was imported before dpdesign
    UNSUPPORTED_PLATFORM = "unsupported_platform"   # not x86-64 Linux
    NO_AVX2 = "no_avx2"                     # the CPU lacks AVX2 or FMA

    @property
    def reason(self) -> str:
        return {
            PinOutcome.PINNED: f"pinned by dpdesign (OpenBLAS {BLAS_CORE}, numpy SIMD up to x86-64-v3)",
            PinOutcome.USER_SET: "not pinned: set by the user (" + ", ".join(PIN_VARIABLES) + ")",
            PinOutcome.OPTED_OUT: f"not pinned: {OPT_OUT}=1",
            PinOutcome.NUMPY_LOADED: "not pinned: numpy was imported before dpdesign",
            PinOutcome.UNSUPPORTED_PLATFORM: "not pinned: only x86-64 Linux is pinned",
            PinOutcome.NO_AVX2: f"not pinned: this CPU lacks AVX2/FMA, which OpenBLAS's {BLAS_CORE} kernel needs",
        }[self]


@dataclass(frozen=True)
class KernelPin:
    """What :func:`pin_kernels` did: the outcome and the variables it set (empty unless pinned)."""

    outcome: PinOutcome
    variables: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class KernelState:
    """The pin and the kernel that runs: ``blas_core`` is OpenBLAS's own name for its loaded kernel
    (None where no OpenBLAS is loaded or it cannot be asked)."""

    pin: KernelPin
    blas_core: str | None

    def describe(self) -> str:
        core = self.blas_core or "not OpenBLAS or unknown"
        return f"numerical kernels: BLAS kernel {core}; {self.pin.outcome.reason}"

    def as_dict(self) -> dict:
        return {"pin": self.pin.outcome.value, "blas_core": self.blas_core,
                "variables": dict(self.pin.variables)}


def cpu_flags(cpuinfo: str = "/proc/cpuinfo") -> frozenset[str]:
    """The CPU feature flags of the first processor in ``cpuinfo`` (empty where it cannot be read)."""
    try:
        with open(cpuinfo, encoding="ascii", errors="replace") as f:
            for line in f:
                if line.startswith("flags"):
                    return frozenset(line.split(":", 1)[1].split())
    except OSError:
        pass
    return frozenset()


def _numpy_version() -> tuple[int, ...]:
    try:
        return tuple(int(p) for p in metadata.version("numpy").split(".")[:2])
    except (metadata.PackageNotFoundError, ValueError):
        return (0,)


def decide_pin(environ, loaded_modules, machine: str, system: str, flags: frozenset[str],
               numpy_version: tuple[int, ...]) -> KernelPin:
    """The pin for the given environment (no side effects): see the module docstring for the rules.

    >>> decide_pin({}, {}, "x86_64", "Linux", frozenset({"avx2", "fma"}), (2, 4)).outcome.value
    'pinned'
    >>> decide_pin({"OPENBLAS_CORETYPE": "Sandybridge"}, {}, "x86_64", "Linux",
    ...            frozenset({"avx2", "fma"}), (2, 4)).outcome.value
    'user_set'
    """
    if environ.get(OPT_OUT, "") not in ("", "0"):
        return KernelPin(PinOutcome.OPTED_OUT)
    if any(v in environ for v in PIN_VARIABLES):
        return KernelPin(PinOutcome.USER_SET)
    if "numpy" in loaded_modules or "scipy" in loaded_modules:
        return KernelPin(PinOutcome.NUMPY_LOADED)
    if system != "Linux" or machine.lower() not in ("x86_64", "amd64"):
        return KernelPin(PinOutcome.UNSUPPORTED_PLATFORM)
    if not {"avx2", "fma"} <= flags:
        return KernelPin(PinOutcome.NO_AVX2)
    variables = [("OPENBLAS_CORETYPE", BLAS_CORE), ("MKL_CBWR", "AVX2")]
    if numpy_version >= NUMPY_GROUPS_SINCE:
        variables.append(("NPY_DISABLE_CPU_FEATURES", NUMPY_DISABLED))
    return KernelPin(PinOutcome.PINNED, tuple(variables))


_PIN: KernelPin | None = None


def pin_kernels() -> KernelPin:
    """Pin the kernels for this process (once; later calls return the first decision)."""
    global _PIN
    if _PIN is None:
        machine, system = platform.machine(), platform.system()
        flags = cpu_flags() if system == "Linux" else frozenset()
        _PIN = decide_pin(os.environ, sys.modules, machine, system, flags, _numpy_version())
        for name, value in _PIN.variables:
            os.environ[name] = value
    return _PIN


def loaded_blas_core() -> str | None:
    """OpenBLAS's name of the kernel it runs (asked through its ``*get_corename*`` function of every
    OpenBLAS loaded in this process: numpy's and scipy's, which must agree), None where none is
    loaded or it cannot be asked (not Linux, or no such library)."""
    import ctypes

    try:
        with open("/proc/self/maps", encoding="ascii", errors="replace") as f:
            paths = sorted({fields[-1] for fields in map(str.split, f)
                            if len(fields) >= 6 and "openblas" in fields[-1].rsplit("/", 1)[-1]})
    except OSError:
        return None
    names = set()
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for symbol in ("openblas_get_corename", "scipy_openblas_get_corename64_",
                       "scipy_openblas_get_corename"):
            fn = getattr(lib, symbol, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                names.add(fn().decode("ascii", "replace"))
                break
    if not names:
        return None
    return " / ".join(sorted(names))


def kernel_state() -> KernelState:
    """The pin and the loaded OpenBLAS kernel (loads numpy and scipy's linear algebra to ask)."""
    import numpy  # noqa: F401  (the OpenBLAS kernels are chosen when these load)
    import scipy.linalg  # noqa: F401

    return KernelState(pin_kernels(), loaded_blas_core())


__all__ = ["BLAS_CORE", "KernelPin", "KernelState", "NUMPY_DISABLED", "OPT_OUT", "PIN_VARIABLES", "PinOutcome",
           "cpu_flags", "decide_pin", "kernel_state", "loaded_blas_core", "pin_kernels"]
