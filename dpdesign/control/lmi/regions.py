"""LMI regions of the complex plane (Chilali-Gahinet), thesis Definition 5.1-5.2,
eq. (5.34)-(5.40), Theorem 5.2.

A region is D = {z : f_D(z) = alpha + z beta + conj(z) beta^T < 0} (5.35);
intersections stack the characteristic functions block-diagonally (5.36).  The
closed loop A_cl = A - B K has all its poles in D iff some X = X^T > 0 satisfies

    alpha (x) X + beta (x) V + beta^T (x) V^T < 0,   V = A X + B Y = A_cl X   (5.37)-(5.38)

Pieces provided (all with rates in rad/s):

* :func:`half_plane`  Re z < -a (decay rate a): alpha = 2a, beta = 1;
* :func:`disk`        |z + c| < q (maximum bandwidth): alpha = [[-q, c], [c, -q]],
  beta = [[0, 1], [0, 0]];
* :func:`sector`      |Im z| < -Re z tan(theta) (damping >= cos theta):
  alpha = 0, beta = [[sin theta, cos theta], [-cos theta, sin theta]];
* :func:`vertical_strip`   -h_max < Re z < -h_min: alpha = diag(2 h_min, -2 h_max),
  beta = diag(1, -1);
* :func:`horizontal_strip` |Im z| < w: alpha = -2 w I, beta = [[0, 1], [-1, 0]].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RegionPiece:
    """One LMI region {z : alpha + z beta + conj(z) beta^T < 0} with a readable label."""

    kind: str
    label: str
    alpha: np.ndarray
    beta: np.ndarray

    @property
    def order(self) -> int:
        return self.alpha.shape[0]

    def characteristic(self, z: complex) -> np.ndarray:
        """f_D(z) of eq. (5.35), a Hermitian matrix."""
        return self.alpha + z * self.beta + np.conj(z) * self.beta.T

    def margin(self, z: complex) -> float:
        """lambda_max(f_D(z)): negative iff z lies inside the region."""
        F = self.characteristic(z)
        return float(np.linalg.eigvalsh(0.5 * (F + F.conj().T))[-1])

    def lmi(self, X: np.ndarray, V: np.ndarray) -> np.ndarray:
        """alpha (x) X + beta (x) V + beta^T (x) V^T of eq. (5.37) (numpy, float64)."""
        return np.kron(self.alpha, X) + np.kron(self.beta, V) + np.kron(self.beta.T, V.T)


def half_plane(decay_rate: float) -> RegionPiece:
    """Re z < -a: every mode decays at least like exp(-a t)."""
    a = float(decay_rate)
    return RegionPiece("half-plane", f"Re(s) < {-a:g}", np.array([[2.0 * a]]), np.array([[1.0]]))


def disk(radius: float, center: float = 0.0) -> RegionPiece:
    """|z + c| < q: the disk of radius q centred at -c (maximum bandwidth q + c)."""
    q, c = float(radius), float(center)
    if not q > 0:
        raise ValueError(f"disk radius must be positive; got {q}")
    return RegionPiece("disk", f"|s + {c:g}| < {q:g}", np.array([[-q, c], [c, -q]]),
                       np.array([[0.0, 1.0], [0.0, 0.0]]))


def sector(half_angle_rad: float) -> RegionPiece:
    """Conic sector of half-angle theta about the negative real axis (damping >= cos theta)."""
    th = float(half_angle_rad)
    if not 0 < th < np.pi / 2:
        raise ValueError(f"sector half-angle must be in (0, pi/2) rad; got {th}")
    s, c = np.sin(th), np.cos(th)
    return RegionPiece("sector", f"damping >= {np.cos(th):.4g}", np.zeros((2, 2)),
                       np.array([[s, c], [-c, s]]))


def min_damping(zeta: float) -> RegionPiece:
    """Sector with cos(theta) = zeta: every pole has relative damping at least zeta."""
    if not 0 < zeta < 1:
        raise ValueError(f"minimum damping must be in (0, 1); got {zeta}")
    return sector(float(np.arccos(zeta)))


def vertical_strip(h_min: float, h_max: float) -> RegionPiece:
    """-h_max < Re z < -h_min."""
    if not h_max > h_min:
        raise ValueError(f"vertical strip needs h_max > h_min; got {h_min}, {h_max}")
    return RegionPiece("vertical-strip", f"{-h_max:g} < Re(s) < {-h_min:g}",
                       np.diag([2.0 * h_min, -2.0 * h_max]), np.diag([1.0, -1.0]))


def horizontal_strip(w: float) -> RegionPiece:
    """|Im z| < w (limits the damped oscillation frequency)."""
    if not w > 0:
        raise ValueError(f"horizontal strip half-width must be positive; got {w}")
    return RegionPiece("horizontal-strip", f"|Im(s)| < {w:g}", -2.0 * float(w) * np.eye(2),
                       np.array([[0.0, 1.0], [-1.0, 0.0]]))


@dataclass(frozen=True)
class PoleCheck:
    """Closed-loop poles against every region piece: the worst margin per piece."""

    poles: np.ndarray
    margins: dict[str, float]

    @property
    def ok(self) -> bool:
        return all(m < 0 for m in self.margins.values())


def check_poles(poles: np.ndarray, pieces: tuple[RegionPiece, ...]) -> PoleCheck:
    """lambda_max(f_D(p)) maximised over the poles p, for every piece (negative = inside)."""
    margins = {}
    for pc in pieces:
        margins[pc.label] = max(pc.margin(complex(p)) for p in poles) if len(poles) else -np.inf
    return PoleCheck(np.asarray(poles), margins)


# -- geometry: is an intersection of pieces empty? ------------------------------------------
#: the open left half-plane Re s < 0 where every closed-loop pole must lie (the Lyapunov,
#: bounded-real and H2 LMIs imply stability), intersected with every region implicitly
STABILITY = "the open left half-plane Re s < 0 (stability)"


def real_section(piece: RegionPiece) -> tuple[float, float]:
    """The piece's intersection with the real axis, an open interval (lo, hi) (possibly
    infinite at either end), from the parameters in its alpha of (5.35).  A piece of a kind
    not listed here (rebuilt from a file) is taken as the whole axis: that never calls a
    region empty that is not."""
    a = piece.alpha
    if piece.kind == "half-plane":
        return -np.inf, -0.5 * float(a[0, 0])
    if piece.kind == "disk":
        q, c = -float(a[0, 0]), float(a[0, 1])
        return -c - q, -c + q
    if piece.kind == "sector":
        return -np.inf, 0.0
    if piece.kind == "vertical-strip":
        return -0.5 * float(-a[1, 1]), -0.5 * float(a[0, 0])
    return -np.inf, np.inf


def describe_piece(piece: RegionPiece) -> str:
    """The piece in an engineer's words, with its parameters (rad/s)."""
    a = piece.alpha
    if piece.kind == "half-plane":
        return f"half-plane Re s < {-0.5 * float(a[0, 0]):g}"
    if piece.kind == "disk":
        q, c = -float(a[0, 0]), float(a[0, 1])
        return f"disk radius {q:g} rad/s centred at {-c if c else 0.0:g}"
    if piece.kind == "sector":
        th = float(np.arctan2(piece.beta[0, 0], piece.beta[0, 1]))
        return f"sector damping >= {np.cos(th):.4g} (half-angle {np.rad2deg(th):.4g} deg)"
    if piece.kind == "vertical-strip":
        return f"vertical strip {-0.5 * float(-a[1, 1]):g} < Re s < {-0.5 * float(a[0, 0]):g}"
    if piece.kind == "horizontal-strip":
        return f"horizontal strip |Im s| < {-0.5 * float(a[0, 0]):g}"
    return f"{piece.kind} {piece.label}"


