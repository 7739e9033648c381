"""Loading conditions: the set of design models (M, D) a vessel is operated with, from ballast to
fully loaded, as the vertices of a polytope in the parameters the closed loop is affine in.

**Parameterisation.** With the gains fixed, the closed loop (5.21) / (5.50) is

    nu_e' = M^-1 ( -(D + Kd) nu_e - (Kp + G) eta_e - Ki xi - Ka a_f + w ),
    a_f'  = A_f a_f + B_f Pi nu_e'  (the filtered measured acceleration),

so A_c and the disturbance input E are affine in the pair (M^-1, M^-1 D) and nothing else
depends on M or D.  The Lyapunov inequalities of Corollary 5.1 (and the bounded-real inequality
of an H-inf bound) are affine in (A_c, E), so one P that satisfies them at every vertex of a
polytope in (M^-1, M^-1 D) satisfies them on all of it (quadratic stability): the vertex
conditions prove the whole set.

**Two ways to give the set.**

* ``conditions``: named (M, D) pairs (ballast, loaded, ...).  The set certified is the convex
  hull of their (M^-1, M^-1 D): loadings between two conditions are taken to interpolate linearly
  in those parameters (exact for a load that scales M and D together; a statement to check for
  anything else).
* ``ranges``: relative half-widths about the nominal model, a factor f_m on the surge and sway
  masses m11, m22, f_i on the yaw inertia m33 and f_d on all of D, each in [1 - a, 1 + a].  For a
  diagonal M the entries of M^-1 are 1/(f_m m_ii) or 1/(f_i m33) and those of M^-1 D are
  f_d / f_m or f_d / f_i times constants: multilinear in (1/f_m, 1/f_i, f_d) over a box, so the
  image of the whole box lies in the convex hull of the images of its 8 corners (any point of a
  box is a convex combination of its corners with product weights, which a multilinear map
  carries over).  The corners are the vertices; the enclosure is exact at the corners and may be
  larger in between, never smaller.  A non-diagonal M (cross terms m23) would put products such
  as 1/f_m^2 into M^-1, which no vertex set of the box encloses by this argument: such a vessel
  gives its loading as ``conditions``.
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass

import numpy as np


class LoadingKind(str, enum.Enum):
    CONDITIONS = "conditions"
    RANGES = "ranges"


@dataclass(frozen=True)
class LoadingVertex:
    """One vertex of the loading set: a named design model."""

    name: str
    M: np.ndarray
    D: np.ndarray


@dataclass(frozen=True)
class LoadingRanges:
    """Relative half-widths of the mass (m11, m22), yaw-inertia (m33) and damping (all of D) factors."""

    mass: float = 0.0
    yaw_inertia: float = 0.0
    damping: float = 0.0

    def factors(self) -> list[tuple[str, float]]:
        return [(k, getattr(self, k)) for k in ("mass", "yaw_inertia", "damping") if getattr(self, k) > 0]


def scaled_model(M0: np.ndarray, D0: np.ndarray, f_m: float, f_i: float, f_d: float) -> tuple[np.ndarray, np.ndarray]:
    """M = diag(f_m, f_m, f_i) M0 and D = f_d D0 (M0 diagonal)."""
    return np.diag([f_m, f_m, f_i]) @ M0, f_d * D0


@dataclass(frozen=True)
class LoadingSet:
    """The vertices of the loading set and how they were given (module docstring)."""

    kind: LoadingKind
    vertices: tuple[LoadingVertex, ...]
    ranges: LoadingRanges | None = None
    M0: np.ndarray | None = None
    D0: np.ndarray | None = None

    @classmethod
    def from_ranges(cls, M0: np.ndarray, D0: np.ndarray, ranges: LoadingRanges) -> LoadingSet:
        """The corners of the box of factors (2^k for k non-zero ranges), named by their signs."""
        facs = ranges.factors()
        verts = []
        for signs in itertools.product((-1, 1), repeat=len(facs)):
            f = {"mass": 1.0, "yaw_inertia": 1.0, "damping": 1.0}
            label = []
            for (key, a), sgn in zip(facs, signs):
                f[key] = 1.0 + sgn * a
                label.append(f"{key}{'+' if sgn > 0 else '-'}{100 * a:g}%")
            M, D = scaled_model(M0, D0, f["mass"], f["yaw_inertia"], f["damping"])
            verts.append(LoadingVertex(" ".join(label) or "nominal", M, D))
        return cls(LoadingKind.RANGES, tuple(verts), ranges, M0, D0)

    def grid(self, levels: int = 3) -> list[LoadingVertex]:
        """Points inside the set for the frozen-parameter sanity check: for ranges, ``levels``
        values of every factor (the corners, the midpoints, the centre); for conditions, points
        on the segments between every pair of conditions, interpolated in (M^-1, M^-1 D)."""
        if self.kind is LoadingKind.RANGES:
            facs = self.ranges.factors()
            pts = []
            for combo in itertools.product(np.linspace(-1, 1, levels), repeat=len(facs)):
                f = {"mass": 1.0, "yaw_inertia": 1.0, "damping": 1.0}
                for (key, a), c in zip(facs, combo):
                    f[key] = 1.0 + c * a
                M, D = scaled_model(self.M0, self.D0, f["mass"], f["yaw_inertia"], f["damping"])
                pts.append(LoadingVertex(", ".join(f"{k} x{f[k]:.3g}" for k, _ in facs), M, D))
            return pts
        pts = list(self.vertices)
        for a, b in itertools.combinations(self.vertices, 2):
            for t in np.linspace(0, 1, levels + 2)[1:-1]:
                pts.append(interpolate(a, b, float(t)))
        return pts


def hull_point(ls: LoadingSet, weights, name: str) -> LoadingVertex:
    """The loading sum_i w_i (M_i^-1, M_i^-1 D_i) of the hull of the vertices (weights in the simplex),
    as an (M, D) pair: its closed loop is sum_i w_i A_i (the closed loop is affine in these)."""
    w = np.asarray(weights, dtype=float)
    if w.shape != (len(ls.vertices),) or np.any(w < 0) or abs(w.sum() - 1) > 1e-12:
        raise ValueError("hull weights must be one non-negative number per vertex, summing to 1")
    Minv = sum(wi * np.linalg.inv(v.M) for wi, v in zip(w, ls.vertices))
    MinvD = sum(wi * np.linalg.solve(v.M, v.D) for wi, v in zip(w, ls.vertices))
    M = np.linalg.inv(Minv)
    M = 0.5 * (M + M.T)
    return LoadingVertex(name, M, M @ MinvD)


def box_weights(ls: LoadingSet, f_m: float, f_i: float, f_d: float) -> np.ndarray:
    """The hull weights of the loading (f_m, f_i, f_d) of a ``ranges`` box: products over the factors
    of the weights along 1/f_m, 1/f_i and f_d (the coordinates the closed loop is multilinear in),
    so that sum_i w_i A_i is that loading's closed loop.  The vertex of each weight is found by its
    factors (M and D against M0 and D0), not by its position in the list."""
    if ls.kind is not LoadingKind.RANGES:
        raise ValueError("box weights exist for a 'ranges' loading set only")
    f = {"mass": f_m, "yaw_inertia": f_i, "damping": f_d}
    out = np.ones(len(ls.vertices))
    for key, a in ls.ranges.factors():
        if key == "damping":
            w_low = ((1 + a) - f[key]) / (2 * a)
        else:
            u = 1.0 / f[key]
            w_low = (u - 1 / (1 + a)) / (1 / (1 - a) - 1 / (1 + a))
        if not -1e-12 <= w_low <= 1 + 1e-12:
            raise ValueError(f"{key} factor {f[key]} outside the box")
        for k, v in enumerate(ls.vertices):
            vf = (v.D[np.nonzero(ls.D0)][0] / ls.D0[np.nonzero(ls.D0)][0] if key == "damping"
                  else v.M[(0, 0) if key == "mass" else (2, 2)] / ls.M0[(0, 0) if key == "mass" else (2, 2)])
            out[k] *= w_low if vf < 1 else 1 - w_low
    return out


def interior_points(ls: LoadingSet, count: int, seed: int = 0) -> list[tuple[LoadingVertex, np.ndarray]]:
    """``count`` random loadings inside the set with their hull weights: for ``ranges`` factors drawn
    uniformly in the box (:func:`box_weights`), for ``conditions`` Dirichlet(1) weights
    (:func:`hull_point`).  Seeded: the same points every run."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        if ls.kind is LoadingKind.RANGES:
            f = {"mass": 1.0, "yaw_inertia": 1.0, "damping": 1.0}
            for key, a in ls.ranges.factors():
                f[key] = float(rng.uniform(1 - a, 1 + a))
            M, D = scaled_model(ls.M0, ls.D0, f["mass"], f["yaw_inertia"], f["damping"])
            name = "random " + ", ".join(f"{key} x{f[key]:.3g}" for key, _ in ls.ranges.factors())
            out.append((LoadingVertex(name, M, D), box_weights(ls, f["mass"], f["yaw_inertia"], f["damping"])))
        else:
            w = rng.dirichlet(np.ones(len(ls.vertices)))
            out.append((hull_point(ls, w, f"random hull point {k + 1}"), w))
    return out


