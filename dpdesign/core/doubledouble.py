"""Matrix arithmetic in double-double with rigorous entrywise error bounds.

A value is a pair (hi, lo) of float64 arrays with its exact value within ``err`` (an entrywise
float64 upper bound, :class:`DD`) of hi + lo.  Products use the error-free transformations of
Dekker (1971) and Knuth: ``two_sum`` and ``two_prod`` (Veltkamp splitting) return a float64 result
and its exact rounding error, and the matrix product accumulates them along the inner dimension
(the "Dot2" scheme of Ogita, Rump and Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput.
26, 2005), so the computed product is as accurate as if computed in twice the working precision:
|exact - (hi + lo)| <= gamma_n^2 |A||B| + (cross terms), about 1e-32 relative to the terms.

What for: the bounded-real inequality of a near-optimal high-gain closed loop is a difference of
terms 1e7 times larger than itself (:mod:`dpdesign.certify.brl`); formed in float64 its rounding
alone exceeds its margin, formed here it is exact to ~1e-23 of the terms.

Assumptions (checked by the callers' scaling, not here): no overflow (|x| < 1e150, where Veltkamp's
split is exact) and no underflow of the error terms (values not below ~1e-290).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: unit roundoff of float64
U = float(np.finfo(float).eps) / 2.0
#: Veltkamp's splitting constant 2^27 + 1
_SPLIT = 134217729.0


def gamma(k: int) -> float:
    """gamma_k = k u / (1 - k u), the standard bound of k rounding errors (Higham, ch. 3)."""
    return k * U / (1.0 - k * U)


def two_sum(a, b):
    """s = fl(a + b) and e with a + b = s + e exactly (Knuth)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a, b):
    """p = fl(a b) and e with a b = p + e exactly (Dekker, Veltkamp splitting)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, al * bl - (((p - ah * bh) - al * bh) - ah * bl)


@dataclass(frozen=True)
class DD:
    """A double-double matrix: its exact value lies within ``err`` (entrywise) of ``hi + lo``."""

    hi: np.ndarray
    lo: np.ndarray
    err: np.ndarray

    @staticmethod
    def of(a) -> DD:
        """A float64 array, exactly."""
        a = np.asarray(a, dtype=float)
        return DD(a, np.zeros_like(a), np.zeros_like(a))

    @property
    def T(self) -> DD:
        return DD(self.hi.T, self.lo.T, self.err.T)

    @property
    def abs(self) -> np.ndarray:
        """An entrywise upper bound of |exact value| (float64, rounded up by a relative 4u)."""
        return (np.abs(self.hi) + np.abs(self.lo) + self.err) * (1.0 + 4 * U)

    def value(self) -> tuple[np.ndarray, np.ndarray]:
        """hi + lo rounded to float64, and the bound of its distance to the exact value."""
        v = self.hi + self.lo
        return v, (self.err + U * np.abs(v)) * (1.0 + 4 * U)

    def __add__(self, other: DD) -> DD:
        s, e = two_sum(self.hi, other.hi)
        lo = self.lo + other.lo          # rounding error <= u |lo sum|, then <= u |e + lo|
        t = e + lo
        hi, lo2 = two_sum(s, t)
        err = (self.err + other.err + 2 * U * (np.abs(self.lo) + np.abs(other.lo) + np.abs(e))) * (1.0 + 8 * U)
        return DD(hi, lo2, err)

    def __neg__(self) -> DD:
        return DD(-self.hi, -self.lo, self.err)

    def __sub__(self, other: DD) -> DD:
        return self + (-other)

    def scale(self, c: float) -> DD:
        """c times the matrix, c a float64 scalar."""
        p, e = two_prod(self.hi, c)
        lo = e + self.lo * c
        err = (abs(c) * self.err + 2 * U * (np.abs(e) + np.abs(self.lo * c))) * (1.0 + 8 * U)
        return DD(p, lo, err)

    def __matmul__(self, other: DD) -> DD:
        return matmul(self, other)


def matmul(a: DD, b: DD) -> DD:
    """a @ b in double-double: the hi parts by Dot2 along the inner dimension (error-free products
    and sums, the error terms summed in float64), the cross terms hi lo + lo hi in float64; the
    bound covers the summed error terms (gamma_{2k} of their magnitudes), the cross terms'
    rounding (gamma_{k+1}), the dropped lo lo and the operands' own errors."""
    ah, bh = np.atleast_2d(a.hi), np.atleast_2d(b.hi)
    m, k = ah.shape
    n = bh.shape[1]
    s = np.zeros((m, n))
    c = np.zeros((m, n))          # the float64 sum of every rounding error of s's products and sums
    cabs = np.zeros((m, n))       # the sum of their magnitudes (for the bound of c's own rounding)
    for j in range(k):
        p, ep = two_prod(ah[:, j:j + 1], bh[j:j + 1, :])
        s, es = two_sum(s, p)
        c += ep + es
        cabs += np.abs(ep) + np.abs(es)
    cross = a.hi @ b.lo + a.lo @ b.hi
    ahabs, bhabs = np.abs(a.hi), np.abs(b.hi)
    cross_abs = ahabs @ np.abs(b.lo) + np.abs(a.lo) @ bhabs
    t = c + cross
    hi, lo = two_sum(s, t)
    aab, bab = a.abs, b.abs
    err = (gamma(2 * k + 2) * (cabs + cross_abs + np.abs(t))
           + np.abs(a.lo) @ np.abs(b.lo)
           + aab @ b.err + a.err @ bab) * (1.0 + gamma(2 * k + 4))
    return DD(hi, lo, 2.0 * err)


__all__ = ["DD", "U", "gamma", "matmul", "two_prod", "two_sum"]