@dataclass(frozen=True)
class RegionIntersection:
    """Whether the intersection of region pieces with the open left half-plane is empty.

    Exact for the pieces of this module: each is convex and symmetric about the real axis,
    so with z it holds conj(z) and their mean Re z; the intersection is empty iff its real
    section is, and that is the intersection of the pieces' real intervals.  By Helly's
    theorem in one dimension, intervals without a common point have two without one:
    ``left`` (index of the piece whose section starts furthest right, at ``lo``) and
    ``right`` (the piece whose section ends furthest left, at ``hi``); ``None`` stands for
    :data:`STABILITY`.  ``left == right`` is a piece empty on its own in Re s < 0."""

    empty: bool
    lo: float
    hi: float
    left: int | None
    right: int | None

    def message(self, pieces: tuple[RegionPiece, ...]) -> str:
        """Why the region is empty, naming the pieces (1-based, as listed in the spec)."""
        if not self.empty:
            return "the pole region is not empty"

        def name(i, first):
            if i is None:
                return STABILITY
            return f"{'region piece' if first else 'piece'} {i + 1} ({describe_piece(pieces[i])})"

        if self.left == self.right or self.right is None or self.left is None:
            i = self.left if self.left is not None else self.right
            where = f"it lies in Re s > {self.lo:g}" if self.left is not None else f"it lies in Re s < {self.hi:g}"
            return (f"region piece {i + 1} ({describe_piece(pieces[i])}) has no point in {STABILITY}: {where}, "
                    "and every closed-loop pole must lie there")
        a, b = sorted((self.left, self.right))
        side = {self.left: f"Re s > {self.lo:g}", self.right: f"Re s < {self.hi:g}"}
        return (f"{name(a, True)} and {name(b, False)} have no point in common: piece {a + 1} lies in {side[a]}, "
                f"piece {b + 1} in {side[b]}")


def region_intersection(pieces: tuple[RegionPiece, ...]) -> RegionIntersection:
    """The geometry of :class:`RegionIntersection` for ``pieces`` and Re s < 0."""
    lo, left = -np.inf, None
    hi, right = 0.0, None
    for i, pc in enumerate(pieces):
        l, h = real_section(pc)
        if l > lo:
            lo, left = l, i
        if h < hi:
            hi, right = h, i
    return RegionIntersection(bool(lo >= hi), float(lo), float(hi), left, right)