def loading_path(ls: LoadingSet, points: int = 7) -> list[tuple[float, LoadingVertex]]:
    """A path through the set from its lightest to its heaviest loading, for plots: for ranges the
    diagonal of the box (every factor from 1 - a to 1 + a together, t from -1 to 1); for
    conditions the polyline through them in the given order (t from 0 to the number of segments),
    interpolated in (M^-1, M^-1 D)."""
    out = []
    if ls.kind is LoadingKind.RANGES:
        f = dict(ls.ranges.factors())
        for t in np.linspace(-1.0, 1.0, points):
            M, D = scaled_model(ls.M0, ls.D0, 1 + t * f.get("mass", 0.0), 1 + t * f.get("yaw_inertia", 0.0),
                                1 + t * f.get("damping", 0.0))
            out.append((float(t), LoadingVertex(f"t = {t:+.2f}", M, D)))
        return out
    vs = ls.vertices
    if len(vs) == 1:
        return [(0.0, vs[0])]
    per = max(2, points // (len(vs) - 1) + 1)
    for k, (a, b) in enumerate(zip(vs[:-1], vs[1:])):
        for j, t in enumerate(np.linspace(0.0, 1.0, per)):
            if k and j == 0:
                continue
            out.append((k + float(t), a if t == 0 else b if t == 1 else interpolate(a, b, float(t))))
    return out


def interpolate(a: LoadingVertex, b: LoadingVertex, t: float) -> LoadingVertex:
    """The point (1 - t) a + t b of the segment in (M^-1, M^-1 D), as an (M, D) pair."""
    Minv = (1 - t) * np.linalg.inv(a.M) + t * np.linalg.inv(b.M)
    MinvD = (1 - t) * np.linalg.solve(a.M, a.D) + t * np.linalg.solve(b.M, b.D)
    M = np.linalg.inv(Minv)
    M = 0.5 * (M + M.T)
    return LoadingVertex(f"{a.name}-{b.name} {t:.2f}", M, M @ MinvD)


__all__ = ["LoadingKind", "LoadingVertex", "LoadingRanges", "LoadingSet", "scaled_model", "interpolate", "loading_path",
           "hull_point", "box_weights", "interior_points"]
