"""Elementwise backends of the simulator's blocks: one implementation of each block, run on
numpy arrays for a batch and on Python floats for a single run.

The blocks of the simulator (:mod:`dpdesign.modelling.plant`, :mod:`dpdesign.sim.sensors`,
:mod:`dpdesign.sim.estimators`, :mod:`dpdesign.sim.controller`, :mod:`dpdesign.sim.thrusters`)
write their formulas with arithmetic operators and the few elementwise functions of a
*backend* ``xp``, chosen once per block (the kernel passes :func:`backend` (B)):

* :data:`ARRAYS` -- numpy: each state component is an array of shape (B,) (B runs advanced
  together); a sequence of k components may be a (k, B) array;
* :data:`FLOATS` -- Python floats and the :mod:`math` functions: each component is a float
  (the single run, B = 1), because numpy's per-call overhead on (1,) arrays is about ten
  times the cost of the float arithmetic.

The two give the same numbers: the operators are IEEE operations either way, ``minimum``,
``maximum``, ``where`` and ``abs`` select exactly as numpy does (NaN included), and
``cos``, ``sin``, ``arctan2`` and ``sqrt`` are the C library's in both (numpy's own SIMD
versions are used only with AVX512, where the float and the array forms can differ in the
last bit; the tests compare single and batched runs).  Matrix products stay numpy in both,
on (k, B) arrays (:meth:`batch` builds one from k components, :meth:`unbatch` takes the
components back), so that their summation order does not depend on the backend.

Data-dependent control flow (the chapter-7 allocation of :mod:`dpdesign.allocation`: the
sector test of 7.3.6, the fixed point of (D.47)-(D.49), the limit search) is written once with
``any`` (is the branch needed by some run?), ``branch`` (a lazy selection: the float backend
evaluates only the taken side, the array backend both sides, and only where the condition is
mixed; where a condition holds for every run, ``all``, the callers run the one side directly),
``choose`` (options[idx] run by run), ``pick`` (the same with options made on demand: the float
backend makes only the one chosen) and ``take``/``put`` (the runs of a mask as a smaller batch,
and back); with floats ``any`` and ``all`` are the bool itself, ``take``/``put`` the identity.  Logical negation is
``not_`` (``~`` is an integer operation on Python bools).
"""

from __future__ import annotations

import math
import operator

import numpy as np


def _minimum(a, b):
    return a if a <= b or a != a else b          # numpy.minimum: NaN propagates


def _maximum(a, b):
    return a if a >= b or a != a else b


def _where(c, a, b):
    return a if c else b


def _branch(c, if_true, if_false):
    return if_true() if c else if_false()


def _array_branch(c, if_true, if_false):
    """where(c, if_true(), if_false()) over the tuples the two callables return; a side is
    evaluated only if some run takes it (the other side's values, where not taken, are not used:
    floating-point warnings there are silenced)."""
    if np.all(c):
        return if_true()
    if not np.any(c):
        return if_false()
    with np.errstate(all="ignore"):
        a, b = if_true(), if_false()
    return tuple(np.where(c, x, y) for x, y in zip(a, b))


def _array_choose(idx, options):
    if isinstance(options[0], (list, tuple)):   # sequences of components: each component chosen
        return [_array_choose(idx, [o[j] for o in options]) for j in range(len(options[0]))]
    out = options[-1]
    for k in range(len(options) - 2, -1, -1):
        out = np.where(idx == k, options[k], out)
    return out


def _array_pick(idx, n, make):
    return _array_choose(idx, [make(j) for j in range(n)])


def _array_put(mask, full, sub):
    sub = np.asarray(sub)
    out = np.array(np.broadcast_to(full, mask.shape), dtype=np.result_type(np.asarray(full), sub))
    out[mask] = sub
    return out


# math.erf, math.tanh and math.hypot elementwise: numpy's own tanh and its C-library hypot
# differ from them in the last bit on some arguments (Python's hypot is its own, more accurate
# algorithm), and the two backends must give the same numbers.
_erf_vec = np.vectorize(math.erf, otypes=[float])
_tanh_vec = np.vectorize(math.tanh, otypes=[float])


def _erf_array(x):
    return _erf_vec(x)


def _tanh_array(x):
    return _tanh_vec(x)


def _hypot_array(x, y):
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    return np.fromiter(map(math.hypot, x.ravel().tolist(), y.ravel().tolist()), float, x.size).reshape(x.shape)


class _Arrays:
    """Numpy ufuncs on (B,) components (a batch)."""

    name = "arrays"
    cos, sin, arctan2, sqrt, abs = np.cos, np.sin, np.arctan2, np.sqrt, np.abs
    minimum, maximum, where, isfinite = np.minimum, np.maximum, staticmethod(np.where), np.isfinite
    floor, not_ = np.floor, np.logical_not
    hypot, tanh, erf = staticmethod(_hypot_array), staticmethod(_tanh_array), staticmethod(_erf_array)
    any, all = staticmethod(np.any), staticmethod(np.all)
    branch, choose, pick = staticmethod(_array_branch), staticmethod(_array_choose), staticmethod(_array_pick)

    @staticmethod
    def take(mask: np.ndarray, a):
        """The runs of ``mask`` of component ``a`` (a constant stays a constant)."""
        return a[mask] if np.ndim(a) else a

    put = staticmethod(_array_put)
    put.__doc__ = "Component ``full`` with the runs of ``mask`` replaced by ``sub``."

    @staticmethod
    def full(B: int, value: float) -> np.ndarray:
        """B copies of ``value``: one component."""
        return np.full(B, float(value))

    @staticmethod
    def unbatch(a: np.ndarray):
        """An array (..., B) as nested components: itself (indexing it gives the (B,) rows)."""
        return a

    @staticmethod
    def batch(components) -> np.ndarray:
        """k components as a (k, B) array (a new one unless ``components`` is already an array)."""
        return np.asarray(components, dtype=float)

    @staticmethod
    def rows(a: np.ndarray) -> np.ndarray:
        """A (k, B) array indexed by component (``rows(a)[i]`` is component i, writable): itself."""
        return a


class _Floats:
    """The :mod:`math` functions on float components (one run)."""

    name = "floats"
    cos, sin, arctan2, sqrt, abs = math.cos, math.sin, math.atan2, math.sqrt, abs
    minimum, maximum, where, isfinite = staticmethod(_minimum), staticmethod(_maximum), staticmethod(_where), \
        math.isfinite
    hypot, floor, tanh, erf, not_, any, all = math.hypot, math.floor, math.tanh, math.erf, operator.not_, bool, bool
    branch = staticmethod(_branch)

    @staticmethod
    def choose(idx, options):
        """options[idx] (run by run with arrays; options may be sequences of components)."""
        return options[idx]

    @staticmethod
    def pick(idx, n, make):
        """make(idx): option idx of the n options ``make(j)``, made on demand (with arrays all n
        are made and chosen from run by run, :meth:`choose`)."""
        return make(idx)

    @staticmethod
    def take(mask, a):
        return a

    @staticmethod
    def put(mask, full, sub):
        return sub

    @staticmethod
    def full(B: int, value: float) -> float:
        return float(value)

    @staticmethod
    def unbatch(a: np.ndarray):
        """An array (..., 1) as nested lists of floats (its last axis, B = 1, dropped)."""
        return a[..., 0].tolist()

    @staticmethod
    def batch(components) -> np.ndarray:
        """k float components as a (k, 1) array."""
        return np.asarray(components, dtype=float).reshape(-1, 1)

    @staticmethod
    def rows(a: np.ndarray) -> np.ndarray:
        """A (k, 1) array as the 1-D view a[:, 0] (the same memory: numpy's scalar and slice
        operations on it cost half those on the 2-D array)."""
        return a[:, 0]


ARRAYS = _Arrays()
FLOATS = _Floats()


def backend(B: int):
    """The backend of B runs: :data:`FLOATS` for one run, else :data:`ARRAYS`."""
    return FLOATS if B == 1 else ARRAYS
